#!/usr/bin/env bash
#SBATCH --job-name=decobench-eval
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%x-%A_%a.out
# Evaluation, one shard per array task: `decobench eval ... --shard I/N` writes
# OUT/shard-I-of-N/episodes.jsonl (merge.sbatch joins the logs and writes the tables). With
# POLICY=remote the job first starts the policy server SERVER on this node, listening on
# 127.0.0.1:PORT, evaluates `--policy remote:ws://127.0.0.1:PORT`, and stops the server. The URL
# is part of the log's configuration, so every shard must use the same PORT, and two remote
# shards must not share a node (give them one each: --exclusive, or a whole GPU node):
#   POLICY=remote CHECKPOINT=out/rvt2mini/last.pt TASKS=atomic OUT=out/eval_rvt2mini \
#     sbatch --array=0-3 --gres=gpu:1 --exclusive scripts/slurm/eval.sbatch
#   POLICY=oracle TASKS=long_horizon OUT=out/eval sbatch --array=0-7 scripts/slurm/eval.sbatch
# Environment (default): POLICY (remote; or oracle, learned:MODEL), TASKS (atomic), EPISODES
# (20), SEEDS (3), DECO (both), OUT (out/eval), SHARDS (the array's task count; set it when
# re-submitting only some shards), WORKERS (the job's CPUs), ARGS (more eval options, e.g.
# "--policy-name rvt2-mini"), PORT (8000), CHECKPOINT (out/rvt2mini/last.pt), SERVER (the
# server command without --port; default: python3 -m rvt2mini.serve --checkpoint CHECKPOINT),
# SERVER_TIMEOUT (300 s to start listening), REPO (the submit folder), DECOBENCH
# (REPO/build/decobench).
set -euo pipefail
cd "${REPO:-${SLURM_SUBMIT_DIR:-.}}"
out=${OUT:-out/eval}
shard=$SLURM_ARRAY_TASK_ID/${SHARDS:-$SLURM_ARRAY_TASK_COUNT}
policy=${POLICY:-remote}

if [[ $policy == remote ]]; then
  port=${PORT:-8000}
  if (exec 3<> "/dev/tcp/127.0.0.1/$port") 2> /dev/null; then
    echo "eval.sbatch: port $port on $(hostname) is taken (another remote shard on this node?)" >&2
    exit 1
  fi
  checkpoint=${CHECKPOINT:-out/rvt2mini/last.pt}
  server=${SERVER:-/usr/bin/python3 -m rvt2mini.serve --checkpoint $checkpoint}
  mkdir -p "$out"
  log=$out/server-$SLURM_ARRAY_TASK_ID.log
  # shellcheck disable=SC2086  # SERVER is a command line
  PYTHONPATH=scripts/python${PYTHONPATH:+:$PYTHONPATH} $server --port "$port" > "$log" 2>&1 &
  server_pid=$!
  trap 'kill "$server_pid" 2> /dev/null || true; wait "$server_pid" 2> /dev/null || true' EXIT
  timeout_s=${SERVER_TIMEOUT:-300}
  end=$((SECONDS + timeout_s))
  until grep -q "listening on ws://127.0.0.1:$port" "$log"; do  # its listening line
    if ! kill -0 "$server_pid" 2> /dev/null; then
      cat "$log" >&2; echo "eval.sbatch: the server exited (log: $log)" >&2; exit 1
    fi
    if (( SECONDS >= end )); then
      echo "eval.sbatch: the server is not listening on $port after $timeout_s s (log: $log)" >&2
      exit 1
    fi
    sleep 0.5
  done
  policy=remote:ws://127.0.0.1:$port
fi

# shellcheck disable=SC2086  # ARGS is a list of options
"${DECOBENCH:-build/decobench}" eval --policy "$policy" --tasks "${TASKS:-atomic}" \
  --episodes "${EPISODES:-20}" --seeds "${SEEDS:-3}" --deco "${DECO:-both}" \
  --workers "${WORKERS:-${SLURM_CPUS_PER_TASK:-1}}" --shard "$shard" --out "$out" ${ARGS:-}
