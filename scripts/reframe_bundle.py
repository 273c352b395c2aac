#!/usr/bin/env python3
"""Writes a copy of a HIT bundle whose object mesh is in another frame, the truth turned with it.

Usage: reframe_bundle.py BUNDLE OUT [--seed S] [--shift M]. The mesh's vertices become
M v for a uniformly random rotation (and, with --shift M, a translation of up to M metres per
axis); ground_truth.T_world_from_object becomes T M^-1 and the declared continuous symmetries' axes and
offsets turn with the mesh, so that the copy shows the same scene. For checking that copvk
finds the same poses whatever frame a user's CAD model comes in (docs/experiments.md).
OBJ meshes only; vertex normals are dropped (copvk computes its own).
"""
import argparse
import json
import shutil
from pathlib import Path

import numpy as np

parser = argparse.ArgumentParser()
parser.add_argument("bundle", type=Path)
parser.add_argument("out", type=Path)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--shift", type=float, default=0.0)
args = parser.parse_args()

rng = np.random.default_rng(args.seed)
w, x, y, z = (q := rng.normal(size=4)) / np.linalg.norm(q)
M = np.eye(4)
M[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
             [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
             [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
M[:3, 3] = rng.uniform(-args.shift, args.shift, 3)

hit = json.loads((args.bundle / "hit.json").read_text())
mesh = hit["object"]["mesh"]
if not mesh.lower().endswith(".obj"):
    raise SystemExit(f"{args.bundle / 'hit.json'}: object.mesh is {mesh}; expected an OBJ file")
unit = {"m": 1.0, "cm": 0.01, "mm": 0.001}[hit["object"].get("mesh_units", "m")]
M_units = M.copy()  # the same move in the mesh file's units
M_units[:3, 3] /= unit
shutil.copytree(args.bundle, args.out)
lines = []
for line in (args.bundle / mesh).read_text().splitlines():
    if line.startswith("v "):
        p = M_units @ np.array([float(t) for t in line.split()[1:4]] + [1.0])
        lines.append("v %.9f %.9f %.9f" % tuple(p[:3]))
    elif line.startswith("f "):  # vertex indices only: the normals are dropped
        lines.append(" ".join(["f"] + [t.split("/")[0] for t in line.split()[1:]]))
    elif not line.startswith("vn "):
        lines.append(line)
(args.out / mesh).write_text("\n".join(lines) + "\n")
symmetry = hit["object"].get("symmetry", {})
truth = hit.get("ground_truth", {}).get("T_world_from_object")
if truth:  # F x 4 x 4, metres
    np.save(args.out / truth, np.load(args.bundle / truth) @ np.linalg.inv(M))
for s in symmetry.get("symmetries_continuous", []):  # offsets in mesh units
    s["axis"] = list(M[:3, :3] @ np.array(s["axis"]))
    s["offset"] = list(M_units[:3, :3] @ np.array(s.get("offset", [0, 0, 0])) + M_units[:3, 3])
for s in symmetry.get("symmetries_discrete", []):  # 16 numbers, row-major, mesh units
    S = np.array(s, dtype=float).reshape(4, 4)
    s[:] = list((M_units @ S @ np.linalg.inv(M_units)).ravel())
(args.out / "hit.json").write_text(json.dumps(hit, indent=1) + "\n")
angle = np.degrees(np.arccos(np.clip((np.trace(M[:3, :3]) - 1) / 2, -1, 1)))
print(f"wrote {args.out}: the mesh turned by {angle:.1f} degrees, moved {np.linalg.norm(M[:3, 3]):.3f} m")
