#!/usr/bin/env bash
#SBATCH --job-name=decobench-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%x-%j.out
# Joins the shards of a generation or an evaluation: `decobench merge --in IN` reads every
# IN/shard-*-of-N/ (refusing an incomplete set or mixed configurations) and writes
# MERGED/<task>.hdf5 or MERGED/episodes.jsonl (+ the tables with TABLES). Chain it after the array:
#   IN=out/eval TABLES=results/eval sbatch --dependency=afterok:$ARRAY_JOB scripts/slurm/merge.sbatch
# Environment (default): IN (out/demos), MERGED (IN), TABLES (none: the tables' path stem, for
# an evaluation), REPO (the submit folder), DECOBENCH (REPO/build/decobench).
set -euo pipefail
cd "${REPO:-${SLURM_SUBMIT_DIR:-.}}"
in=${IN:-out/demos}
tables=()
[[ -n ${TABLES:-} ]] && tables=(--tables "$TABLES")
"${DECOBENCH:-build/decobench}" merge --in "$in" --out "${MERGED:-$in}" "${tables[@]}"
