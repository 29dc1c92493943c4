#!/usr/bin/env bash
#SBATCH --job-name=decobench-generate
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%x-%A_%a.out
# Scripted demonstrations, one shard per array task: task I of an N-task array runs
# `decobench generate ... --shard I/N` and writes OUT/shard-I-of-N/<task>.hdf5 (merge.sbatch joins
# them). A re-submitted shard resumes where it stopped. Submit from the repository's root:
#   TASK=source EPISODES=50 OUT=out/demos sbatch --array=0-7 scripts/slurm/generate.sbatch
# Environment (default): TASK (source: task ids or kinds, comma-separated), EPISODES (50),
# SEED (0), IMAGES (keyframes), OUT (out/demos), SHARDS (the array's task count; set it when
# re-submitting only some shards, e.g. --array=3 of 8), ARGS (more generate options, e.g.
# "--width 64 --height 64"), REPO (the submit folder), DECOBENCH (REPO/build/decobench).
set -euo pipefail
cd "${REPO:-${SLURM_SUBMIT_DIR:-.}}"
shard=$SLURM_ARRAY_TASK_ID/${SHARDS:-$SLURM_ARRAY_TASK_COUNT}
# shellcheck disable=SC2086  # ARGS is a list of options
"${DECOBENCH:-build/decobench}" generate --task "${TASK:-source}" --episodes "${EPISODES:-50}" \
  --seed "${SEED:-0}" --images "${IMAGES:-keyframes}" --workers "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$shard" --out "${OUT:-out/demos}" ${ARGS:-}
