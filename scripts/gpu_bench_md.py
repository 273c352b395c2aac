#!/usr/bin/env python3
"""Tables of what scripts/gpu_bench.sh measured in DIR, named by the device (to stdout).

Usage: gpu_bench_md.py DIR.
"""
import json
import sys
from pathlib import Path

out = Path(sys.argv[1])


def load(name):
    return json.loads((out / name).read_text())


info = dict(l.partition(" ")[::2] for l in (out / "machine.txt").read_text().splitlines())
lines = (out / "devices.txt").read_text().splitlines()
device = next(l.split("] ", 1)[1] for l in lines if l.startswith("chosen:"))
chosen = next(i for i, l in enumerate(lines) if l.startswith("*"))
kind = lines[chosen + 1].split("type ", 1)[1].split(",", 1)[0]
render = load("render.json")
geometry = [json.loads(l) for l in (out / "geometry.jsonl").read_text().splitlines() if l.strip()]
run = load("grasp_run/run.json")
segments = json.loads((out / "grasp/hit.json").read_text())["segments"]
stable = next(i for i, s in enumerate(segments) if s["type"] == "stable")
bench = load("hitbench/hitbench.json")
seconds = bench["methods"]["cop"]["seconds_per_segment"]

p = print
p(f"## On {device}" + ("" if kind != "cpu" else " (a CPU: not a GPU figure)"))
p()
p(f"`scripts/gpu_bench.sh` at {info['commit']}, {info['date']}; host {info['cpu']}, "
  f"{info['cores']} cores.")
p()
p("| figure | value |")
p("|---|---|")
p(f"| bench render, EPIC mug R 256 B 300: forward images/s | "
  f"{1000 / render['forward_ms_per_image']:.0f} |")
p(f"| bench render: forward + backward images/s | {render['images_per_s_forward_backward']:.0f} |")
for g in geometry:
    p(f"| bench geometry, T {g['T']} K {g['K']}: all energies ms | {g['all_ms']:.1f} |")
p(f"| 30-frame stable grasp at the paper's settings s | {run['timings_s'][f'segment {stable}']:.1f} |")
p(f"| hitbench, 1 timeline at the paper's settings: s per segment visit | {seconds:.1f} |")
