#!/usr/bin/env bash
# Builds the DeCoBench training set: scripted demonstrations of the 4 source tasks and of the two
# atomic tasks no source task covers (box_out_of_opened_drawer, broom_out_of_cupboard), decomposed
# into the 10 atomic datasets with at least EPISODES episodes each, plus the instruction library.
#
#   bash scripts/make_training_set.sh OUT_DIR [EPISODES=50]
#
# Environment: SEED (0), IMAGES (keyframes | all | none), GRANULARITY (full | half),
# MAX_ROUNDS (3: top-up rounds when failed demonstrations leave a dataset short).
# Writes OUT_DIR/demos/<task>.hdf5 (resumable: a re-run only makes what is missing),
# OUT_DIR/atomic/<atomic task>.hdf5, OUT_DIR/atomic/instruction_library.json and
# OUT_DIR/decompose.md. docs/decomposition.md describes every file.
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ $# -lt 1 || $# -gt 2 ]]; then
  echo "usage: bash scripts/make_training_set.sh OUT_DIR [EPISODES=50]" >&2
  exit 2
fi
out=$1
episodes=${2:-50}
seed=${SEED:-0}
images=${IMAGES:-keyframes}
granularity=${GRANULARITY:-full}
max_rounds=${MAX_ROUNDS:-3}
if ! [[ $episodes =~ ^[1-9][0-9]*$ ]]; then
  echo "make_training_set.sh: EPISODES must be a positive integer, got '$episodes'" >&2
  exit 2
fi

bin=build/decobench
[[ -x $bin ]] || bash scripts/build.sh

# The demonstrations each atomic dataset is cut from (open_drawer comes from both drawer tasks).
declare -A source_of=(
  [open_drawer]=put_item_in_drawer
  [put_in_opened_drawer]=put_item_in_drawer
  [take_out_of_opened_drawer]=take_item_out_of_drawer
  [close_drawer]=take_item_out_of_drawer
  [box_out_of_cupboard]=exchange_boxes
  [box_in_cupboard]=exchange_boxes
  [rubbish_in_dustpan]=sweep_and_drop_rubbish
  [sweep_to_dustpan]=sweep_and_drop_rubbish
  [box_out_of_opened_drawer]=box_out_of_opened_drawer
  [broom_out_of_cupboard]=broom_out_of_cupboard
)
sources=(put_item_in_drawer take_item_out_of_drawer exchange_boxes sweep_and_drop_rubbish
         box_out_of_opened_drawer broom_out_of_cupboard)
declare -A wanted
for s in "${sources[@]}"; do wanted[$s]=$episodes; done

dataset_name() {  # atomic task -> dataset file stem at this granularity
  if [[ $granularity == half ]]; then echo "$1_half1 $1_half2"; else echo "$1"; fi
}

start=$(date +%s)
for round in $(seq 1 "$max_rounds"); do
  for s in "${sources[@]}"; do
    "$bin" generate --task "$s" --episodes "${wanted[$s]}" --seed "$seed" --out "$out/demos" --images "$images"
    # The merged <task>.hdf5 records every finished episode (a later round resumes from it); the
    # per-episode staging copies would double the disk use.
    rm -rf "${out:?}/demos/$s"
  done
  "$bin" decompose --in "$out/demos" --out "$out/atomic" --granularity "$granularity" \
    --report "$out/decompose.md" > /dev/null
  # Episodes per atomic dataset, from the summary's "| <dataset> | <n> | <dataset>.hdf5 |" rows.
  short=0
  for atomic in "${!source_of[@]}"; do
    for name in $(dataset_name "$atomic"); do
      n=$(awk -F' *\\| *' -v t="$name" '$2 == t && $4 == t ".hdf5" { print $3 }' "$out/decompose.md")
      n=${n:-0}
      if (( n < episodes )); then
        s=${source_of[$atomic]}
        # Failed demonstrations are kept in the source file but left out of the atomic datasets:
        # ask for as many more episodes as are missing (resumable generation adds only those).
        (( wanted[$s] += episodes - n ))
        echo "make_training_set.sh: $name has $n/$episodes episodes; $s will have ${wanted[$s]}" >&2
        short=1
      fi
    done
  done
  (( short == 0 )) && break
  if (( round == max_rounds )); then
    echo "make_training_set.sh: still short after $max_rounds rounds (see $out/decompose.md)" >&2
    exit 1
  fi
done
end=$(date +%s)

sed -n '/^| atomic dataset/,/^$/p' "$out/decompose.md"
echo "make_training_set.sh: training set in $out/atomic ($(du -sh "$out/atomic" | cut -f1); demonstrations $(du -sh "$out/demos" | cut -f1)) in $((end - start)) s"
