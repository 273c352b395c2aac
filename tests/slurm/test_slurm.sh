#!/usr/bin/env bash
# copvk batch under a real Slurm (docs/batch.md): a single-node cluster from Debian's packages
# (munge, slurmctld, slurmd) on this machine, an array of three tasks over three generated
# bundles through deploy/slurm/copvk_batch.sbatch, one task cancelled mid-run, the array
# submitted again: every bundle finishes once and equals a serial `copvk run`.
# Usage: test_slurm.sh COPVK_BINARY REPOSITORY_ROOT. Needs root (it starts the daemons); exits
# 77 (skipped) where Slurm is not installed or not root, unless CI=true, where that fails.
set -uo pipefail
copvk=$(realpath "$1")
root=$(realpath "$2")
skip() {
  if [ "${CI:-}" = true ]; then echo "FAIL: $* (CI=true: the Slurm test must run)"; exit 1; fi
  echo "SKIPPED: $*"
  exit 77
}
for tool in munged slurmctld slurmd sbatch squeue scancel; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (apt-get install slurm-wlm munge)"
done
[ "$(id -u)" -eq 0 ] || skip "starting slurmctld and slurmd needs root"

dir=$(mktemp -d)
chmod 755 "$dir"
pids=()
cleanup() {
  scancel --full --quiet --user=root 2>/dev/null
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  rm -rf "$dir"
}
trap cleanup EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# munge: the key Debian's package made, else one of our own; a socket of our own.
mkdir -p "$dir/munge"
chown munge:munge "$dir/munge" 2>/dev/null
if [ ! -s /etc/munge/munge.key ]; then
  mungekey --create --keyfile="$dir/munge/munge.key" || skip "cannot create a munge key"
  chown munge:munge "$dir/munge/munge.key"
  key="$dir/munge/munge.key"
else
  key=/etc/munge/munge.key
fi
socket="$dir/munge/munge.socket"
runuser -u munge -- munged --foreground --force --key-file="$key" --socket="$socket" \
  --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/seed" >"$dir/munge/munged.log" 2>&1 &
pids+=($!)

host=$(hostname -s)
cpus=$(nproc)
memory=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 - 1024))
port=$((20000 + RANDOM % 20000))
mkdir -p "$dir/state" "$dir/spool" "$dir/logs"
cat >"$dir/slurm.conf" <<CONF
ClusterName=copvktest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/logs/slurmctld.log
SlurmdLogFile=$dir/logs/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
KillWait=10
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
export SLURM_CONF="$dir/slurm.conf"
sleep 1
slurmctld -D -i >"$dir/logs/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N "$host" >"$dir/logs/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 60); do
  sinfo -h -o "%T" 2>/dev/null | grep -q "idle" && break
  sleep 1
done
sinfo -h -o "%T" 2>/dev/null | grep -q "idle" ||
  { cat "$dir"/logs/*; fail "the single-node cluster did not come up"; exit 1; }

# Three bundles, and each one's serial run.
opts=(--iters 30 --frames 4 --render-size 64)
for s in 1 2 3; do
  "$copvk" synth -o "$dir/set/b$s" --seed "$s" --timeline static:10,unstable:8,stable:10 >/dev/null 2>&1 ||
    fail "synth seed $s"
  "$copvk" run "$dir/set/b$s" -o "$dir/serial/b$s" "${opts[@]}" --progress none >/dev/null 2>&1 ||
    fail "serial run b$s"
done
ls -d "$dir"/set/b* >"$dir/bundles.txt"

# wait_job ID: until none of the array's tasks is pending or running.
wait_job() {
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$1" -o %i 2>/dev/null)" ] && return 0
    sleep 1
  done
  fail "job $1 did not end"
}
export COPVK="$copvk"
cd "$dir"
# One CPU per task: the three tasks run side by side where there are cores, else queue.
job=$(sbatch --parsable --array=0-2 --cpus-per-task=1 --mem=2G --chdir="$dir" \
  "$root/deploy/slurm/copvk_batch.sbatch" "$dir/bundles.txt" "$dir/out" "${opts[@]}")
[ -n "$job" ] || { fail "sbatch refused the array"; exit 1; }
# Cancel task 1 once it has started optimising.
for _ in $(seq 300); do
  grep -q "visit 1/" "copvk-batch-${job}_1.log" 2>/dev/null && break
  sleep 0.2
done
scancel "${job}_1"
wait_job "$job"
grep -q "^copvk: interrupted" "copvk-batch-${job}_1.log" ||
  fail "the cancelled task did not stop cleanly: $(cat "copvk-batch-${job}_1.log")"
[ -f "$dir/out/b2/DONE" ] && fail "the cancelled task's bundle has DONE"
for i in 0 2; do
  grep -q "1 finished, 0 already done" "copvk-batch-${job}_$i.log" ||
    fail "task $i did not finish its bundle: $(cat "copvk-batch-${job}_$i.log")"
done
before=$(stat -c "%i %Y" "$dir/out/b1/DONE" "$dir/out/b3/DONE")

again=$(sbatch --parsable --array=0-2 --cpus-per-task=1 --mem=2G --chdir="$dir" \
  "$root/deploy/slurm/copvk_batch.sbatch" "$dir/bundles.txt" "$dir/out" "${opts[@]}")
wait_job "$again"
grep -q "1 finished, 0 already done" "copvk-batch-${again}_1.log" ||
  fail "task 1 did not finish b2 on resubmission: $(cat "copvk-batch-${again}_1.log")"
for i in 0 2; do
  grep -q "0 finished, 1 already done" "copvk-batch-${again}_$i.log" ||
    fail "task $i redid its bundle: $(cat "copvk-batch-${again}_$i.log")"
done
[ "$before" = "$(stat -c "%i %Y" "$dir/out/b1/DONE" "$dir/out/b3/DONE")" ] ||
  fail "a finished bundle was rewritten"
for n in b1 b2 b3; do
  diff <(cd "$dir/serial/$n" && find . -type f ! -name run.json | sort | xargs md5sum) \
    <(cd "$dir/out/$n" && find . -type f ! -name run.json | sort | xargs md5sum) >/dev/null ||
    fail "$n differs from the serial run"
done
if [ "$failures" -ne 0 ]; then
  echo "$failures Slurm check(s) failed; logs:"
  tail -n 20 "$dir"/logs/* "$dir"/copvk-batch-*.log
  exit 1
fi
echo "slurm: all checks passed"
