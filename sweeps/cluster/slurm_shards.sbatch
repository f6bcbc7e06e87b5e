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
# commits, exits 130 and requeues itself.#
# Sizing: the #SBATCH lines below are defaults for a large node; options on the sbatch
# command line override them, and a job asking for more cores than a node has pends
# forever (PartitionConfig): e.g. `sbatch --cpus-per-task=2 --time=30:00 ...`.
# Stopping early: `scancel --batch --signal=USR1 JOBID` (-b) sends USR1 to this script,
# which stops the run cleanly (exit 130; the job then requeues itself and goes on); without
# --batch the signal reaches only the job's steps, not this script, and with --full the
# script gets it twice. A plain `scancel JOBID` ends the job (committed points stay: submit
# it again to go on). A requeued job waits about the cluster's credential lifetime
# (cred_expire, 120 s by default) before it starts again; its log is appended to, not
# truncated (--open-mode=append).
#
# Environment: CTRLSWEEP (the program; default `ctrlsweep` on PATH).
#SBATCH --job-name=ctrlsweep-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=4:00:00
#SBATCH --signal=B:USR1@120
#SBATCH --requeue
#SBATCH --open-mode=append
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
  # Where requeueing is refused (--no-requeue, a site's policy) the task still ends as
  # stopped (exit 130), not as failed: its points are committed.
  if ! scontrol requeue "${SLURM_ARRAY_JOB_ID}_${shard}"; then
    echo "slurm_shards: requeue refused; shard $shard is committed: submit it again (sbatch --array=$shard ...) to go on" >&2
  fi
fi
exit "$status"
