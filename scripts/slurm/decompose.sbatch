#!/usr/bin/env bash
#SBATCH --job-name=decobench-decompose
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%x-%j.out
# Cuts the merged demonstrations into the atomic datasets and the instruction library (one job:
# every atomic dataset gathers segments of several source tasks, and it takes minutes, not hours):
#   IN=out/demos OUT=out/atomic sbatch --dependency=afterok:$MERGE_JOB scripts/slurm/decompose.sbatch
# Environment (default): IN (out/demos: the merged <task>.hdf5 files), OUT (out/atomic),
# GRANULARITY (full | half), ARGS (more decompose options), REPO (the submit folder),
# DECOBENCH (REPO/build/decobench).
set -euo pipefail
cd "${REPO:-${SLURM_SUBMIT_DIR:-.}}"
# shellcheck disable=SC2086  # ARGS is a list of options
"${DECOBENCH:-build/decobench}" decompose --in "${IN:-out/demos}" --out "${OUT:-out/atomic}" \
  --granularity "${GRANULARITY:-full}" --report "${OUT:-out/atomic}/decompose.md" ${ARGS:-}
