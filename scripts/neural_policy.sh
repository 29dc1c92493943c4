#!/usr/bin/env bash
# The neural policy's whole path: atomic HDF5 datasets -> PyTorch training (rvt2mini) -> policy
# server -> decobench eval --policy remote:... -> tables (docs/neural_policy.md).
#
#   bash scripts/neural_policy.sh DATA_DIR NAME [STEPS=300]
#
# DATA_DIR: the atomic datasets (e.g. out/trainset/atomic). Writes the checkpoint folder
# out/rvt2mini_NAME/ (last.pt, loss.png, the samples' cache; a re-run resumes it), the episode log
# out/eval_NAME_rvt2mini/ and the tables results/eval_NAME_rvt2mini_{atomic,long_horizon}.*.
# Environment: TASKS (atomic), DECO (both), EPISODES (1), SEEDS (1), FIRST_SEED (the evaluator's
# default, 1: the paper's seeds; use >= 1000 while developing), WORKERS (2), THREADS (1: torch
# threads of training and server), MINUTES (0: no limit on the training time).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: bash scripts/neural_policy.sh DATA_DIR NAME [STEPS=300]" >&2
  exit 2
fi
data=$1 name=$2 steps=${3:-300}
ckpt=out/rvt2mini_$name
export PYTHONPATH=scripts/python
first_seed=()
[[ -n ${FIRST_SEED:-} ]] && first_seed=(--first-seed "$FIRST_SEED")

start=$(date +%s)
/usr/bin/python3 -m rvt2mini.train --data "$data" --out "$ckpt" --steps "$steps" \
  --cache "$ckpt/cache" --threads "${THREADS:-1}" --minutes "${MINUTES:-0}" --quiet
trained=$(date +%s)

log=$ckpt/serve.log
/usr/bin/python3 -m rvt2mini.serve --checkpoint "$ckpt/last.pt" --port 0 \
  --threads "${THREADS:-1}" > "$log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
url=""
for _ in $(seq 1 600); do  # the listening line, or the server's death
  url=$(sed -n 's/^policy_server: listening on \(ws:[^ ]*\).*/\1/p' "$log")
  [[ -n $url ]] && break
  kill -0 "$server" 2>/dev/null || { cat "$log" >&2; exit 1; }
  sleep 0.1
done
[[ -n $url ]] || { echo "neural_policy.sh: the server did not start (see $log)" >&2; exit 1; }

./build/decobench eval --policy "remote:$url" --policy-name rvt2-mini --deco "${DECO:-both}" \
  --tasks "${TASKS:-atomic}" --episodes "${EPISODES:-1}" --seeds "${SEEDS:-1}" "${first_seed[@]}" \
  --workers "${WORKERS:-2}" --out "out/eval_${name}_rvt2mini" \
  --tables "${RESULTS_DIR:-results}/eval_${name}_rvt2mini"
end=$(date +%s)
echo "neural_policy.sh: training $((trained - start)) s, evaluation $((end - trained)) s;" \
  "checkpoint $ckpt/last.pt, curve $ckpt/loss.png, tables ${RESULTS_DIR:-results}/eval_${name}_rvt2mini_*"
