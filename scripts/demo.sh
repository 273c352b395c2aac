#!/usr/bin/env bash
# The main job on a generated sample: installs what is needed, builds, generates a synthetic
# hand interaction timeline with ground truth (out/demo/sample_hit, docs/synthetic.md),
# reconstructs the object along it with COP (out/demo/cop), evaluates the result against the
# ground truth, writes the HTML report (out/demo/report.html) and prints where everything is.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
copvk=build/apps/copvk/copvk
$copvk devices
rm -rf out/demo/sample_hit
mkdir -p out/demo
$copvk synth -o out/demo/sample_hit --seed 1 --frames 60 --category mug --scale 0.5
$copvk validate out/demo/sample_hit
# Lighter than the paper's 30 frames x 200 steps at 256 x 256 (docs/method.md), so that two
# CPU cores finish in about a minute; docs/benchmarks.md has the full setting's figures.
$copvk run out/demo/sample_hit -o out/demo/cop --frames 8 --iters 100 --render-size 128
$copvk eval out/demo/cop out/demo/sample_hit --json out/demo/eval.json
$copvk report out/demo/cop -o out/demo/report.html --title "copvk demo: a generated mug timeline"
echo "report: out/demo/report.html (open it in a browser), glTF scene: out/demo/cop/scene.glb,"
echo "overlays: out/demo/cop/overlays/, metrics: out/demo/eval.json"
