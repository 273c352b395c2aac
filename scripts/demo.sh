#!/usr/bin/env bash
# The main job on the bundled sample: installs what is needed, builds, renders the sample mug's
# soft silhouette under a few poses into out/demo/, and prints the benchmark line.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
copvk=build/apps/copvk/copvk
mkdir -p out/demo
$copvk devices
poses=(
  "1,0,0,0,0,1,0,0,0,0,1,0.35,0,0,0,1"
  "1,0,0,0,0,0,-1,0.03,0,1,0,0.35,0,0,0,1"
  "0.707,-0.707,0,0,0.5,0.5,-0.707,0.02,0.5,0.5,0.707,0.3,0,0,0,1"
)
for i in "${!poses[@]}"; do
  $copvk render --mesh assets/sample_mug.obj --K 400,400,128,128 --size 256,256 \
    --pose "${poses[$i]}" --out "out/demo/silhouette_$i.png"
done
$copvk bench render --mesh assets/sample_mug.obj --size 256 --batch 64 --repeat 1
