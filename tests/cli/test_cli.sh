#!/usr/bin/env bash
# End-to-end checks of the copvk command line: outputs, exit codes and error messages.
# Usage: test_cli.sh COPVK_BINARY SAMPLE_MESH
set -uo pipefail
copvk=$1
mesh=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# run EXPECTED_EXIT NEEDLE ARGS...: runs copvk, checks the exit code and that stderr+stdout
# contain NEEDLE, and that the validation layer said nothing.
run() {
  local expected=$1 needle=$2
  shift 2
  "$copvk" "$@" >"$dir/out" 2>&1
  local code=$?
  [ "$code" -eq "$expected" ] || fail "copvk $* exited $code, expected $expected: $(cat "$dir/out")"
  grep -q -- "$needle" "$dir/out" || fail "copvk $* output lacks '$needle': $(cat "$dir/out")"
  if grep -q "validation" "$dir/out"; then fail "validation message from copvk $*"; fi
}
# interrupt_after SECONDS ARGS...: Ctrl-C stops long work cleanly with exit code 130, saying so.
interrupt_after() {
  local seconds=$1
  shift
  "$copvk" "$@" >"$dir/int" 2>&1 &
  local pid=$!
  sleep "$seconds"
  kill -INT "$pid"
  wait "$pid"
  local code=$?
  [ "$code" -eq 130 ] || fail "interrupted copvk $* exited $code, expected 130: $(cat "$dir/int")"
  grep -q "copvk: interrupted" "$dir/int" || fail "interrupted copvk $* did not say so: $(cat "$dir/int")"
}
pose="1,0,0,0,0,1,0,0,0,0,1,0.3,0,0,0,1"
# --help shows each option's default.
run 0 "--iters INT:INT in \[0 - 100000\]=200" run --help
run 0 "--progress TEXT=auto" run --help
run 0 "--seed UINT=1" synth --help
run 0 "chosen:" devices
run 0 "wrote" render --mesh "$mesh" --K 300,300,32,24 --size 64,48 --pose "$pose" --out "$dir/s.png"
[ -s "$dir/s.png" ] || fail "no PNG written"
run 0 "wrote" render --mesh "$mesh" --K 300,300,32,24 --size 64,48 --pose "$pose" --out "$dir/s.exr"
[ -s "$dir/s.exr" ] || fail "no EXR written"
# A target mask: the silhouette of a shifted pose, thresholded by the PNG writer's rounding.
run 0 "wrote" render --mesh "$mesh" --K 300,300,34,24 --size 64,48 --pose "$pose" --out "$dir/t.png"
run 0 "loss" render --mesh "$mesh" --K 300,300,32,24 --size 64,48 --pose "$pose" \
  --target "$dir/t.png" --out "$dir/s2.tif" --grad "$dir/g.json"
grep -q '"grad_vertices_obj"' "$dir/g.json" || fail "gradient JSON lacks grad_vertices_obj"
grep -q '"loss"' "$dir/g.json" || fail "gradient JSON lacks loss"
ls "$dir" | grep -q tmp && fail "temporary files left behind: $(ls "$dir")"
run 2 "expected 16" render --mesh "$mesh" --K 300,300,32,24 --size 64,48 --pose 1,2,3 --out "$dir/x.png"
run 2 "--size 4294967360,64: expected two whole numbers W,H from 1 to 16384" render --mesh "$mesh" --K 300,300,32,24 \
  --size 4294967360,64 --pose "$pose" --out "$dir/x.png"
