#!/usr/bin/env bash
# The main job on a generated sample: installs what is needed, builds, generates a synthetic
# hand interaction timeline with ground truth (out/demo/sample_hit, docs/synthetic.md),
# validates it, and prints the renderer's benchmark line.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
copvk=build/apps/copvk/copvk
$copvk devices
rm -rf out/demo/sample_hit
mkdir -p out/demo
$copvk synth -o out/demo/sample_hit --seed 1 --frames 150 --category mug
$copvk validate out/demo/sample_hit
echo "frames: out/demo/sample_hit/images/, masks: out/demo/sample_hit/masks/, ground truth: out/demo/sample_hit/gt_*"
$copvk bench render --mesh assets/sample_mug.obj --size 256 --batch 64 --repeat 1
