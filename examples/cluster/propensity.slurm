#!/bin/bash
# Squeal propensity as a Slurm job array: each array task runs one deterministic shard of the
# samples; a dependent job merges the shards into exactly the summary of one run.
#
#   squeal spec > brake.toml && cp examples/cluster/scatter.toml .   # the brake and its scatter
#   sbatch examples/cluster/propensity.slurm            # 16 shards of 1,000,000 samples
#   # when the array is done (or: sbatch --dependency=afterok:<jobid> ...):
#   squeal propensity --merge shards/shard-*.json --json > propensity.json
#
# Every task must use the same brake, scatter, --samples, --seed, --method, --sobol-samples and
# criterion; --merge refuses shards of another run and shards that overlap, and warns when some
# are missing. Task K writes shard K of N (0-based), so a failed task can be rerun on its own.
#SBATCH --job-name=squeal-propensity
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --mem=1G
#SBATCH --time=02:00:00
#SBATCH --output=shards/slurm-%A_%a.log

set -euo pipefail
N=${SLURM_ARRAY_TASK_COUNT:-16}
K=${SLURM_ARRAY_TASK_ID:?run as a job array}
mkdir -p shards

squeal propensity \
    --spec brake.toml \
    --scatter scatter.toml \
    --samples 1000000 --seed 2026 --method sobol \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$K/$N" > "shards/shard-$K.json.part"
# Renamed only when complete, so the merge never reads a half-written shard.
mv "shards/shard-$K.json.part" "shards/shard-$K.json"
