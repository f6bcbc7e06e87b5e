#!/usr/bin/env bash
# One sweep over several nodes as one MPI job: rank 0 writes the results file and
# schedules, every rank computes on all the cores Slurm gave it (OpenMP threads).
#
#   sbatch --nodes=4 sweeps/cluster/slurm_mpi.sbatch SPEC DB
#
# DB must be on a disk rank 0's node can write with working file locks (node-local
# scratch or a local disk; SQLite's write-ahead log does not work over NFS). Only rank 0
# opens it. The same command resumes an interrupted run.
#
# Five minutes before the time limit Slurm sends USR1 to this script (--signal=B:...);
# the trap forwards it to mpirun, which forwards it to every rank: the run commits what
# it has and exits 130, and the job requeues itself to go on (--requeue). A scancel
# stops the job without requeueing (committed points stay; run again to go on).#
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
# Environment: CTRLSWEEP (the program; default `ctrlsweep` on PATH), MPIRUN (default
# `mpirun`), MPIRUN_ARGS (extra launcher options, e.g. --mca btl_tcp_if_include eth0).
#SBATCH --job-name=ctrlsweep-mpi
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=12:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=ctrlsweep-mpi-%j.log
set -euo pipefail

spec=${1:?usage: slurm_mpi.sbatch SPEC DB}
db=${2:?usage: slurm_mpi.sbatch SPEC DB}
ctrlsweep=${CTRLSWEEP:-ctrlsweep}
ranks=${SLURM_NTASKS:?not inside a Slurm allocation (SLURM_NTASKS is not set)}
threads=${SLURM_CPUS_PER_TASK:-1}
# Since Slurm 22.05 srun (which mpirun uses to start its daemons) no longer inherits
# --cpus-per-task from the batch job: without this every rank would get one core.
export SRUN_CPUS_PER_TASK=$threads
read -r -a launcher_args <<< "${MPIRUN_ARGS:-}"

warnings=0
launcher=
trap 'warnings=$((warnings + 1)); [ -n "$launcher" ] && kill -USR1 "$launcher" 2>/dev/null || true' USR1
# One rank per task, its threads not pinned by the launcher (OpenMP spreads them).
"${MPIRUN:-mpirun}" ${launcher_args[@]+"${launcher_args[@]}"} -np "$ranks" --bind-to none \
  "$ctrlsweep" run "$spec" --db "$db" --threads "$threads" --log-interval 60 &
launcher=$!
# `wait` returns early when the trap runs; wait again for the launcher's own exit code
# (bash keeps it even when the launcher has ended meanwhile).
while :; do
  seen=$warnings
  status=0
  wait "$launcher" || status=$?
  [ "$warnings" != "$seen" ] || break
done
if [ "$status" -eq 130 ] && [ "$warnings" -gt 0 ] && [ -n "${SLURM_JOB_ID:-}" ]; then
  # Where requeueing is refused (--no-requeue, a site's policy) the job still ends as
  # stopped (exit 130), not as failed: its points are committed.
  if ! scontrol requeue "$SLURM_JOB_ID"; then
    echo "slurm_mpi: requeue refused; the committed points stay: submit the job again to go on" >&2
  fi
fi
exit "$status"
