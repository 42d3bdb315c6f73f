# Our bone names mapped to themselves (meshes/hand_right.glb).
side: right
units: m
joints:
  forearm: forearm
  wrist: wrist
  thumb_cmc: thumb_cmc
  thumb_mcp: thumb_mcp
  thumb_ip: thumb_ip
  thumb_tip: thumb_tip
  index_mcp: index_mcp
  index_pip: index_pip
  index_dip: index_dip
  index_tip: index_tip
  middle_mcp: middle_mcp
  middle_pip: middle_pip
  middle_dip: middle_dip
  middle_tip: middle_tip
  ring_mcp: ring_mcp
  ring_pip: ring_pip
  ring_dip: ring_dip
  ring_tip: ring_tip
  pinky_mcp: pinky_mcp
  pinky_pip: pinky_pip
  pinky_dip: pinky_dip
  pinky_tip: pinky_tip
