#!/bin/bash
# Slurm job array: one task per shard, then a merge job that waits for all of them.
#
#   sbatch --parsable examples/cluster/slurm.sh            # prints the array job id, e.g. 4242
#   sbatch --dependency=afterok:4242 --wrap \
#     "subsim merge --out out/nightly shards/nightly/*"
#
# `--shard auto` takes K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN and
# N = SLURM_ARRAY_TASK_COUNT, so the array range is the only place N is written.
# A task that is requeued after a node failure runs with `--resume`: the cases it
# completed before are kept, the others run again.
#SBATCH --job-name=subsim-nightly
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --requeue
set -euo pipefail
subsim run campaigns/nightly.yaml \
  --shard auto \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --traces failed \
  --out "shards/nightly/${SLURM_ARRAY_TASK_ID}" \
  --resume