run 2 "--K" render --mesh "$mesh" --K 300,abc,32,24 --size 64,48 --pose "$pose" --out "$dir/x.png"
run 2 "needs --target" render --mesh "$mesh" --K 300,300,32,24 --size 64,48 --pose "$pose" --out "$dir/x.png" --grad "$dir/x.json"
run 2 ".png, .exr" render --mesh "$mesh" --K 300,300,32,24 --size 64,48 --pose "$pose" --out "$dir/x.bmp"
run 2 "missing.obj" render --mesh "$dir/missing.obj" --K 300,300,32,24 --size 64,48 --pose "$pose" --out "$dir/x.png"
run 2 "expected the render size" render --mesh "$mesh" --K 300,300,32,24 --size 32,32 --pose "$pose" --target "$dir/t.png" --out "$dir/x.png"
run 2 "no usable device name contains" devices --device no-such-gpu
[ -e "$dir/x.png" ] && fail "a failed command wrote its output"
run 0 '"images_per_s_forward_backward"' bench render --mesh "$mesh" --size 32 --batch 4 --repeat 1
run 0 '"stable_grasp_ms"' bench geometry --mesh "$mesh" --frames 3,9 --inits 2 --contacts 16 --repeat 1
# Bundles written by another tool (NumPy, Python's json, zlib PNGs) validate; broken ones name
# the file and what was expected.
python=python3
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c "import numpy" 2>/dev/null; then python=$candidate; break; fi
done
"$python" "$(dirname "$0")/write_bundle.py" "$dir/numpy-bundle" || fail "write_bundle.py failed"
run 0 "ok: written by numpy: 4 frames" validate "$dir/numpy-bundle"
run 0 "right (12 vertices, detected in 3 frames)" validate "$dir/numpy-bundle"
"$python" "$(dirname "$0")/write_bundle.py" "$dir/broken-bundle" --broken || fail "write_bundle.py failed"
run 2 "right_vertices.npy: shape (3, 12, 3); expected (F, V, 3) with F = 4" validate "$dir/broken-bundle"
run 2 "12.png: is 72x60; expected the camera's 80x60" validate "$dir/broken-bundle"
# MANO: a MANO-shaped pickle with chumpy arrays converts (scripts/mano_to_npz.py), and
# mano-topology writes the bundle's hand_topology.json from it with the shipped contact regions.
"$python" "$(dirname "$0")/write_fake_mano_pkl.py" "$dir/mano.pkl" || fail "write_fake_mano_pkl.py failed"
"$python" "$(dirname "$0")/../../scripts/mano_to_npz.py" "$dir/mano.pkl" "$dir/mano.npz" >"$dir/conv" 2>&1 ||
  fail "mano_to_npz.py failed: $(cat "$dir/conv")"
run 0 "1538 faces, 8 contact regions" mano-topology "$dir/mano.npz" -o "$dir/hand_topology.json"
grep -q '"fingertip_regions":5' "$dir/hand_topology.json" || fail "hand_topology.json lacks fingertip_regions"
run 2 "not an .npz file" mano-topology "$dir/numpy-bundle/right_T.npy"
"$python" -c "import numpy as np; np.savez('$dir/other.npz', a=np.zeros(3))"
run 2 "has no 'v_template' array" mano-topology "$dir/other.npz"
run 2 "does not exist" validate "$dir/no-bundle"
mkdir -p "$dir/v2" && echo '{"copvk_hit": 2}' >"$dir/v2/hit.json"
run 2 "format version 2 is not supported" validate "$dir/v2"
# synth: a generated bundle validates; bad options are clear errors; an interrupted run leaves
# no partial bundle.
run 0 "wrote $dir/synth: 30 frames, 5 segments" synth -o "$dir/synth" --frames 30 --noise low --seed 4 --scale 0.5
run 0 "ok: synth_mug_seed4: 30 frames" validate "$dir/synth"
run 2 "exists and is not an empty directory" synth -o "$dir/synth" --frames 30
run 2 "--noise \"loud\": expected none, low, default or high" synth -o "$dir/s2" --noise loud
run 2 "--camera \"gopro\": expected epic or hot3d" synth -o "$dir/s2" --camera gopro
run 2 "--scale 2.000000: expected a fraction in (0, 1]" synth -o "$dir/s2" --scale 2
interrupt_after 4 synth -o "$dir/s3" --frames 2000 --camera hot3d
[ ! -e "$dir/s3" ] || fail "interrupted synth left $dir/s3"
if ls -a "$dir" | grep -q partial; then fail "interrupted synth left a partial directory"; fi
# grasps --write-bundle: the timeline eq. 1 finds replaces the bundle's, which still validates.
cp -r "$dir/synth" "$dir/regrasp"
run 0 "segments into $dir/regrasp/hit.json" grasps "$dir/regrasp" --write-bundle
run 0 "ok: synth_mug_seed4: 30 frames" validate "$dir/regrasp"
"$copvk" grasps "$dir/regrasp" >"$dir/out" 2>&1
found=$(grep "^found" "$dir/out" | sed 's/^found (tau 0.5)://')
grep -q "^bundle's: *$found\$" "$dir/out" || fail "the written timeline is not the one found: $(cat "$dir/out")"
grep -Eq "^  stable\((left|right)\) [0-9]+-[0-9]+ +[0-9.]+ cm off on average, [0-5]\.[0-9] of the regions within 0\.5 cm" "$dir/out" ||
  fail "grasps printed no fingertip gaps for the stable grasp: $(cat "$dir/out")"
