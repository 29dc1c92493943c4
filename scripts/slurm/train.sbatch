#!/usr/bin/env bash
#SBATCH --job-name=decobench-train
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%x-%j.out
# Trains a policy on the atomic datasets: TRAINER=learned runs the C++ reference policy's
# `decobench train` (a model JSON), TRAINER=rvt2mini the PyTorch `python3 -m rvt2mini.train`
# (a checkpoint folder, resumed when re-submitted; docs/neural_policy.md). rvt2mini trains on
# the CPU (it has no device option yet), with one torch thread per CPU of the job:
#   TRAINER=rvt2mini DATA=out/atomic OUT=out/rvt2mini sbatch -c 8 scripts/slurm/train.sbatch
# Environment (default): TRAINER (learned), DATA (out/atomic), OUT (out/model.json for learned,
# out/rvt2mini for rvt2mini), STEPS (rvt2mini: 3000), THREADS (the job's CPUs), ARGS (more
# options of the trainer), REPO (the submit folder), DECOBENCH (REPO/build/decobench).
set -euo pipefail
cd "${REPO:-${SLURM_SUBMIT_DIR:-.}}"
data=${DATA:-out/atomic}
# shellcheck disable=SC2086  # ARGS is a list of options
case ${TRAINER:-learned} in
  learned)
    "${DECOBENCH:-build/decobench}" train --data "$data" --out "${OUT:-out/model.json}" ${ARGS:-} ;;
  rvt2mini)
    out=${OUT:-out/rvt2mini}
    threads=${THREADS:-${SLURM_CPUS_PER_TASK:-1}}
    PYTHONPATH=scripts/python /usr/bin/python3 -m rvt2mini.train --data "$data" --out "$out" \
      --cache "$out/cache" --steps "${STEPS:-3000}" --threads "$threads" --quiet ${ARGS:-} ;;
  *) echo "train.sbatch: TRAINER must be learned or rvt2mini, got '$TRAINER'" >&2; exit 2 ;;
esac
