#!/usr/bin/env bash
# One sweep as a Slurm job array of independent shards, for clusters where ranks cannot
# reach each other or for preemptible queues: array task i computes the points with
# index % N == i into its own file OUT_DIR/shard-i.db; `slurm_merge.sbatch` then merges
# them. A re-run (or requeued) task resumes its shard.
#
#   sbatch --array=0-15 sweeps/cluster/slurm_shards.sbatch SPEC OUT_DIR 16
#   (or sweeps/cluster/submit_shards.sh SPEC OUT_DIR 16, which also submits the merge)
#
# N is given, not taken from the array: a task resubmitted alone (--array=3) must still
# compute shard 3 of 16. Two minutes before the time limit Slurm sends USR1; the task
# commits, exits 130 and requeues itself.
#
# Environment: CTRLSWEEP (the program; default `ctrlsweep` on PATH).
#SBATCH --job-name=ctrlsweep-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=4:00:00
#SBATCH --signal=B:USR1@120
#SBATCH --requeue
#SBATCH --output=ctrlsweep-shard-%A_%a.log
set -euo pipefail

spec=${1:?usage: slurm_shards.sbatch SPEC OUT_DIR N}
out_dir=${2:?usage: slurm_shards.sbatch SPEC OUT_DIR N}
count=${3:?usage: slurm_shards.sbatch SPEC OUT_DIR N}
ctrlsweep=${CTRLSWEEP:-ctrlsweep}
shard=${SLURM_ARRAY_TASK_ID:?not a Slurm array task (SLURM_ARRAY_TASK_ID is not set)}
threads=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$out_dir"

warnings=0
run=
trap 'warnings=$((warnings + 1)); [ -n "$run" ] && kill -USR1 "$run" 2>/dev/null || true' USR1
"$ctrlsweep" run "$spec" --db "$out_dir/shard-$shard.db" --shard "$shard/$count" --threads "$threads" \
  --log-interval 60 &
run=$!
while :; do
  seen=$warnings
  status=0
  wait "$run" || status=$?
  [ "$warnings" != "$seen" ] || break
done
if [ "$status" -eq 130 ] && [ "$warnings" -gt 0 ] && [ -n "${SLURM_ARRAY_JOB_ID:-}" ]; then
  scontrol requeue "${SLURM_ARRAY_JOB_ID}_${shard}"
fi
exit "$status"
