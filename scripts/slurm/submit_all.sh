#!/usr/bin/env bash
# The whole pipeline as chained Slurm jobs (each starts only after the previous ones succeeded,
# --dependency=afterok): generate (array) -> merge -> decompose -> train (learned and rvt2mini)
# -> eval (arrays: the learned policy; rvt2mini behind a policy server on a GPU node) -> merge
# with tables. Run it from the repository's root on the cluster's login node:
#   bash scripts/slurm/submit_all.sh
# Environment (default): OUT (out/slurm: every output goes below it, job logs in OUT/logs),
# SHARDS (4: tasks per array), EPISODES (50 demonstrations per task), EVAL_TASKS (atomic),
# EVAL_EPISODES (20), SEEDS (3), STEPS (3000 rvt2mini training steps), TRAIN_CPUS (4: its CPUs),
# GPU ("--gres=gpu:1 --exclusive": sbatch options of the remote-policy evaluation; eval.sbatch
# says why --exclusive), GEN_ARGS and EVAL_ARGS (more options of generate and eval, e.g.
# GEN_ARGS="--width 64 --height 64"), SBATCH_ARGS (options for every job, e.g.
# "--partition=batch --time=12:00:00"). Prints the job ids.
set -euo pipefail
cd "$(dirname "$0")/../.."
here=scripts/slurm
out=${OUT:-out/slurm}
shards=${SHARDS:-4}
last=$((shards - 1))
export SHARDS=$shards REPO=$PWD ARGS=
mkdir -p "$out/logs"

submit() {  # [sbatch options] TEMPLATE: submit, print and return the job id
  local id log=$out/logs/%x-%j.out
  [[ $* == *--array=* ]] && log=$out/logs/%x-%A_%a.out
  # shellcheck disable=SC2086  # SBATCH_ARGS is a list of options
  id=$(sbatch --parsable --output="$log" ${SBATCH_ARGS:-} "$@" | cut -d';' -f1)
  echo "submit_all.sh: ${*: -1} -> job $id" >&2
  echo "$id"
}

# The sources of the ten atomic datasets (as scripts/make_training_set.sh, without its top-ups).
sources=put_item_in_drawer,take_item_out_of_drawer,exchange_boxes,sweep_and_drop_rubbish
sources+=,box_out_of_opened_drawer,broom_out_of_cupboard
gen=$(TASK=$sources EPISODES=${EPISODES:-50} ARGS=${GEN_ARGS:-} OUT=$out/shards/demos \
  submit --array=0-$last $here/generate.sbatch)
merge=$(IN=$out/shards/demos MERGED=$out/demos submit --dependency=afterok:$gen $here/merge.sbatch)
atomic=$(IN=$out/demos OUT=$out/atomic submit --dependency=afterok:$merge $here/decompose.sbatch)
learned=$(TRAINER=learned DATA=$out/atomic OUT=$out/model.json \
  submit --dependency=afterok:$atomic $here/train.sbatch)
rvt=$(TRAINER=rvt2mini DATA=$out/atomic OUT=$out/rvt2mini STEPS=${STEPS:-3000} \
  submit --dependency=afterok:$atomic --cpus-per-task="${TRAIN_CPUS:-4}" $here/train.sbatch)

export TASKS=${EVAL_TASKS:-atomic} EPISODES=${EVAL_EPISODES:-20} SEEDS=${SEEDS:-3}
eval_learned=$(POLICY=learned:$out/model.json ARGS=${EVAL_ARGS:-} OUT=$out/shards/eval_learned \
  submit --dependency=afterok:$learned --array=0-$last $here/eval.sbatch)
# shellcheck disable=SC2086  # GPU is a list of options
eval_rvt=$(POLICY=remote CHECKPOINT=$out/rvt2mini/last.pt OUT=$out/shards/eval_rvt2mini \
  ARGS="--policy-name rvt2-mini ${EVAL_ARGS:-}" submit --dependency=afterok:$rvt --array=0-$last \
  ${GPU---gres=gpu:1 --exclusive} $here/eval.sbatch)
IN=$out/shards/eval_learned MERGED=$out/eval_learned TABLES=$out/tables/learned \
  submit --dependency=afterok:$eval_learned $here/merge.sbatch > /dev/null
IN=$out/shards/eval_rvt2mini MERGED=$out/eval_rvt2mini TABLES=$out/tables/rvt2mini \
  submit --dependency=afterok:$eval_rvt $here/merge.sbatch > /dev/null
echo "submit_all.sh: tables in $out/tables/ once every job has finished (squeue shows the rest)"
