#!/usr/bin/env bash
# The paper's Fig. 5 ablations with the learned reference policy, on the long-horizon tasks with
# DeCo. Each writes a table and its bar chart (results/ablation_<name>_long_horizon.{md,csv,tex,svg}):
#   demos        training demonstrations per atomic dataset: 10, 25, 50
#   chaining     chaining poses K: 0, 2, 4, 6, 8 (the model trained on every demonstration)
#   granularity  full interactions versus half (a model trained on the half decomposition)
#
#   bash scripts/ablations.sh [demos|chaining|granularity ...]   (default: all three)
#
# Environment: TRAIN (out/trainset: the training set of scripts/make_training_set.sh, with
# demos/ and atomic/), EPISODES (3 per task and seed; the paper's protocol is 20), SEEDS (3),
# BIN (build/decobench). Models and logs go to out/ablation/; a finished evaluation resumes.
set -euo pipefail
cd "$(dirname "$0")/.."

bin=${BIN:-build/decobench}
train=${TRAIN:-out/trainset}
episodes=${EPISODES:-3}
seeds=${SEEDS:-3}
work=out/ablation
[[ -x $bin ]] || bash scripts/build.sh
if [[ ! -d $train/atomic || ! -d $train/demos ]]; then
  echo "ablations.sh: $train has no demos/ and atomic/; make it with" \
    "bash scripts/make_training_set.sh $train 50" >&2
  exit 2
fi
mkdir -p "$work"
studies=${*:-demos chaining granularity}

# A model trained on DATA with at most N episodes per dataset (0: all), made once.
model() {
  local data=$1 n=$2 file=$3
  if [[ ! -s $file ]]; then
    echo "ablations.sh: training $file ($data, max $n episodes per dataset)"
    "$bin" train --data "$data" --out "$file" --max-episodes "$n" > "$file.log" 2>&1
  fi
}

# Evaluates MODEL with DeCo on the long-horizon tasks into the log of STUDY as VARIANT.
evaluate() {
  local study=$1 variant=$2 model_file=$3
  shift 3
  echo "ablations.sh: $study: $variant"
  "$bin" eval --policy "learned:$model_file" --policy-name learned --deco on \
    --tasks long_horizon --episodes "$episodes" --seeds "$seeds" --variant "$variant" \
    --out "$work/$study" --tables "${RESULTS_DIR:-results}/ablation_$study" "$@" > "$work/$study.$variant.log" 2>&1
}

for study in $studies; do
  case $study in
    demos)
      for n in 10 25 50; do
        model "$train/atomic" "$n" "$work/model_$n.json"
        evaluate demos "demos=$n" "$work/model_$n.json"
      done ;;
    chaining)
      model "$train/atomic" 50 "$work/model_50.json"
      for k in 0 2 4 6 8; do
        evaluate chaining "K=$k" "$work/model_50.json" --chaining-poses "$k"
      done ;;
    granularity)
      model "$train/atomic" 50 "$work/model_50.json"
      if [[ ! -s $work/atomic_half/instruction_library.json ]]; then
        "$bin" decompose --in "$train/demos" --out "$work/atomic_half" --granularity half \
          > "$work/decompose_half.log" 2>&1
      fi
      model "$work/atomic_half" 50 "$work/model_half.json"
      evaluate granularity full "$work/model_50.json"
      evaluate granularity half "$work/model_half.json" --granularity half ;;
    *)
      echo "ablations.sh: unknown study '$study' (demos, chaining, granularity)" >&2
      exit 2 ;;
  esac
  grep -h '^| \*\*Average' "${RESULTS_DIR:-results}/ablation_${study}_long_horizon.md"
done
