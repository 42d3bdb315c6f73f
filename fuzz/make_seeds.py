#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets from the repository's own files.

Usage: make_seeds.py SOURCE_DIR OUT_DIR. OUT_DIR/TARGET/ gets the seeds of each target
(fuzz/README.md). Nothing large is committed: meshes, scenarios, profiles and the
baseline report are taken as they are, and the rest (depth PNGs, a small forest,
frames) is generated here. Deterministic: the same checkout gives the same seeds.
"""
import base64
import json
import os
import re
import struct
import sys
import zlib


def write(out_dir, target, name, data):
    os.makedirs(os.path.join(out_dir, target), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(out_dir, target, name), "wb") as out:
        out.write(data)


def read(source_dir, path):
    with open(os.path.join(source_dir, path), "rb") as f:
        return f.read()


def png(width, height, bit_depth, color_type, pixel):
    """A PNG of one pixel function (row-major, big-endian samples), filter 0."""
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color_type]
    sample_bytes = bit_depth // 8
    rows = bytearray()
    for y in range(height):
        rows.append(0)
        for x in range(width):
            value = pixel(x, y)
            for _ in range(channels):
                rows += value.to_bytes(sample_bytes, "big")

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) +
            chunk(b"IDAT", zlib.compress(bytes(rows), 9)) + chunk(b"IEND", b""))


def hand_depth(x, y):
    """400 mm blob in the image centre, no measurement elsewhere."""
    return 400 + (x + y) % 30 if 120 <= x < 200 and 60 <= y < 180 else 0


def forest(trees, depth, context_trees=0):
    """A model in the format of tracker/decision_forest_io.cc (version 5): `trees`
    first-stage trees, then `context_trees` second-stage ones whose odd nodes read the
    first stage's labels."""
    out = bytearray(b"HLFOREST") + struct.pack("<I", 5)
    out += struct.pack("<5i", depth, 200, 20, 5, 4)
    # max_offset, unary_fraction, hand_fraction, min and max depth, part_balance,
    # offset_power, hole_mm, far_clamp_mm, context_fraction
    out += struct.pack("<10f", 60000.0, 0.5, 0.5, 150.0, 1000.0, 0.0, 1.0, 10000.0, 100.0, 0.5)
    out += struct.pack("<Q", 7)
    out += struct.pack("<I", trees + context_trees)
    for tree in range(trees + context_trees):
        stage = 1 if tree >= trees else 0
        inner = 2 ** depth - 1
        leaves = 2 ** depth
        out += struct.pack("<iiI", tree, stage, inner + leaves)
        for i in range(inner):  # breadth first: children 2i+1, 2i+2
            part = 1 + i % 12 if stage == 1 and i % 2 == 1 else 0
            out += struct.pack("<5fiii", 3000.0 * (i + 1), -2000.0, 0.0, 1500.0,
                               0.0 if part else 10.0 * i, 2 * i + 1, -1, part)
        for leaf in range(leaves):
            out += struct.pack("<5fiii", 0, 0, 0, 0, 0, -1, leaf, 0)
        out += struct.pack("<I", leaves)
        for leaf in range(leaves):
            probabilities = [0] * 13
            probabilities[(leaf + tree) % 13] = 65535
            out += struct.pack("<13H", *probabilities)
    checksum = 0xcbf29ce484222325
    for byte in out:
        checksum = ((checksum ^ byte) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return bytes(out + struct.pack("<Q", checksum))


# A cut-down copy of meshes/hand_right.glb for mesh_fuzzer: the same nodes, skin, joint
# names and inverse bind matrices, but one triangle per skinned bone instead of 10 000.
# The whole mesh (346 kB) runs about 35 inputs a second; mutations of the small one reach
# the same importer and mapping code about ten times faster.
GLTF_COMPONENT_BYTES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
GLTF_TYPE_COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def glb_parts(data):
    """The JSON and BIN chunks of a GLB file."""
    json_length = struct.unpack_from("<I", data, 12)[0]
    bin_start = 20 + json_length
    bin_length = struct.unpack_from("<I", data, bin_start)[0]
    return json.loads(data[20:bin_start]), data[bin_start + 8:bin_start + 8 + bin_length]


def accessor_elements(gltf, binary, index):
    """The elements of a tightly packed accessor, one bytes object each."""
    accessor = gltf["accessors"][index]
    view = gltf["bufferViews"][accessor["bufferView"]]
    assert "byteStride" not in view, "interleaved vertex data is not handled"
    size = GLTF_COMPONENT_BYTES[accessor["componentType"]] * GLTF_TYPE_COUNT[accessor["type"]]
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    return [binary[start + i * size:start + (i + 1) * size] for i in range(accessor["count"])]


def one_triangle_per_bone(gltf, binary, primitive):
    """Original triangles (vertex index triples), the first whose first corner is
    dominated by each bone, so every skinned bone still moves a vertex."""
    indices = [int.from_bytes(e, "little")
               for e in accessor_elements(gltf, binary, primitive["indices"])]
    joints_index = primitive["attributes"]["JOINTS_0"]
    joint_format = "<4" + {5121: "B", 5123: "H"}[gltf["accessors"][joints_index]["componentType"]]
    joints = [struct.unpack(joint_format, e)
              for e in accessor_elements(gltf, binary, joints_index)]
    # WEIGHTS_0 as floats, as our exporter (assimp) writes them.
    weights = [struct.unpack("<4f", e)
               for e in accessor_elements(gltf, binary, primitive["attributes"]["WEIGHTS_0"])]
    chosen = {}
    for t in range(0, len(indices) - 2, 3):
        corner = indices[t]
        bone = joints[corner][max(range(4), key=lambda slot: weights[corner][slot])]
        chosen.setdefault(bone, indices[t:t + 3])
    return [chosen[bone] for bone in sorted(chosen)]


def small_rig(glb):
    """(gltf JSON, BIN) of the cut-down mesh; the buffer has no uri yet."""
    gltf, binary = glb_parts(glb)
    primitive = gltf["meshes"][0]["primitives"][0]
    triangles = one_triangle_per_bone(gltf, binary, primitive)
    kept = sorted({v for triangle in triangles for v in triangle})  # old vertex ids
    new_id = {old: new for new, old in enumerate(kept)}

    out = bytearray()
    views, accessors = [], []

    def add(data, accessor, target=None):
        while len(out) % 4:
            out.append(0)
        view = {"buffer": 0, "byteOffset": len(out), "byteLength": len(data)}
        if target:
            view["target"] = target
        views.append(view)
        out.extend(data)
        accessor = dict(accessor, bufferView=len(views) - 1, byteOffset=0)
        accessors.append(accessor)
        return len(accessors) - 1

    attributes = {}
    for name, index in primitive["attributes"].items():
        old = gltf["accessors"][index]
        elements = accessor_elements(gltf, binary, index)
        accessor = {k: old[k] for k in ("componentType", "type", "normalized") if k in old}
        accessor["count"] = len(kept)
        if name == "POSITION":  # min and max are required, and must be tight
            points = [struct.unpack("<3f", elements[v]) for v in kept]
            accessor["min"] = [min(p[axis] for p in points) for axis in range(3)]
            accessor["max"] = [max(p[axis] for p in points) for axis in range(3)]
        attributes[name] = add(b"".join(elements[v] for v in kept), accessor, 34962)
    flat = [new_id[v] for triangle in triangles for v in triangle]
    indices = add(struct.pack("<%dH" % len(flat), *flat),
                  {"componentType": 5123, "type": "SCALAR", "count": len(flat),
                   "min": [min(flat)], "max": [max(flat)]}, 34963)
    skin = gltf["skins"][0]
    old = gltf["accessors"][skin["inverseBindMatrices"]]
    skin["inverseBindMatrices"] = add(
        b"".join(accessor_elements(gltf, binary, skin["inverseBindMatrices"])),
        {k: old[k] for k in ("componentType", "type", "count")})

    primitive["attributes"], primitive["indices"] = attributes, indices
    gltf["meshes"][0]["primitives"] = [primitive]
    gltf["bufferViews"], gltf["accessors"] = views, accessors
    gltf["buffers"] = [{"byteLength": len(out)}]
    return gltf, bytes(out)


def glb(gltf, binary):
    """A GLB file: header, JSON chunk (space padded), BIN chunk (zero padded)."""
    def chunk(kind, body, pad):
        body += pad * (-len(body) % 4)
        return struct.pack("<I", len(body)) + kind + body

    body = (chunk(b"JSON", json.dumps(gltf, separators=(",", ":")).encode(), b" ") +
            chunk(b"BIN\0", binary, b"\0"))
    return b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body


def gltf_text(gltf, binary):
    """The same asset as one .gltf JSON file, the buffer inline as a base64 data: URI."""
    gltf = json.loads(json.dumps(gltf))  # a copy
    gltf["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                 base64.b64encode(binary).decode())
    return json.dumps(gltf, separators=(",", ":"))


def small_report(baseline, scenarios):
    """The committed baseline cut to its first scenarios."""
    report = json.loads(baseline)
    report["scenarios"] = report["scenarios"][:scenarios]
    return json.dumps(report, indent=1, sort_keys=True)


def frames_lines(count, timings):
    lines = []
    for frame in range(count):
        record = {"frame": frame, "timestamp": frame / 30.0, "delivered": frame != 2,
                  "depth": "depth/%06d.png" % frame if frame != 2 else None,
                  "intrinsics": {"width": 320, "height": 240, "fx": 224.502, "fy": 230.494,
                                 "cx": 160.0, "cy": 120.0}}
        if timings:
            record.update({"tracked": frame != 2, "tracker_ms": 3.5 + frame})
        lines.append(json.dumps(record))
    return "\n".join(lines) + "\n"


def main():
    source_dir, out_dir = sys.argv[1], sys.argv[2]

    for folder in ("scenarios", "scenarios/examples"):
        for name in sorted(os.listdir(os.path.join(source_dir, folder))):
            if name.endswith(".yaml"):
                write(out_dir, "scenario_fuzzer", folder.replace("/", "_") + "_" + name,
                      read(source_dir, os.path.join(folder, name)))
    # A scenario with an imported mesh: the rig path of the target.
    example = read(source_dir, "scenarios/pinch_slow.yaml").decode()
    write(out_dir, "scenario_fuzzer", "mesh_file.yaml",
          example.replace("mesh: default, side: right", "mesh: ../meshes/hand_left.glb, side: left"))

    for name in sorted(os.listdir(os.path.join(source_dir, "sim/sensor_profiles"))):
        if not name.endswith(".yaml"):
            continue
        write(out_dir, "sensor_profile_fuzzer", name,
              read(source_dir, os.path.join("sim/sensor_profiles", name)))

    for name in sorted(os.listdir(os.path.join(source_dir, "fuzz/seeds/rig_mapping"))):
        write(out_dir, "rig_mapping_fuzzer", name,
              read(source_dir, os.path.join("fuzz/seeds/rig_mapping", name)))

    # The first byte picks the extension (fuzz/mesh_fuzzer.cc): 0 = .glb.
    hand = read(source_dir, "meshes/hand_right.glb")
    write(out_dir, "mesh_fuzzer", "hand_right.glb", b"\x00" + hand)
    gltf, binary = small_rig(hand)
    write(out_dir, "mesh_fuzzer", "small_hand_right.glb", b"\x00" + glb(gltf, binary))
    write(out_dir, "mesh_fuzzer", "small_hand_right.gltf",  # 1 = .gltf
          b"\x01" + gltf_text(gltf, binary).encode())

    write(out_dir, "depth_png_fuzzer", "hand_320x240_16bit.png", png(320, 240, 16, 0, hand_depth))
    write(out_dir, "depth_png_fuzzer", "empty_320x240_16bit.png", png(320, 240, 16, 0, lambda x, y: 0))
    write(out_dir, "depth_png_fuzzer", "small_16bit.png", png(4, 3, 16, 0, lambda x, y: 500 + x))
    write(out_dir, "depth_png_fuzzer", "rgb_8bit.png", png(4, 3, 8, 2, lambda x, y: 7 * x))

    # The first byte picks the reader (fuzz/recording_fuzzer.cc).
    write(out_dir, "recording_fuzzer", "frames_jsonl", b"\x00" + frames_lines(4, False).encode())
    write(out_dir, "recording_fuzzer", "intrinsics_yaml",
          b"\x01width: 320\nheight: 240\nfx: 224.502\nfy: 230.494\ncx: 160\ncy: 120\n")
    write(out_dir, "recording_fuzzer", "intrinsics_json",
          b"\x02" + json.dumps({"width": 320, "height": 240, "fx": 224.502, "fy": 230.494,
                                "cx": 160, "cy": 120}).encode())
    write(out_dir, "recording_fuzzer", "pos3d_txt",
          b"\x03" + ("\n".join(" ".join("%d.5" % (10 * i + f) for i in range(15))
                               for f in range(3)) + "\n3.2001e+07" + " 0" * 14 + "\n").encode())
    annotation = {"frame": 1, "keypoints_camera_mm": [[k, -k, 400 + k] for k in range(21)]}
    write(out_dir, "recording_fuzzer", "annotations_jsonl",
          b"\x04" + (json.dumps(annotation) + "\n").encode())

    write(out_dir, "forest_fuzzer", "one_tree_depth2.forest", forest(1, 2))
    write(out_dir, "forest_fuzzer", "three_trees_depth3.forest", forest(3, 3))
    write(out_dir, "forest_fuzzer", "two_stages_depth3.forest", forest(2, 3, 1))

    keys = re.findall(r'(?:Real|Integer|Boolean|Text|Seed)\(\s*"([a-z_.0-9]+)"',
                      read(source_dir, "tracker/tracker_config.cc").decode())
    write(out_dir, "tracker_config_fuzzer", "every_key",
          "".join("%s=%s\n" % (key, "1") for key in keys))
    write(out_dir, "tracker_config_fuzzer", "mode", "mode=late_fusion\nparticles.count=3\n")

    # report.json, then NUL and frames.jsonl (fuzz/report_comparison_fuzzer.cc). The
    # baseline cut to a few scenarios: whole (124 kB) it runs ten times fewer inputs a
    # second, with nothing the cut versions lack.
    baseline = read(source_dir, "scenarios/baselines/report.json")
    for target in ("report_comparison_fuzzer", "merge_fuzzer"):
        write(out_dir, target, "three_scenarios", small_report(baseline, 3))
        write(out_dir, target, "one_scenario",
              small_report(baseline, 1).encode() + b"\x00" + frames_lines(5, True).encode())
        write(out_dir, target, "two_scenarios", small_report(baseline, 2))


if __name__ == "__main__":
    main()
