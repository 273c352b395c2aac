#!/bin/bash
# One task of a copvk batch per array index (docs/batch.md). Submit with one index per task:
#   sbatch --array=0-$((TASKS - 1)) deploy/slurm/copvk_batch.sbatch LIST OUT [copvk run options]
# Each task takes its share of LIST from SLURM_ARRAY_TASK_{ID,MIN,STEP,COUNT}. Submitting again
# (after a cancel, a failure or a time limit) skips every bundle already done with the same
# settings, and a requeued task after a node failure picks up where the dead one stopped.
#SBATCH --job-name=copvk-batch
#SBATCH --array=0-2
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=12:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=copvk-batch-%A_%a.log
set -euo pipefail
if (($# < 2)); then
  echo "usage: sbatch --array=0-N deploy/slurm/copvk_batch.sbatch LIST OUT [copvk run options]" >&2
  exit 2
fi
list=$1
out=$2
shift 2
# scancel sends SIGTERM: copvk stops between steps, leaves nothing half-written, exits 130.
exec "${COPVK:-copvk}" batch --list "$list" -o "$out" --progress lines "$@"
