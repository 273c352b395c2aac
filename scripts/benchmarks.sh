#!/usr/bin/env bash
# Measures copvk on this machine and writes docs/benchmarks.md from what it measured, replacing
# it: scripts/benchmarks.sh [--hits N] [--out DIR]. Run it on an idle machine, after
# scripts/build.sh, from a clean checkout (the page names the commit). What it runs:
#   copvk devices; bench render on the EPIC mug (R 256, B 300); bench geometry (T 15-120);
#   a 30-frame stable grasp at the paper's settings (time and ADD); hitbench's first N
#   timelines (default 27) at the paper's settings; the dev_hits bundles with COP, Dynamic and
#   COP without propagation; the HOT3D sample's mouse. Everything it measured stays in DIR
#   (default build/benchmarks); scripts/benchmarks_md.py turns it into the page.
set -euo pipefail
cd "$(dirname "$0")/.."
hits=27
out=build/benchmarks
while (($#)); do
  case $1 in
    --hits) hits=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "benchmarks.sh: unknown argument $1 (--hits N, --out DIR)" >&2; exit 2 ;;
  esac
done
copvk=${COPVK:-build/apps/copvk/copvk}
data=../shared/data
[[ -d $data ]] || { echo "benchmarks.sh: $data is absent" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out"
source scripts/measure.sh
measure "$out" "$hits"
for method in cop dynamic cop-noprop; do
  COPVK=$copvk bash scripts/dev_hits.sh "$out/dev_hits_$method" --method "$method" > /dev/null
done
"$copvk" import-hot3d-sample "$data/hot3d_sample/Quest3/P0002_273c2819" -o "$out/hot3d" > /dev/null
"$copvk" run "$out/hot3d" -o "$out/hot3d_run" --progress none
"$copvk" eval "$out/hot3d_run" "$out/hot3d" --json "$out/hot3d_eval.json" > /dev/null

python3 scripts/benchmarks_md.py "$out" "$hits" > docs/benchmarks.md.new
mv docs/benchmarks.md.new docs/benchmarks.md
echo "wrote docs/benchmarks.md from $out"
