#!/usr/bin/env bash
# Submits a sweep as N array tasks plus the merge that runs when all have succeeded.
#   sweeps/cluster/submit_shards.sh SPEC OUT_DIR N [extra sbatch options...]
# The extra options (partition, account, QOS, --cpus-per-task, ...) go to both jobs; the
# merge is cancelled, not left pending, when a shard fails (--kill-on-invalid-dep): rerun
# the failed task (sbatch --array=I slurm_shards.sbatch ...), then the merge.
set -euo pipefail
spec=${1:?usage: submit_shards.sh SPEC OUT_DIR N [sbatch options]}
out_dir=${2:?usage: submit_shards.sh SPEC OUT_DIR N [sbatch options]}
count=${3:?usage: submit_shards.sh SPEC OUT_DIR N [sbatch options]}
shift 3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
array=$(sbatch --parsable "$@" --array=0-$((count - 1)) "$here/slurm_shards.sbatch" "$spec" "$out_dir" "$count")
merge=$(sbatch --parsable "$@" --dependency=afterok:"${array%%;*}" --kill-on-invalid-dep=yes \
  "$here/slurm_merge.sbatch" "$out_dir" "$out_dir/merged.db")
echo "shards: job $array (array 0-$((count - 1))); merge: job $merge -> $out_dir/merged.db"
