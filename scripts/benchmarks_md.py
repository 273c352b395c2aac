#!/usr/bin/env python3
"""Writes docs/benchmarks.md (to stdout) from what scripts/benchmarks.sh measured in DIR.

Usage: benchmarks_md.py DIR HITS. Every figure on the page comes from a file in DIR; the page is
replaced as a whole, never appended to.
"""
import json
import sys
import textwrap
from pathlib import Path

out = Path(sys.argv[1])
hits = sys.argv[2]


def load(name):
    return json.loads((out / name).read_text())


def machine():
    info = {}
    for line in (out / "machine.txt").read_text().splitlines():
        key, _, value = line.partition(" ")
        info[key] = value
    device = next((l.split("] ", 1)[1] for l in (out / "devices.txt").read_text().splitlines()
                   if l.startswith("chosen:")), "?")
    return info, device


def groups(eval_json):
    return {g["group"]: g for g in eval_json["summaries"]}


def percent(fraction):
    return "–" if fraction is None else f"{100 * fraction:.1f}"


def cm(metres):
    return "–" if metres is None else f"{100 * metres:.2f}"


def type_row(label, eval_json, extra=""):
    g = groups(eval_json)
    cells = [label]
    for t in ("static", "unstable", "stable"):
        s = g.get(t)
        cells.append("–" if s is None else f"{percent(s['add_success'][2])} ({s['segments']})")
    stable = g.get("stable")
    cells.append(cm(stable["add_m"]) if stable else "–")
    if extra:
        cells.append(extra)
    return "| " + " | ".join(cells) + " |"


info, device = machine()
render = load("render.json")
geometry = [json.loads(l) for l in (out / "geometry.jsonl").read_text().splitlines() if l.strip()]
grasp_run = load("grasp_run/run.json")
grasp_eval = load("grasp_eval.json")
bench = load("hitbench/hitbench.json")
hot3d = load("hot3d_eval.json")
dev = {m: load(f"dev_hits_{m}/metrics.json") for m in ("cop", "dynamic", "cop-noprop")}

p = print
p("# Benchmarks")
p()
p("Today's figures, written by `scripts/benchmarks.sh` (and `scripts/benchmarks_md.py`) from one")
p("run of it; rerun it to refresh the page rather than editing it. How a figure moved, and the")
p("experiments behind each default, are in the commit bodies and in")
p("[experiments.md](experiments.md).")
p()
p(f"- **Commit** {info['commit']}, measured {info['date']}.")
p(f"- **Machine** {info['cpu']}, {info['cores']} cores, {info['memory_gib']} GiB; device "
  f"{device}.")
p("- **The paper's settings** (docs/method.md): 30 frames per segment, 200 Adam steps,")
p("  R = 256; every other setting is copvk's default.")
p("- No GPU figure exists yet: `scripts/gpu_bench.sh`, a few minutes on a machine with a GPU and")
p("  its Vulkan driver, has not been run on one.")
p()

p("## Soft silhouettes: `copvk bench render`")
p()
p("```sh")
p("copvk bench render --mesh ../shared/data/objects/epic/mug.obj --size 256 --batch 300 --repeat 3")
p("```")
p()
p("The EPIC mug at R = 256, 300 COP-like crops per call, median of 3 timed runs after a warm-up.")
p("Forward: the silhouettes read back; forward + backward: E_mask and its gradient with respect")
p("to every vertex of every view.")
p()
p("| faces | forward ms/image | forward images/s | forward + backward images/s | (face, pixel) pairs/image |")
p("|---|---|---|---|---|")
p(f"| {render['faces']} | {render['forward_ms_per_image']:.3f} | "
  f"{1000 / render['forward_ms_per_image']:.0f} | "
  f"{render['images_per_s_forward_backward']:.0f} | {render['pairs_per_image']:.0f} |")
p()

