#!/usr/bin/env bash
# One sweep over several nodes as one MPI job: rank 0 writes the results file and
# schedules, every rank computes on all the cores Slurm gave it (OpenMP threads).
#
#   sbatch --nodes=4 sweeps/cluster/slurm_mpi.sbatch SPEC DB
#
# DB must be on a disk rank 0's node can write with working file locks (node-local
# scratch or a local disk; SQLite's write-ahead log does not work over NFS). Only rank 0
# opens it. The same command resumes an interrupted or preempted job (--requeue).
#
# Slurm sends USR1 five minutes before the time limit; the trap forwards it to mpirun,
# which forwards it to every rank: the run commits what it has and exits 130.
#
# Environment: CTRLSWEEP (the program; default `ctrlsweep` on PATH), MPIRUN (default
# `mpirun`), MPIRUN_ARGS (extra launcher options, e.g. --mca btl_tcp_if_include eth0).
#SBATCH --job-name=ctrlsweep-mpi
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=12:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --requeue
#SBATCH --output=ctrlsweep-mpi-%j.log
set -euo pipefail

spec=${1:?usage: slurm_mpi.sbatch SPEC DB}
db=${2:?usage: slurm_mpi.sbatch SPEC DB}
ctrlsweep=${CTRLSWEEP:-ctrlsweep}
ranks=${SLURM_NTASKS:?not inside a Slurm allocation (SLURM_NTASKS is not set)}
threads=${SLURM_CPUS_PER_TASK:-1}
read -r -a launcher_args <<< "${MPIRUN_ARGS:-}"

# One rank per task, its threads not pinned by the launcher (OpenMP spreads them).
"${MPIRUN:-mpirun}" "${launcher_args[@]}" -np "$ranks" --bind-to none \
  "$ctrlsweep" run "$spec" --db "$db" --threads "$threads" --log-interval 60 &
launcher=$!
trap 'kill -USR1 "$launcher" 2>/dev/null || true' USR1 TERM
# `wait` returns early when the trap runs; wait again for the launcher's own exit code.
status=0
wait "$launcher" || status=$?
while kill -0 "$launcher" 2>/dev/null; do
  status=0
  wait "$launcher" || status=$?
done
exit "$status"
