#!/usr/bin/env python3
"""Writes a small HIT bundle (docs/format.md) the way an independent tool would: NumPy's own
.npy writer, Python's json, PNG masks from zlib. Usage: write_bundle.py DIR [--broken]
(--broken writes a hand array for the wrong number of frames and a mask of the wrong size)."""
import json
import os
import struct
import sys
import zlib

import numpy as np


def write_png(path, mask):
    """8-bit grey PNG of a 2-D uint8 array."""
    h, w = mask.shape
    raw = b"".join(b"\x00" + mask[y].tobytes() for y in range(h))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw)))
        f.write(chunk(b"IEND", b""))


def main():
    out, broken = sys.argv[1], "--broken" in sys.argv
    os.makedirs(os.path.join(out, "masks"), exist_ok=True)
    width, height, frames = 80, 60, 4
    with open(os.path.join(out, "cube.obj"), "w") as f:
        for x in (0, 0.04):
            for y in (0, 0.04):
                for z in (0, 0.04):
                    f.write(f"v {x} {y} {z}\n")
        for face in ((1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)):
            f.write("f " + " ".join(map(str, face)) + "\n")
    v = 12
    topology = {"faces": [[i, i + 1, i + 2] for i in range(v - 2)],
                "contact_regions": [[r, r + 1] for r in range(8)], "fingertip_regions": 5}
    with open(os.path.join(out, "hand.json"), "w") as f:
        json.dump(topology, f)
    vertices = np.random.default_rng(0).normal(0, 0.02, (frames - (1 if broken else 0), v, 3))
    vertices[..., 2] += 0.4
    T = np.tile(np.eye(4), (frames, 1, 1))
    T[:, 2, 3] = 0.4
    T[1] = np.nan  # not detected in the second frame
    np.save(os.path.join(out, "right_vertices.npy"), vertices.astype(np.float32))
    np.save(os.path.join(out, "right_T.npy"), T)
    doc = {"copvk_hit": 1, "name": "written by numpy",
           "object": {"mesh": "cube.obj", "category": "box", "mesh_units": "m"},
           "camera": {"width": width, "height": height, "fx": 90.0, "fy": 90.0, "cx": 39.5, "cy": 29.5},
           "hands": {"right": {"topology": "hand.json", "vertices": "right_vertices.npy",
                               "T_camera_from_hand": "right_T.npy"}},
           "frames": [], "segments": [
               {"type": "static", "first": 10, "last": 11, "hand": None},
               {"type": "stable", "first": 11, "last": 13, "hand": "right"}]}
    for t in range(frames):
        mask = np.zeros((height, width - (8 if broken and t == 2 else 0)), np.uint8)
        mask[20:40, 30 + t:50 + t] = 255
        name = f"masks/{10 + t}.png"
        write_png(os.path.join(out, name), mask)
        pose = np.eye(4)
        pose[0, 3] = 0.01 * t
        doc["frames"].append({"frame": 10 + t, "object_mask": name,
                              "T_world_from_camera": pose.flatten().tolist()})
    with open(os.path.join(out, "hit.json"), "w") as f:
        json.dump(doc, f, indent=1)


main()
