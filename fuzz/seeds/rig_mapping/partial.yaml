units: mm
joints:
  wrist: wrist
  index_mcp: index_mcp
  forearm: palm
