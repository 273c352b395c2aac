#!/usr/bin/env bash
# copvk batch end to end (docs/batch.md): shards from --shard, Slurm's and Kubernetes' variables
# give each bundle to exactly one task and the same files as a serial `copvk run`; a batch
# killed at any point and started again loses and redoes no finished bundle; a failing bundle
# is recorded and does not stop the others; a bundle claimed by a live task is left to it.
# Usage: test_batch.sh COPVK_BINARY
set -uo pipefail
copvk=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
opts=(--iters 6 --frames 3 --render-size 48 --progress none)
names=(b1 b2 b3)
for s in 1 2 3; do
  "$copvk" synth -o "$dir/set/b$s" --seed "$s" --timeline static:8,unstable:6,stable:8 >/dev/null 2>&1 ||
    fail "synth seed $s"
  "$copvk" run "$dir/set/b$s" -o "$dir/serial/b$s" "${opts[@]}" >/dev/null 2>&1 || fail "serial run b$s"
done
# same_as_serial OUT: every bundle's output equals the serial run's, file for file (run.json
# holds timings and is left out).
same_as_serial() {
  local out=$1 n
  for n in "${names[@]}"; do
    [ -f "$out/$n/DONE" ] || { fail "$out/$n has no DONE"; continue; }
    diff <(cd "$dir/serial/$n" && find . -type f ! -name run.json | sort | xargs md5sum) \
      <(cd "$out/$n" && find . -type f ! -name run.json | sort | xargs md5sum) >/dev/null ||
      fail "$out/$n differs from the serial run"
  done
}
# counts LOG: how many bundles a task finished and skipped, as "finished skipped".
counts() { sed -n 's/^copvk batch: \([0-9]*\) finished, \([0-9]*\) already done.*/\1 \2/p' "$1"; }

# Two tasks of --shard i/2 side by side, then the kubelet's and Slurm's variables.
"$copvk" batch "$dir"/set/b* -o "$dir/two" --shard 0/2 "${opts[@]}" >"$dir/s0" 2>&1 &
"$copvk" batch "$dir"/set/b* -o "$dir/two" --shard 1/2 "${opts[@]}" >"$dir/s1" 2>&1
wait $! || fail "shard 0/2 failed: $(cat "$dir/s0")"
[ "$(counts "$dir/s0")" = "2 0" ] || fail "shard 0/2 did not run 2 bundles: $(cat "$dir/s0")"
[ "$(counts "$dir/s1")" = "1 0" ] || fail "shard 1/2 did not run 1 bundle: $(cat "$dir/s1")"
same_as_serial "$dir/two"
printf '# the set\nset/b3\n\nset/b1\n%s/set/b2\n' "$dir" >"$dir/list.txt"
for i in 0 1 2; do
  JOB_COMPLETION_INDEX=$i COPVK_SHARD_COUNT=3 "$copvk" batch --list "$dir/list.txt" -o "$dir/k8s" \
    "${opts[@]}" >"$dir/k$i" 2>&1 || fail "Indexed Job completion $i failed: $(cat "$dir/k$i")"
  grep -q "Indexed Job completion $i: 1 of 3 bundles" "$dir/k$i" || fail "completion $i: $(cat "$dir/k$i")"
  grep -q "\] ${names[$i]}$" "$dir/k$i" || fail "completion $i did not run ${names[$i]}"
done
same_as_serial "$dir/k8s"
SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_STEP=2 SLURM_ARRAY_TASK_COUNT=3 \
  "$copvk" batch --list "$dir/list.txt" -o "$dir/k8s" "${opts[@]}" >"$dir/slurm" 2>&1 ||
  fail "Slurm task failed: $(cat "$dir/slurm")"
grep -q "Slurm array task 7: 1 of 3 bundles" "$dir/slurm" || fail "Slurm task 7: $(cat "$dir/slurm")"
grep -q "b2: already done with these settings" "$dir/slurm" || fail "Slurm task 7 redid b2"

# Killed at any point, then started again: what finished stays, and is not redone.
for delay in 0.5 2 4; do
  out="$dir/killed$delay"
  "$copvk" batch "$dir"/set/b* -o "$out" "${opts[@]}" >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null
  before=$(cd "$out" 2>/dev/null && for n in "${names[@]}"; do [ -f "$n/DONE" ] && stat -c "$n %i %Y" "$n/DONE"; done)
  finished_before=$(printf '%s' "$before" | grep -c . || true)
  "$copvk" batch "$dir"/set/b* -o "$out" "${opts[@]}" >"$dir/again" 2>&1 || fail "restart after $delay s: $(cat "$dir/again")"
  [ "$(counts "$dir/again")" = "$((3 - finished_before)) $finished_before" ] ||
    fail "restart after $delay s ($finished_before finished before): $(cat "$dir/again")"
  after=$(cd "$out" && for n in "${names[@]}"; do grep -q "^$n " <<<"$before" && stat -c "$n %i %Y" "$n/DONE"; done)
  [ "$before" = "$after" ] || fail "restart after $delay s rewrote a finished bundle: $before / $after"
  same_as_serial "$out"
  ls -a "$out" | grep -q partial && fail "restart after $delay s left a staging folder"
