#!/usr/bin/env bash
# Command-line checks on the real data in ../shared/data: UmeTrack hands of the HOT3D sample
# drawn from the headset camera, synthetic timelines shaped like the published ones, and the
# HOT3D sample imported as a bundle.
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
# The WebXR hand from its glTF file: a bundle that validates and says which hand made it; a
# glTF that is no hand (a YCB object) is refused as bad input.
"$copvk" synth -o "$dir/webxr" --frames 30 --scale 0.5 --timeline static:10,stable:20 --seed 3 \
  --hand-model "$data/hands/webxr-generic-hand/right.glb" >"$dir/out" 2>&1 ||
  fail "synth --hand-model right.glb failed: $(cat "$dir/out")"
"$copvk" validate "$dir/webxr" >"$dir/out" 2>&1 || fail "the WebXR bundle does not validate: $(cat "$dir/out")"
grep -q '"hand_model": "webxr"' "$dir/webxr/synth.json" || fail "synth.json does not name the WebXR hand"
ycb=$data/ycb/005_tomato_soup_can_textured.gltf
"$copvk" synth -o "$dir/nohand" --frames 30 --scale 0.5 --hand-model "$ycb" >"$dir/out" 2>&1
[ $? -eq 2 ] && grep -q "no skinned mesh" "$dir/out" || fail "a glTF with no hand not refused: $(cat "$dir/out")"
# scripts/gpu_bench.sh gives no GPU figure from a CPU device: exit 3, nothing measured.
if "$copvk" devices | grep -A1 '^\*' | grep -q 'type cpu'; then
  COPVK=$copvk bash "$(dirname "$0")/../../scripts/gpu_bench.sh" --out "$dir/gpu" >"$dir/out" 2>&1
  [ $? -eq 3 ] && grep -q "the best Vulkan device is a CPU" "$dir/out" && [ ! -e "$dir/gpu/render.json" ] ||
    fail "gpu_bench.sh on a CPU device: $(cat "$dir/out")"
fi
# The HOT3D sample as a bundle: masks rendered from the real poses, the right hand holding the
# mouse in every frame (measured: 112-183 in-contact vertices, 2,467-3,549 object pixels).
bundle=$dir/hot3d
"$copvk" import-hot3d-sample "$quest" -o "$bundle" >"$dir/out" 2>&1 ||
  fail "import-hot3d-sample failed: $(cat "$dir/out")"
grep -q "^object: mouse (265826671143948), the one the hands touch in most frames" "$dir/out" ||
  fail "import did not choose the mouse: $(cat "$dir/out")"
grep -q "^contact frames per object:.* mouse 15 " "$dir/out" || fail "mouse not touched in 15 frames: $(cat "$dir/out")"
grep "^right hand in-contact vertices per frame:" "$dir/out" | awk -F: '{ n = split($2, v, " "); if (n != 15) exit 1; for (i = 1; i <= n; i++) if (v[i] < 50 || v[i] > 300) exit 1 }' ||
  fail "right hand contacts out of range: $(cat "$dir/out")"
grep "^left hand in-contact vertices per frame:" "$dir/out" | awk -F: '{ n = split($2, v, " "); if (n != 15) exit 1; for (i = 1; i <= n; i++) if (v[i] != 0) exit 1 }' ||
  fail "left hand should touch nothing: $(cat "$dir/out")"
grep "^object pixels per frame:" "$dir/out" | awk -F: '{ n = split($2, v, " "); if (n != 15) exit 1; for (i = 1; i <= n; i++) if (v[i] < 1500 || v[i] > 6000) exit 1 }' ||
  fail "object mask sizes out of range: $(cat "$dir/out")"
grep -q "^segments (eq. 1, tau 0.5): stable(right) 0-14$" "$dir/out" || fail "unexpected timeline: $(cat "$dir/out")"
"$copvk" validate "$bundle" >"$dir/out" 2>&1 || fail "HOT3D bundle does not validate: $(cat "$dir/out")"
grep -q "15 frames (15 with the object visible), 1 segments (1 stable)" "$dir/out" ||
  fail "validate summary unexpected: $(cat "$dir/out")"
"$copvk" grasps "$bundle" >"$dir/out" 2>&1 || fail "grasps failed on the HOT3D bundle: $(cat "$dir/out")"
grep -q "^right hand: in contact in 15 of 15 frames" "$dir/out" &&
  grep -q "^left hand: in contact in 0 of 15 frames" "$dir/out" &&
  grep -q "^found (tau 0.5): stable(right) 0-14$" "$dir/out" &&
  grep -q "^bundle's: *stable(right) 0-14$" "$dir/out" || fail "grasps output unexpected: $(cat "$dir/out")"
[ "$(ls "$bundle/masks/object" | wc -l)" -eq 15 ] || fail "expected 15 object masks"
"$copvk" import-hot3d-sample "$quest" -o "$dir/bad" --object spoon >"$dir/out" 2>&1
[ $? -eq 2 ] && grep -q "expected one of .*mouse (265826671143948)" "$dir/out" ||
  fail "unknown --object not refused: $(cat "$dir/out")"
"$copvk" import-hot3d-sample "$data/hot3d_sample/Aria/P0003_c701bd11" -o "$dir/bad" >"$dir/out" 2>&1
[ $? -eq 2 ] && grep -q "camera_models.json: missing" "$dir/out" || fail "Aria clip not refused: $(cat "$dir/out")"
[ -z "$(ls -A "$dir" | grep -e bad -e partial)" ] || fail "a refused import left files: $(ls -A "$dir")"
if [ "$failures" -eq 0 ]; then echo "cli data: all checks passed"; fi
exit $((failures > 0))
