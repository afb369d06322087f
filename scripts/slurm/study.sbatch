#!/bin/bash
# A furrow study on a Slurm cluster: a job array of N shards, then one merge job after them.
#
#   N=8
#   array=$(sbatch --parsable --array=0-$((N - 1)) scripts/slurm/study.sbatch STUDY.toml OUT $N)
#   sbatch --dependency=afterok:${array%%;*} scripts/slurm/study.sbatch --merge STUDY.toml OUT $N
#
# Array task K runs `furrow study STUDY.toml --shard K/N -o OUT/shard-K-of-N` (K is
# $SLURM_ARRAY_TASK_ID): the K-th of N contiguous blocks of the study's runs in the order
# (seed, case), with the beds of its seeds. The merge job runs `furrow merge OUT/shard-*-of-N
# -o OUT/study`, which writes the ensemble (study.h5, study.csv). Relative paths are taken from
# the folder sbatch was called in (Slurm's default working directory). $FURROW is the furrow
# binary (default: `furrow` on the PATH); the bed cache is furrow's own ($XDG_CACHE_HOME/furrow
# or ~/.cache/furrow), which the shards may share: its lock lets one process settle each bed.
#SBATCH --job-name=furrow-study
#SBATCH --cpus-per-task=1
set -euo pipefail

furrow=${FURROW:-furrow}
usage="usage: sbatch --array=0-(N-1) study.sbatch STUDY.toml OUT N, then sbatch --dependency=afterok:<array job> study.sbatch --merge STUDY.toml OUT N"

merge=0
if [ "${1:-}" = "--merge" ]; then
  merge=1
  shift
fi
if [ $# -ne 3 ]; then
  echo "study.sbatch: $usage" >&2
  exit 2
fi
study=$1 out=$2 shards=$3
case $shards in
  '' | *[!0-9]* | 0) echo "study.sbatch: N must be a positive integer, got '$shards'" >&2; exit 2 ;;
esac

if [ $merge -eq 1 ]; then
  folders=()
  for ((k = 0; k < shards; k++)); do folders+=("$out/shard-$k-of-$shards"); done
  exec "$furrow" merge "${folders[@]}" -o "$out/study"
fi

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "study.sbatch: not a job array task (no SLURM_ARRAY_TASK_ID); $usage" >&2
  exit 2
fi
if [ -n "${SLURM_ARRAY_TASK_COUNT:-}" ] && [ "$SLURM_ARRAY_TASK_COUNT" != "$shards" ]; then
  echo "study.sbatch: the array has $SLURM_ARRAY_TASK_COUNT tasks but N is $shards; submit it with --array=0-$((shards - 1))" >&2
  exit 2
fi
k=$SLURM_ARRAY_TASK_ID
# One process per CPU Slurm gave the task (task/none does not pin, so say it explicitly).
exec "$furrow" study "$study" --shard "$k/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  -o "$out/shard-$k-of-$shards"
