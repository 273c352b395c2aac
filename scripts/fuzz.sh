#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang, ASan and UBSan (build-fuzz/), seeds them
# with small valid files copvk makes itself, replays every input that once was a finding
# (fuzz/regressions/TARGET/), then fuzzes each target for SECONDS. Any crash, sanitizer report,
# hang (over 10 s an input) or allocation over 3 GiB fails the script and leaves the input in
# build-fuzz/findings/TARGET/; keep it as a regression case once fixed. docs/fuzzing.md.
#
# Usage: scripts/fuzz.sh [--seconds N] [--parallel P] [TARGET...]
#   (default 60 s a target, one at a time, every target; run scripts/build.sh first: the seeds
#   come from build/apps/copvk/copvk)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
parallel=1
targets=()
while (($#)); do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --parallel) parallel=$2; shift 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all=(obj gltf image npy hit_json topology priors poses timelines)
((${#targets[@]})) || targets=("${all[@]}")
copvk=${COPVK:-build/apps/copvk/copvk}
[ -x "$copvk" ] || { echo "fuzz.sh: $copvk is missing (run scripts/build.sh first)" >&2; exit 2; }

# -O1 with line tables: fast enough to fuzz, readable reports, a build of a few minutes.
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1" -DCMAKE_UNITY_BUILD=ON -DCOPVK_BUILD_TESTS=OFF \
  -DCOPVK_BUILD_FUZZERS=ON >/dev/null
cmake --build build-fuzz --target fuzzers -j "$(nproc)"

# Seeds: one small bundle and the files copvk writes and reads.
seeds=build-fuzz/seeds
if [ ! -e "$seeds/.complete" ]; then
  rm -rf "$seeds" && mkdir -p "$seeds"/{obj,gltf,image,npy,hit_json,topology,priors,poses,timelines}
  "$copvk" synth -o "$seeds/bundle" --frames 6 --timeline static:3,stable:3 --scale 0.1 --seed 3 >/dev/null
  "$copvk" run "$seeds/bundle" -o "$seeds/run" --iters 1 --frames 2 --render-size 32 --progress none >/dev/null
  cp "$seeds/bundle/object.obj" assets/sample_mug.obj "$seeds/obj/"
  printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2/1 4//1 3/1/1\nf -1 -2 -3\n' >"$seeds/obj/small.obj"
  cp "$seeds/run/scene.glb" "$seeds/gltf/"
  # Images at fuzz_image's camera, 64x48: a grey mask, an RGB picture, a float EXR.
  for ext in png exr; do
    "$copvk" render --mesh assets/sample_mug.obj --K 60,60,32,24 --size 64,48 \
      --pose 1,0,0,0,0,1,0,0,0,0,1,0.3,0,0,0,1 --out "$seeds/image/render.$ext" >/dev/null
  done
  python3 - "$seeds/image/rgb.png" <<'PY'
import struct, sys, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
# PNG 1.2: 8-bit RGB, filter 0 on every row.
rows = b"".join(b"\0" + b"".join(bytes((x * 4, y * 5, 128)) for x in range(64)) for y in range(48))
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 64, 48, 8, 2, 0, 0, 0))
                              + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
PY
  cp "$seeds/bundle"/*.npy "$seeds/npy/"
  python3 - "$seeds/npy/small.npz" <<'PY'
import struct, sys, zipfile
def npy(descr, shape, raw):  # NumPy format 1.0, written as NumPy does
    header = "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (descr, shape)
    header += " " * (63 - (10 + len(header)) % 64) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + raw
with zipfile.ZipFile(sys.argv[1], "w", zipfile.ZIP_DEFLATED) as z:
    z.writestr("v.npy", npy("<f8", "(3, 3)", struct.pack("<9d", 1, 0, 0, 0, 1, 0, 0, 0, 1)))
    z.writestr("f.npy", npy("<i4", "(6,)", struct.pack("<6i", *range(6))))
PY
  cp "$seeds/bundle/hit.json" "$seeds/hit_json/"
  cp "$seeds/bundle"/*topology*.json "$seeds/topology/"
  cp assets/priors/*.json "$seeds/priors/"
  cp "$seeds/run/poses.json" "$seeds/poses/"
  printf '[{"timeline_name": "P01_01_0", "cat": "mug", "total_start": 10, "total_end": 40, "segments": [{"st": 10, "ed": 20, "side": null, "ref": "scene_static"}, {"st": 20, "ed": 30, "side": "right", "ref": "inhand"}, {"st": 30, "ed": 40, "side": "left", "ref": "scene_dynamic"}]}]\n' >"$seeds/timelines/small.json"
  touch "$seeds/.complete"
fi
export COPVK_FUZZ_BUNDLE=$PWD/$seeds/bundle
export LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp

flags=(-timeout=10 -rss_limit_mb=3072 -malloc_limit_mb=3072 -max_len=65536)
fuzz_one() {
  local t=$1 bin=build-fuzz/fuzz/fuzz_$1
  local corpus=build-fuzz/corpus/$t findings=build-fuzz/findings/$t log=build-fuzz/logs/$t.log
  mkdir -p "$corpus" "$findings" build-fuzz/logs
  if [ -d "fuzz/regressions/$t" ] && [ -n "$(ls -A "fuzz/regressions/$t")" ]; then
    "$bin" "${flags[@]}" -artifact_prefix="$findings/" fuzz/regressions/"$t"/* >"$log.regressions" 2>&1 ||
      { echo "FAIL $t: a regression case fails again (build-fuzz/logs/$t.log.regressions)"; return 1; }
  fi
  if ! "$bin" "${flags[@]}" -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" "$seeds/$t" >"$log" 2>&1; then
    echo "FAIL $t: a finding, kept in $findings/ (log build-fuzz/logs/$t.log)"
    return 1
  fi
  local runs rate
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  echo "ok $t: $runs executions in ${seconds} s ($rate/s), corpus $(ls "$corpus" | wc -l) inputs"
}
export -f fuzz_one
export seconds seeds
status=0
printf '%s\n' "${targets[@]}" | xargs -P "$parallel" -I{} bash -c "$(declare -p flags); fuzz_one {}" || status=1
exit $status
