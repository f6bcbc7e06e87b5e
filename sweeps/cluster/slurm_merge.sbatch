#!/usr/bin/env bash
# Merges the shard files a `slurm_shards.sbatch` array wrote into one results file.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID sweeps/cluster/slurm_merge.sbatch OUT_DIR MERGED_DB
#
# Merging is idempotent: points already in MERGED_DB are left as they are, so it can run
# again after a failed shard was re-run.
#SBATCH --job-name=ctrlsweep-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=1:00:00
#SBATCH --output=ctrlsweep-merge-%j.log
set -euo pipefail

out_dir=${1:?usage: slurm_merge.sbatch OUT_DIR MERGED_DB}
merged=${2:?usage: slurm_merge.sbatch OUT_DIR MERGED_DB}
ctrlsweep=${CTRLSWEEP:-ctrlsweep}
shopt -s nullglob
shards=("$out_dir"/shard-*.db)
if [ ${#shards[@]} -eq 0 ]; then
  echo "slurm_merge: no shard-*.db in $out_dir" >&2
  exit 2
fi
exec "$ctrlsweep" merge --out "$merged" "${shards[@]}"