p("## Hand–object energies: `copvk bench geometry`")
p()
p("```sh")
p("copvk bench geometry --mesh ../shared/data/objects/epic/mug.obj --frames 15,30,60,120 --repeat 3")
p("```")
p()
p("E_SG, E_push and E_pull with their gradients for K initialisations of T frames, the mug's")
p("vertices and MANO's 214 contact vertices; ms per call, median of 3.")
p()
p("| T | K | object vertices | E_SG ms | E_push ms | E_pull ms | all ms |")
p("|---|---|---|---|---|---|---|")
for g in geometry:
    p(f"| {g['T']} | {g['K']} | {g['V']} | {g['stable_grasp_ms']:.1f} | {g['push_ms']:.1f} | "
      f"{g['pull_ms']:.1f} | {g['all_ms']:.1f} |")
p()

p("## A 30-frame stable grasp at the paper's settings: `copvk run`")
p()
p("```sh")
p("copvk synth -o grasp --seed 7 --object ../shared/data/objects/epic/mug.obj --category mug \\")
p("    --timeline static:40,unstable:20,stable:60")
p("copvk run grasp -o run --frames 30 --iters 200 --render-size 256 && copvk eval run grasp")
p("```")
p()
grasp_segments = json.loads((out / "grasp/hit.json").read_text())["segments"]
stable_index = next(i for i, s in enumerate(grasp_segments) if s["type"] == "stable")
stable_seconds = [grasp_run["timings_s"][f"segment {stable_index}"]]
g = groups(grasp_eval)
p("| stable grasp s | whole timeline s | stable ADD cm | stable ADD@10 % |")
p("|---|---|---|---|")
p(f"| {stable_seconds[0] if stable_seconds else float('nan'):.1f} | "
  f"{grasp_run['timings_s'].get('optimisation', float('nan')):.1f} | "
  f"{cm(g['stable']['add_m'])} | {percent(g['stable']['add_success'][2])} |")
p()
p("The authors report about 30 s per 30-frame segment on an RTX 4090 (docs/method.md).")
p()

p("## `copvk hitbench` at the paper's settings")
p()
p("```sh")
p(f"copvk hitbench -o hb --hits {hits} --length 60 --methods cop --frames 30 --iters 200 --render-size 256")
p("```")
p()
p(textwrap.fill(f"The first {hits} of hitbench's generated timelines (the EPIC CAD templates, "
                "published timeline shapes, copvk's hand, low noise). ADD@10 % per segment "
                "type, segments in brackets; mean ADD of the stable grasps; seconds per "
                "segment visit.", 96))
p()
p("| method | static | unstable | stable | stable ADD cm | s per segment |")
p("|---|---|---|---|---|---|")
for method, m in bench["methods"].items():
    seconds = m.get("seconds_per_segment")
    p(type_row(method, m["eval"], "–" if seconds is None else f"{seconds:.1f}"))
p()

p("## Data copvk did not make")
p()
p("```sh")
p("scripts/dev_hits.sh OUT --method cop   # and dynamic, cop-noprop")
p("copvk import-hot3d-sample ../shared/data/hot3d_sample/Quest3/P0002_273c2819 -o H")
p("copvk run H -o O && copvk eval O H")
p("```")
p()
p("`dev_hits`: the three bundles of an independent generator in `../shared/data/dev_hits` (its")
p("own renderer and hand, the EPIC cup and HOT3D's y-up meshes), at copvk's defaults. They are")
p("reported on every solver change and never tuned to.")
p()
p("| method | static | unstable | stable | stable ADD cm |")
p("|---|---|---|---|---|")
for method, e in dev.items():
    p(type_row(method, e))
p()
hg = groups(hot3d)
run = hot3d["runs"][0]
p("The HOT3D sample (Quest 3, 15 frames, hands from motion capture): its mouse, one stable grasp")
p("without priors.")
p()
p("| object | diameter cm | ADD cm | ADD@10 % | IoU % |")
p("|---|---|---|---|---|")
p(f"| {run['category']} | {100 * run['diameter_m']:.1f} | {cm(hg['all']['add_m'])} | "
  f"{percent(hg['all']['add_success'][2])} | {percent(hg['all']['iou'])} |")