# eval: a run directory without DONE is an interrupted run; a poses file must be JSON of the
# bundle's frames (tests/test_eval.cpp measures the metrics themselves).
mkdir -p "$dir/run"
echo '{"copvk_poses": 1, "frames": []}' >"$dir/run/poses.json"
run 2 "no DONE file: the run was interrupted or failed" eval "$dir/run" "$dir/synth"
touch "$dir/run/DONE"
run 2 "$dir/run/poses.json: frames: frame 0 of segment 0 has no record" eval "$dir/run" "$dir/synth"
echo '{"copvk_poses": 1, "frames": [' >"$dir/bad.json"
run 2 "$dir/bad.json: not valid JSON" eval "$dir/bad.json" "$dir/synth"
run 2 "expected a run's output directory or its poses.json" eval "$dir/none" "$dir/synth"
run 2 "expected pairs of OUT HIT_DIR; $dir/run has no bundle" eval "$dir/run" "$dir/synth" "$dir/run"
# priors: a generated bundle's stable grasp clusters into priors that read back; bundles
# without ground truth or without a stable segment are named (tests/test_grasp_priors.cpp
# checks the clustering itself).
run 0 "mug .*: [0-9]* samples from 1 bundles, 3 clusters (sizes" priors "$dir/synth" -o "$dir/priors.json" --k 3
grep -q "wrote $dir/priors.json: 1 (category, hand) groups" "$dir/out" || fail "priors summary: $(cat "$dir/out")"
grep -q '"copvk_priors": 1' "$dir/priors.json" || fail "priors.json lacks copvk_priors"
run 2 "$dir/numpy-bundle: no ground_truth.T_world_from_object" priors "$dir/numpy-bundle" -o "$dir/p2.json"
cp -r "$dir/synth" "$dir/nostable"
"$python" -c "
import json, sys
f = sys.argv[1]
doc = json.load(open(f))
doc['segments'] = doc['segments'][:1]
json.dump(doc, open(f, 'w'))" "$dir/nostable/hit.json"
run 2 "$dir/nostable: no stable segment" priors "$dir/synth" "$dir/nostable" -o "$dir/p2.json"
[ ! -e "$dir/p2.json" ] || fail "a failed priors run wrote its output"
# run: a short COP run fills its output directory, eval reads it; bad options and bundles are
# refused before anything is written; an interrupted run leaves no DONE.
run 0 "wrote $dir/cop: poses.json" run "$dir/synth" -o "$dir/cop" --iters 3 --frames 3 --render-size 64 --progress none
for f in poses.json segments.json run.json scene.glb; do
  [ -s "$dir/cop/$f" ] || fail "run did not write $f"