done

# Settings that differ are a different run: everything is redone.
"$copvk" batch "$dir"/set/b* -o "$dir/two" --iters 5 --frames 3 --render-size 48 --progress none \
  >"$dir/other" 2>&1 || fail "batch with other settings: $(cat "$dir/other")"
[ "$(counts "$dir/other")" = "3 0" ] || fail "other settings did not redo: $(cat "$dir/other")"

# A bundle that fails is recorded, the others finish, the exit code says so; fixed, it runs.
cp -r "$dir/set" "$dir/broken"
mv "$dir/broken/b2/hit.json" "$dir/broken/b2/hit.json.away"
echo '{"version": ' >"$dir/broken/b2/hit.json"
"$copvk" batch "$dir"/broken/b* -o "$dir/fails" "${opts[@]}" >"$dir/f" 2>&1
code=$?
[ "$code" -eq 6 ] || fail "a failed bundle: exit $code, expected 6: $(cat "$dir/f")"
grep -q "1 failed" "$dir/f" || fail "no failure counted: $(cat "$dir/f")"
[ -f "$dir/fails/b1/DONE" ] && [ -f "$dir/fails/b3/DONE" ] || fail "the other bundles did not finish"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['exit_code']==2 and 'hit.json' in r['error'], r" \
  "$dir/fails/b2/FAILED" || fail "FAILED does not record the error and exit code 2"
[ -f "$dir/fails/b2/DONE" ] && fail "a failed bundle has DONE"
# eval over the batch: the finished outputs with their bundles, the failed one named.
"$copvk" eval --batch "$dir/fails" --json "$dir/eval.json" >"$dir/ev" 2>&1 || fail "eval --batch: $(cat "$dir/ev")"
grep -q "fails/b2: left out (its run failed" "$dir/ev" || fail "eval --batch did not name the failed b2"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert len(r['runs'])==2, r.keys()" "$dir/eval.json" ||
  fail "eval --batch did not evaluate b1 and b3"
mv "$dir/broken/b2/hit.json.away" "$dir/broken/b2/hit.json"
"$copvk" batch "$dir"/broken/b* -o "$dir/fails" "${opts[@]}" >"$dir/f2" 2>&1 || fail "fixed: $(cat "$dir/f2")"
[ "$(counts "$dir/f2")" = "1 2" ] || fail "the fixed bundle was not the only one run: $(cat "$dir/f2")"
[ -f "$dir/fails/b2/FAILED" ] && fail "FAILED is left after the bundle finished"

# A bundle claimed by a live task is left to it.
flock "$dir/two/.b1.claim.lock" sleep 30 &
holder=$!
sleep 0.3
"$copvk" batch "$dir"/set/b1 -o "$dir/two" "${opts[@]}" >"$dir/busy" 2>&1
code=$?
kill "$holder" 2>/dev/null
[ "$code" -eq 6 ] && grep -q "b1: busy" "$dir/busy" || fail "a claimed bundle: exit $code: $(cat "$dir/busy")"

# SIGTERM (scancel) stops a task cleanly with 130.
"$copvk" batch "$dir"/set/b* -o "$dir/term" --iters 100000 --frames 3 --render-size 48 --progress none >"$dir/t" 2>&1 &
pid=$!
sleep 3
kill -TERM "$pid"
wait "$pid"
code=$?
[ "$code" -eq 130 ] || fail "SIGTERM: exit $code, expected 130: $(cat "$dir/t")"

# Bad shards and lists are clear errors.
check_error() {
  local needle=$1
  shift
  "$@" >"$dir/e" 2>&1
  local code=$?
  [ "$code" -eq 2 ] && grep -q -- "$needle" "$dir/e" || fail "$*: exit $code, expected 2 and '$needle': $(cat "$dir/e")"
}
check_error "--shard '3/3': expected i/n\|task 3 of 3" "$copvk" batch "$dir/set/b1" -o "$dir/x" --shard 3/3
check_error "COPVK_SHARD_COUNT is not set" env JOB_COMPLETION_INDEX=0 "$copvk" batch "$dir/set/b1" -o "$dir/x"
check_error "are both named 'b1'" "$copvk" batch "$dir/set/b1" "$dir/broken/b1" -o "$dir/x"
check_error "no bundles given" "$copvk" batch -o "$dir/x"
check_error "cannot read the bundle list" "$copvk" batch --list "$dir/none.txt" -o "$dir/x"

if [ "$failures" -ne 0 ]; then
  echo "$failures batch check(s) failed"
  exit 1
fi
echo "batch: all checks passed"
