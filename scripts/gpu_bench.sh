#!/usr/bin/env bash
# copvk's figures on a GPU in a few minutes: scripts/gpu_bench.sh [--out DIR] [--allow-cpu].
# Builds copvk where build/ has no binary (the packages of scripts/setup.sh must be installed:
# the machine may have no network), lists the Vulkan devices and refuses to go on where the
# best one is a CPU (lavapipe) unless --allow-cpu; then bench render on the EPIC mug (R 256,
# B 300), bench geometry (T 15-120), a 30-frame stable grasp at the paper's settings and one
# hitbench timeline, all on that device. Everything it measured stays in DIR (default
# build/gpu_bench), and DIR/gpu_bench.md holds the tables to record in docs/benchmarks.md.
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/gpu_bench
allow_cpu=0
while (($#)); do
  case $1 in
    --out) out=$2; shift 2 ;;
    --allow-cpu) allow_cpu=1; shift ;;
    *) echo "gpu_bench.sh: unknown argument $1 (--out DIR, --allow-cpu)" >&2; exit 2 ;;
  esac
done
data=../shared/data
[[ -d $data ]] || { echo "gpu_bench.sh: $data is absent" >&2; exit 2; }
copvk=${COPVK:-build/apps/copvk/copvk}
[[ -x $copvk ]] || bash scripts/build.sh
rm -rf "$out"
mkdir -p "$out"
"$copvk" devices | tee "$out/devices.txt"
if grep -A1 '^\*' "$out/devices.txt" | grep -q 'type cpu' && ((!allow_cpu)); then
  echo "gpu_bench.sh: the best Vulkan device is a CPU; no GPU figure (--allow-cpu to go on)" >&2
  exit 3
fi
source scripts/measure.sh
measure "$out" 1
python3 scripts/gpu_bench_md.py "$out" > "$out/gpu_bench.md"
cat "$out/gpu_bench.md"