done
[ -e "$dir/cop/DONE" ] || fail "run did not write DONE"
[ "$(ls "$dir/cop/overlays" | wc -l)" -eq 30 ] || fail "expected 30 overlays, got $(ls "$dir/cop/overlays" | wc -l)"
run 0 "summary (segments)" eval "$dir/cop" "$dir/synth"
run 0 "wrote $dir/cop6: poses.json" run "$dir/synth" -o "$dir/cop6" --iters 2 --frames 2 --render-size 48 --lambda-phys-unstable 0 --progress none
"$python" - "$dir/cop6" <<'PY' || fail "--lambda-phys-unstable 0 left physical terms in an unstable segment"
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
settings = json.load(open(out / "run.json"))["settings"]
assert settings["lambda_phys_unstable"] == 0 and settings["lambda_phys"] == 1, settings
segs = json.load(open(out / "segments.json"))["segments"]
unstable = [i for s in segs if s["type"] == "unstable" for i in s["initialisations"]]
assert unstable and all(i["energies"]["push"] == 0 and i["energies"]["pull"] == 0 for i in unstable)
assert settings["into_unstable"] == "rest", settings
assert any(i["source"].endswith("(static), at rest") for i in unstable), unstable
assert settings["tracked_start"] == "on" and settings["unseen_hand"] == "fit", settings
stable = [i["source"] for s in segs if s["type"] == "stable" for i in s["initialisations"]]
assert any(s.startswith("tracked from segment ") and s.endswith(" frames by mask") for s in stable), stable
frames = json.load(open(out / "poses.json"))["frames"]
assert all(isinstance(f["mask_only"], bool) for f in frames), frames[0]
PY
run 0 "wrote $dir/cop10: poses.json" run "$dir/synth" -o "$dir/cop10" --iters 2 --frames 2 --render-size 48 --tracked-start off --unseen-hand interpolate --progress none
"$python" - "$dir/cop10" <<'PY' || fail "--tracked-start off or --unseen-hand interpolate did not hold"
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
settings = json.load(open(out / "run.json"))["settings"]
assert settings["tracked_start"] == "off" and settings["unseen_hand"] == "interpolate", settings
assert settings["unseen_hand_frames_fitted"] == 0, settings
segs = json.load(open(out / "segments.json"))["segments"]
assert not any(i["source"].startswith("tracked") for s in segs for i in s["initialisations"])
assert not any(f["mask_only"] for f in json.load(open(out / "poses.json"))["frames"])
PY
run 2 '--tracked-start "maybe": expected off, on' run "$dir/synth" -o "$dir/cop11" --tracked-start maybe
run 2 '--unseen-hand "guess": expected fit, interpolate' run "$dir/synth" -o "$dir/cop11" --unseen-hand guess
[ ! -e "$dir/cop11" ] || fail "a run refused for --tracked-start or --unseen-hand created its output directory"
run 0 "wrote $dir/cop8: poses.json" run "$dir/synth" -o "$dir/cop8" --iters 2 --frames 2 --render-size 48 --into-unstable hand --progress none
"$python" - "$dir/cop8" <<'PY' || fail "--into-unstable hand still started an unstable segment at rest"
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
assert json.load(open(out / "run.json"))["settings"]["into_unstable"] == "hand"
segs = json.load(open(out / "segments.json"))["segments"]
sources = [i["source"] for s in segs if s["type"] == "unstable" for i in s["initialisations"]]
assert any(s.endswith("(static)") for s in sources) and not any("at rest" in s for s in sources), sources
PY
run 2 '--into-unstable "still": expected hand, rest' run "$dir/synth" -o "$dir/cop9" --into-unstable still
[ ! -e "$dir/cop9" ] || fail "a run refused for --into-unstable created its output directory"
run 2 "--lambda-phys-unstable" run "$dir/synth" -o "$dir/cop7" --lambda-phys-unstable -1
[ ! -e "$dir/cop7" ] || fail "a run refused for --lambda-phys-unstable created its output directory"
run 2 "--method \"best\": expected cop, cop-noprop, dynamic, rigid" run "$dir/synth" -o "$dir/cop2" --method best
run 2 "$dir/none: does not exist" run "$dir/none" -o "$dir/cop3"
[ ! -e "$dir/cop3" ] || fail "a refused run created its output directory"
run 2 "$dir/nope.json: cannot open the priors file" run "$dir/synth" -o "$dir/cop5" --priors "$dir/nope.json"
interrupt_after 4 run "$dir/synth" -o "$dir/cop4" --iters 100000 --progress none
[ ! -e "$dir/cop4/DONE" ] || fail "an interrupted run wrote DONE"
# An output is replaced whole: an interrupted run into a complete one leaves it complete and
# as it was; while a run writes an output, a second one is refused.
before=$(cat "$dir/cop/DONE" "$dir/cop/poses.json" "$dir/cop/segments.json" | md5sum)
interrupt_after 4 run "$dir/synth" -o "$dir/cop" --iters 100000 --progress none
after=$(cat "$dir/cop/DONE" "$dir/cop/poses.json" "$dir/cop/segments.json" | md5sum)
[ "$before" = "$after" ] || fail "an interrupted run changed the earlier complete output"
ls -a "$dir" | grep -q '^\.cop\.partial-' && fail "an interrupted run left its staging folder"
"$copvk" run "$dir/synth" -o "$dir/cop" --iters 100000 --progress none >/dev/null 2>&1 &
writer=$!
for _ in $(seq 100); do [ -e "$dir/.cop.lock" ] && break; sleep 0.1; done
run 2 "$dir/cop: copvk (pid $writer on .*) is writing this output" run "$dir/synth" -o "$dir/cop" --iters 2 --progress none
kill -TERM "$writer"
wait "$writer"
[ "$before" = "$(cat "$dir/cop/DONE" "$dir/cop/poses.json" "$dir/cop/segments.json" | md5sum)" ] ||
  fail "a terminated run changed the earlier complete output"
