#!/usr/bin/env bash
# The main job: sets up, builds, then runs the embedded default pipeline end to end:
#   1. renders every scene's four cameras                      -> out/render/<scene>/
#   2. generates the training demonstrations and decomposes    -> out/trainset/{demos,atomic}/
#      them into the 10 atomic datasets + instruction library     (scripts/make_training_set.sh)
#   3. trains the learned reference policy on the atomic      -> out/model_<preset>.json
#      datasets                                                   (decobench train)
#   4. evaluates the oracle atomic-skill policy and the        -> out/eval_<preset>*/episodes.jsonl,
#      learned policy, each alone and with DeCo, on the 12 (+1)   RESULTS_DIR/eval_<preset>_*.{md,csv,tex}
#      long-horizon tasks and the atomic tasks, and writes the      (+ an .svg bar chart each)
#      paper-shaped tables
#   5. trains the neural policy (rvt2mini, PyTorch) on the      -> out/rvt2mini_<preset>/last.pt,
#      atomic datasets, serves it over the remote protocol and     RESULTS_DIR/eval_<preset>_rvt2mini_*
#      evaluates it alone and with DeCo (scripts/neural_policy.sh; quick: 200 training steps and
#      the atomic tasks only, a few minutes; paper: 6000 steps, every task)
#   6. with DECOBENCH_PRESET=paper (or ABLATIONS=1): the paper's -> RESULTS_DIR/ablation_*_long_horizon.*
#      Fig. 5 ablations with the learned policy                    (scripts/ablations.sh)
#   7. refreshes the performance figures                        -> RESULTS_DIR/perf*.md
# DECOBENCH_PRESET=quick (default) keeps it to minutes; DECOBENCH_PRESET=paper runs the paper's
# protocol (50 demonstrations per atomic task; 20 episodes x 3 seeds per task).
# Tables and figures go to RESULTS_DIR: out/results for the quick preset (a quick run from a fresh
# clone leaves the committed results/ as they are), results/ for the paper preset; set
# RESULTS_DIR=results to refresh the committed files from a quick run on purpose.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${DECOBENCH_PRESET:-quick}
case $preset in
  quick) demos=3 episodes=1 seeds=2 neural_steps=200 neural_tasks=atomic ;;
  paper) demos=50 episodes=20 seeds=3 neural_steps=6000 neural_tasks=long_horizon,atomic ;;
  *) echo "run.sh: DECOBENCH_PRESET must be quick or paper, got '$preset'" >&2; exit 2 ;;
esac
if [[ $preset == paper ]]; then results=${RESULTS_DIR:-results}; else results=${RESULTS_DIR:-out/results}; fi
mkdir -p "$results"
export RESULTS_DIR=$results  # neural_policy.sh and ablations.sh write there too
bash scripts/setup.sh
bash scripts/build.sh
for scene in workspace drawer cupboard rubbish transfer_box retrieve_and_sweep; do
  ./build/decobench render --scene "$scene" --out "out/render/$scene" --width 256 --height 256 >/dev/null
done
echo "run.sh: rendered the scenes into out/render/"
if [[ -f scripts/make_training_set.sh ]]; then
  bash scripts/make_training_set.sh out/trainset "$demos"
fi
./build/decobench eval --policy oracle --deco both --tasks long_horizon,atomic \
  --episodes "$episodes" --seeds "$seeds" --out "out/eval_$preset" --tables "$results/eval_$preset"
./build/decobench train --data out/trainset/atomic --out "out/model_$preset.json"
./build/decobench eval --policy "learned:out/model_$preset.json" --policy-name learned \
  --deco both --tasks long_horizon,atomic --episodes "$episodes" --seeds "$seeds" \
  --out "out/eval_${preset}_learned" --tables "$results/eval_${preset}_learned"
TASKS=$neural_tasks EPISODES=$episodes SEEDS=$seeds \
  bash scripts/neural_policy.sh out/trainset/atomic "$preset" "$neural_steps"
if [[ $preset == paper || ${ABLATIONS:-0} == 1 ]]; then
  TRAIN=out/trainset EPISODES=$episodes SEEDS=$seeds bash scripts/ablations.sh
fi
# The companion benchmarks first: perf_report quotes their verdicts.
./build/bench/eval_bench --out "$results"/perf_eval.md
./build/bench/decompose_bench --out "$results"/perf_decompose.md
{ echo "Produced by \`build/bench/chaining_bench\` (scripts/run.sh)."; echo; ./build/bench/chaining_bench; } > "$results"/perf_chaining.md
PYTHONPATH=scripts/python /usr/bin/python3 -m rvt2mini.bench --checkpoint "out/rvt2mini_$preset/last.pt" \
  --data out/trainset/atomic --out "$results"/perf_neural.md
./build/bench/perf_report --out "$results"/perf.md
echo "run.sh: tables in $results/eval_${preset}{,_learned}_{long_horizon,atomic}.{md,csv,tex,svg}, figures in $results/perf.md"
