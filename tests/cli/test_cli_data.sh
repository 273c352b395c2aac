#!/usr/bin/env bash
# Command-line checks on the real data in ../shared/data: UmeTrack hands of the HOT3D sample
# drawn from the headset camera, and synthetic timelines shaped like the published ones.
# Usage: test_cli_data.sh COPVK_BINARY SHARED_DATA_DIR. Exit 77 (skipped) when the data is
# missing, unless CI=true, where that is a failure.
set -uo pipefail
copvk=$1
data=$2
if [ ! -d "$data" ]; then
  if [ "${CI:-}" = "true" ]; then echo "FAIL: $data is missing (CI=true)"; exit 1; fi
  echo "$data is missing; skipping"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
quest=$data/hot3d_sample/Quest3/P0002_273c2819
"$copvk" umetrack-overlay "$quest" -o "$dir/overlay.png" --frame 7 >"$dir/out" 2>&1 ||
  fail "umetrack-overlay failed: $(cat "$dir/out")"
[ -s "$dir/overlay.png" ] || fail "no overlay written"
# Both hands in front of the camera, on screen, and drawn (thousands of visible pixels).
for side in left right; do
  line=$(grep "^$side hand:" "$dir/out") || { fail "no $side hand line: $(cat "$dir/out")"; continue; }
  echo "$line" | awk '{ gsub(/[(),]/, " "); if (!($6 > 0 && $6 < 1280 && $7 > 0 && $7 < 1024 && $8 > 0.1 && $8 < 1.0 && $13 > 2000)) exit 1 }' ||
    fail "$side hand not where expected: $line"
done
"$copvk" umetrack-overlay "$quest" -o "$dir/o.png" --frame 999 >"$dir/out" 2>&1
[ $? -eq 2 ] && grep -q "the trajectory has 15 frames" "$dir/out" || fail "bad --frame not refused: $(cat "$dir/out")"
"$copvk" synth -o "$dir/sampled" --frames 40 --scale 0.5 --timeline-from "$data/timelines/hot3d_hit.json" --seed 2 >"$dir/out" 2>&1 ||
  fail "synth --timeline-from failed: $(cat "$dir/out")"
grep -q "timeline shaped like" "$dir/out" || fail "synth did not name the sampled timeline: $(cat "$dir/out")"
"$copvk" validate "$dir/sampled" >"$dir/out" 2>&1 || fail "sampled bundle does not validate: $(cat "$dir/out")"
if [ "$failures" -eq 0 ]; then echo "cli data: all checks passed"; fi
exit $((failures > 0))