# eval knows the bundle a run's poses came from, even where frames and segments fit another.
cp -r "$dir/synth" "$dir/renamed"
sed -i 's/"name": *"synth_mug_seed4"/"name": "renamed"/' "$dir/renamed/hit.json"
run 2 "bundle.sha256: these poses were made from the bundle \"synth_mug_seed4\"" eval "$dir/cop" "$dir/renamed"
# Paths in a bundle stay inside it unless the user allows otherwise.
cp -r "$dir/synth" "$dir/outside"
mv "$dir/outside/object.obj" "$dir/object-elsewhere.obj"
sed -i 's#"mesh": *"object.obj"#"mesh": "../object-elsewhere.obj"#' "$dir/outside/hit.json"
run 2 "object.mesh: names ../object-elsewhere.obj, which resolves outside the bundle" validate "$dir/outside"
run 0 "ok: synth_mug_seed4" validate "$dir/outside" --allow-outside-paths
# Out of memory is its own exit code: a 250 MB hit.json (within the JSON limit) under a 600 MB
# address space.
mkdir -p "$dir/oom" && truncate -s 250M "$dir/oom/hit.json"
bash -c 'ulimit -v 600000 && exec "$@"' _ "$copvk" validate "$dir/oom" >"$dir/out" 2>&1
code=$?
{ [ "$code" -eq 5 ] && grep -q "copvk: error: out of memory" "$dir/out"; } ||
  fail "validate out of memory exited $code, expected 5: $(head -c 300 "$dir/out")"
# hitbench: a tiny fixed set, every method's runs and tables; with every initialisation run to
# the end, propagation only adds starts, so COP's chosen start never has a lower IoU than
# COP without propagation in any segment.
run 0 "wrote $dir/hb/hitbench.md" hitbench -o "$dir/hb" --hits 2 --length 40 --iters 8 --frames 3 \
  --render-size 48 --methods cop,cop-noprop,homan --keep 0 --objects '' --timelines ''
"$python" - "$dir/hb" <<'PY' || fail "hitbench's results break an ordering that must hold"
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
bench = json.load(open(out / "hitbench.json"))
assert set(bench["methods"]) == {"cop", "cop-noprop", "homan"}, bench["methods"].keys()
assert bench["settings"]["select"] == "iou" and bench["settings"]["keep"] == 0, bench["settings"]
counts = {m: sum(len(r["segments"]) for r in v["eval"]["runs"]) for m, v in bench["methods"].items()}
assert len(set(counts.values())) == 1 and counts["cop"] >= 2 * 3, counts
for hit in bench["hits"]:
    chosen = {}
    for m in ("cop", "cop-noprop"):
        segs = json.load(open(out / "runs" / m / hit["name"] / "segments.json"))["segments"]
        chosen[m] = [s["initialisations"][s["chosen"]]["iou"] for s in segs]
    for a, b in zip(chosen["cop"], chosen["cop-noprop"]):
        assert a >= b - 1e-4, (hit["name"], chosen)
    for m in bench["methods"]:
        segs = json.load(open(out / "runs" / m / hit["name"] / "segments.json"))["segments"]
        adds = [i["ground_truth_add_m"] for s in segs for i in s["initialisations"]]
        assert all(a >= 0 for a in adds) and len(adds) >= len(segs), (m, hit["name"], adds)
for m, v in bench["methods"].items():
    assert set(v["choice"]) <= {"all", "static", "unstable", "stable"}, (m, v["choice"])
    assert "all" in v["choice"], (m, v["choice"])
    for t, c in v["choice"].items():
        assert c["best_add10_percent"] >= c["chosen_add10_percent"], (m, t, c)
md = (out / "hitbench.md").read_text()
for needle in ("Table 2", "Table 4", "Table 5", "Wall time per segment", "| homan |",
               "lambda_phys 1 (in unstable segments 0)", "static poses into unstable segments at rest",
               "The choice against the optimisation"):
    assert needle in md, needle
PY
run 2 "--methods: \"best\": expected cop" hitbench -o "$dir/hb2" --methods cop,best
run 2 "--select \"nope\": expected iou, mask" hitbench -o "$dir/hb3" --select nope
[ ! -e "$dir/hb3" ] || fail "hitbench with a bad --select wrote $dir/hb3"
run 2 "$dir/hb: exists and is not an empty directory" hitbench -o "$dir/hb" --hits 1
interrupt_after 3 bench render --mesh "$mesh" --size 32 --batch 4 --repeat 1000000
if [ "$failures" -eq 0 ]; then echo "cli: all checks passed"; fi
exit $((failures > 0))
