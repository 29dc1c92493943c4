#!/usr/bin/env bash
# ctest slurm.shards: sharded generation and evaluation on a real single-node Slurm.
#
# Starts the cluster of scripts/slurm/cluster.sh in a temporary folder (stopped on every exit),
# submits the templates scripts/slurm/{generate,eval,merge}.sbatch as 2-task arrays, and checks
# against single-process runs of the same commands:
#   1. generation (open_drawer, 4 episodes, 32x32, keyframe images): every episode of the merged
#      dataset is bit-identical (h5diff of /data/demo_<i>, exact, no tolerance, plus the objects'
#      listing by h5ls) and there are exactly as many;
#   2. evaluation (oracle; open_drawer,close_drawer; 2 episodes, 1 seed, DeCo both): the merged
#      log's tables are byte-identical (cmp of every file the tables stem writes);
#   3. interruption: one generation shard and one evaluation shard are killed with SIGKILL
#      (scancel --signal=KILL --full) after their first episode, re-submitted alone (the re-run
#      makes only the missing episodes), merged: no duplicate or corrupt record (every line is
#      JSON, one per task/variant/DeCo/seed/episode key, the expected count), episodes
#      bit-identical and tables byte-identical to single-process runs;
#   4. a remote policy: eval.sbatch with POLICY=remote starts the reference policy server inside
#      each job; the merged log holds both shards' records, and no server is left listening.
# Needs root (slurmd runs the jobs as root), slurm-wlm, munge and hdf5-tools (scripts/setup.sh);
# without them it fails with the reason, it never skips. Environment: DECOBENCH_CLI (the
# program, set by ctest), SLURM_TEST_BUDGET (250 s: every wait shares this bound, below ctest's
# TIMEOUT so that the trap always stops the daemons), KEEP=1 keeps the temporary folder.
set -euo pipefail

fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }
repo=$(cd "$(dirname "$0")/../.." && pwd)
cli=${DECOBENCH_CLI:-$repo/build/decobench}
[[ -x $cli ]] || fail "DECOBENCH_CLI='$cli' is not an executable (ctest sets it)"
[[ $(id -u) == 0 ]] || fail "needs root: slurmd runs the test's jobs as root (CI runs as root)"
for p in sbatch squeue scontrol scancel slurmctld slurmd munged h5diff h5ls; do
  command -v "$p" > /dev/null || fail "'$p' not found: install slurm-wlm, munge, hdf5-tools (bash scripts/setup.sh)"
done
deadline=$((SECONDS + ${SLURM_TEST_BUDGET:-250}))

work=$(mktemp -d "${TMPDIR:-/tmp}/slurm_test.XXXXXX")
cleanup() {
  local rc=$?
  bash "$repo/scripts/slurm/cluster.sh" stop "$work/cluster" > /dev/null 2>&1 || true
  if [[ ${KEEP:-0} == 1 || $rc != 0 ]]; then
    echo "slurm_test: files kept in $work" >&2
  else
    rm -rf "$work"
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
chmod 755 "$work"  # munged runs as user munge and must reach its socket below
mkdir -p "$work/logs"

start=$SECONDS
bash "$repo/scripts/slurm/cluster.sh" start "$work/cluster"
export SLURM_CONF=$work/cluster/slurm.conf REPO=$repo DECOBENCH=$cli SHARDS=2
echo "slurm_test: cluster up in $((SECONDS - start)) s"

# Job output, for a failure's message.
show_logs() { tail -n 30 "$work"/logs/*.out >&2 2>/dev/null || true; }
# sbatch [options] TEMPLATE -> the job id.
submit() {
  sbatch --parsable --chdir="$work" --output="$work/logs/%x-%A_%a.out" "$@" | cut -d';' -f1
}
# Wait (within the budget) until squeue answers that no task of job $1 is queued or running.
wait_gone() {
  local queued
  until queued=$(squeue -h -j "$1" -o %i 2> /dev/null) && [[ -z $queued ]]; do
    (( SECONDS < deadline )) || { show_logs; fail "job $1 still queued or running at the time bound"; }
    sleep 0.2
  done
}
# The states of every task of job $1 (one per line), from the controller's memory.
job_states() { scontrol show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
# Wait for job $1 and require that every task of it COMPLETED (exit code 0).
wait_ok() {
  wait_gone "$1"
  local states
  states=$(job_states "$1" | sort | uniq -c | tr -s ' ' | tr '\n' ',')
  [[ $states =~ ^\ ?[0-9]+\ COMPLETED,$ ]] \
    || { show_logs; fail "job $1 ($2): states $states, expected all COMPLETED"; }
}
# The number of work items the shard in folder $1 owns (its shard.json).
owned() { /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["items"])' "$1/shard.json"; }
# Task $1 runs the shard in folder $2; command $3 counts what it has finished. Once that is at
# least 1, kill every process of the task with SIGKILL; require that it had not finished (fewer
# than the shard owns, and the task not COMPLETED). Prints the count at the kill.
kill_mid_run() {
  local task=$1 shard=$2 count=$3 finished
  until [[ -f $shard/shard.json && $($count) -ge 1 ]]; do
    (( SECONDS < deadline )) || { show_logs; fail "task $task: nothing finished in $shard"; }
    sleep 0.05
  done
  scancel --signal=KILL --full "$task"
  wait_gone "$task"
  finished=$($count)
  local state items
  state=$(job_states "$task")
  items=$(owned "$shard")
  [[ $state != COMPLETED && $finished -lt $items ]] \
    || fail "task $task finished ($state, $finished of $items) before the kill: give it more episodes"
  echo "slurm_test: killed task $task with SIGKILL while running ($finished of $items done, state $state)" >&2
  echo "$finished"
}
# Compare the datasets $1 and $2 (<task>.hdf5): same episodes, each bit-identical (h5diff, exact).
same_episodes() {
  local a=$1 b=$2 n=$3 demos_a demos_b
  demos_a=$(h5ls "$a/data" | awk '{print $1}')
  demos_b=$(h5ls "$b/data" | awk '{print $1}')
  [[ $demos_a == "$demos_b" ]] || fail "$a and $b hold different episodes: [$demos_a] vs [$demos_b]"
  [[ $(wc -w <<< "$demos_a") == "$n" ]] || fail "$a holds $(wc -w <<< "$demos_a") episodes, expected $n"
  local d
  for d in $demos_a; do
    diff <(h5ls -r "$a/data/$d" | sed 1d) <(h5ls -r "$b/data/$d" | sed 1d) > /dev/null \
      || fail "$d: different objects in $a and $b"
    h5diff "$a" "$b" "/data/$d" "/data/$d" > "$work/h5diff.txt" 2>&1 \
      || { head -n 20 "$work/h5diff.txt" >&2; fail "$d of $a differs from $b (h5diff)"; }
  done
  echo "slurm_test: $n episodes bit-identical (h5diff): $a = $b"
}
# Compare every table file of stem $1 with stem $2 (cmp).
same_tables() {
  local a=$1 b=$2 count=0 f
  [[ -n $(compgen -G "$a*") ]] || fail "no tables $a*"
  for f in "$b"*; do
    [[ -f $a${f#"$b"} ]] || fail "the sharded run wrote no ${f#"$b"} (the single run did: $f)"
  done
  for f in "$a"*; do
    cmp "$f" "$b${f#"$a"}" || fail "table $f differs from the single-process one"
    count=$((count + 1))
  done
  echo "slurm_test: $count table files byte-identical: $a* = $b*"
}
# Check the episode log $1: N records, each JSON, no two with the same key (run with --policy $3).
check_log() {
  /usr/bin/python3 - "$1" "$2" "${3:-}" << 'EOF'
import json, sys
path, expected, policy = sys.argv[1], int(sys.argv[2]), sys.argv[3]
keys = []
with open(path, encoding="utf-8") as f:
    for number, line in enumerate(f, 1):
        try:
            r = json.loads(line)
        except ValueError as e:
            sys.exit(f"{path}:{number}: not a JSON record ({e})")
        if policy and f"--policy {policy} " not in r["command"] + " ":
            sys.exit(f"{path}:{number}: command {r['command']!r} has no --policy {policy}")
        keys.append((r["task"], r["variant"], r["deco"], r["eval_seed"], r["episode"]))
dups = len(keys) - len(set(keys))
if dups or len(keys) != expected:
    sys.exit(f"{path}: {len(keys)} records, {dups} duplicates; expected {expected}, none")
print(f"slurm_test: {path}: {len(keys)} records, no duplicates, all JSON")
EOF
}

slurm=$repo/scripts/slurm
gen_args="--width 32 --height 32"
# Submit generate.sbatch for open_drawer: gen_shards EPISODES OUT [sbatch options] -> job id.
gen_shards() {
  local episodes=$1 out=$2; shift 2
  (export TASK=open_drawer EPISODES=$episodes SEED=0 IMAGES=keyframes ARGS=$gen_args OUT=$out
   submit -c 1 "$@" "$slurm/generate.sbatch")
}
# Submit eval.sbatch: eval_shards ENV_ARRAY OUT [sbatch options] -> job id.
eval_shards() {
  local -n vars=$1
  local out=$2; shift 2
  (export "${vars[@]}" OUT="$out"; submit -c 1 "$@" "$slurm/eval.sbatch")
}
# Merge the shards in $1 into $2 (with the tables of stem $3, if given), and wait.
merge() {
  local id
  id=$(IN=$1 MERGED=$2 TABLES=${3:-} submit "$slurm/merge.sbatch")
  wait_ok "$id" "merge $1"
}
# One process outside Slurm: single NAME ARGS... (its output in logs/NAME.out).
single() {
  local name=$1; shift
  "$cli" "$@" > "$work/logs/$name.out" 2>&1 \
    || { tail -n 20 "$work/logs/$name.out" >&2; fail "single-process $name: decobench $*"; }
}
# Require the text $2 in the output of array task $1 (a resumed run's summary line).
expect_summary() {
  grep -qF "$2" "$work"/logs/*-"$1".out \
    || { tail -n 3 "$work"/logs/*-"$1".out >&2; fail "task $1 printed no '$2': it did not resume"; }
}

# --- 1. generation: 2 shards vs one process --------------------------------------------------
t=$SECONDS
wait_ok "$(gen_shards 4 "$work/gen" --array=0-1)" generate
merge "$work/gen" "$work/gen_merged"
echo "slurm_test: 2-shard generation and merge in $((SECONDS - t)) s"
# shellcheck disable=SC2086  # gen_args is a list of options
single gen4 generate --task open_drawer --episodes 4 --seed 0 --images keyframes $gen_args \
  --out "$work/single_gen4"
same_episodes "$work/gen_merged/open_drawer.hdf5" "$work/single_gen4/open_drawer.hdf5" 4

# --- 2. evaluation: 2 shards vs one process ---------------------------------------------------
t=$SECONDS
eval_env=(POLICY=oracle "TASKS=open_drawer,close_drawer" EPISODES=2 SEEDS=1 DECO=both WORKERS=1)
wait_ok "$(eval_shards eval_env "$work/eval" --array=0-1)" eval
merge "$work/eval" "$work/eval_merged" "$work/tables/sharded"
echo "slurm_test: 2-shard evaluation and merge in $((SECONDS - t)) s"
single eval eval --policy oracle --tasks open_drawer,close_drawer --episodes 2 --seeds 1 \
  --deco both --workers 1 --out "$work/single_eval" --tables "$work/tables/single"
check_log "$work/eval_merged/episodes.jsonl" 8
same_tables "$work/tables/sharded" "$work/tables/single"

# --- 3. a shard killed with SIGKILL and re-submitted -----------------------------------------
t=$SECONDS
shard=$work/gen_kill/shard-0-of-2
job=$(gen_shards 12 "$work/gen_kill" --array=0-1)
demos() { find "$shard" -name 'demo_*.hdf5' 2> /dev/null | wc -l; }
before=$(kill_mid_run "${job}_0" "$shard" demos)
wait_ok "${job}_1" "generate shard 1"
again=$(gen_shards 12 "$work/gen_kill" --array=0)
wait_ok "$again" "generate shard 0 again"
expect_summary "${again}_0" "($(( $(owned "$shard") - before )) generated now, $before resumed, 0 failed)"
merge "$work/gen_kill" "$work/gen_kill_merged"
# shellcheck disable=SC2086  # gen_args is a list of options
single gen12 generate --task open_drawer --episodes 12 --seed 0 --images keyframes $gen_args \
  --out "$work/single_gen12"
same_episodes "$work/gen_kill_merged/open_drawer.hdf5" "$work/single_gen12/open_drawer.hdf5" 12

shard=$work/eval_kill/shard-0-of-2
kill_env=(POLICY=oracle TASKS=open_drawer EPISODES=12 SEEDS=1 DECO=on WORKERS=1)
job=$(eval_shards kill_env "$work/eval_kill" --array=0-1)
records() { cat "$shard/episodes.jsonl" 2> /dev/null | wc -l; }
before=$(kill_mid_run "${job}_0" "$shard" records)
wait_ok "${job}_1" "eval shard 1"
again=$(eval_shards kill_env "$work/eval_kill" --array=0)
wait_ok "$again" "eval shard 0 again"
expect_summary "${again}_0" "ran $(( $(owned "$shard") - before )) episodes, $before already in"
merge "$work/eval_kill" "$work/eval_kill_merged" "$work/tables/killed"
echo "slurm_test: kills, re-submissions and merges in $((SECONDS - t)) s"
check_log "$work/eval_kill_merged/episodes.jsonl" 12
single eval12 eval --policy oracle --tasks open_drawer --episodes 12 --seeds 1 --deco on \
  --workers 1 --out "$work/single_eval12" --tables "$work/tables/single12"
same_tables "$work/tables/killed" "$work/tables/single12"

# --- 4. a remote policy: each job starts its own server (eval.sbatch, POLICY=remote) ----------
# The reference server's template policy (scripts/python/policy_server.py); the two shards share
# the port, as they must (the URL is part of the configuration), so --exclusive runs them one
# after the other on this one node.
t=$SECONDS
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])')
remote_env=(POLICY=remote "SERVER=/usr/bin/python3 scripts/python/policy_server.py" PORT="$port"
            TASKS=open_drawer EPISODES=2 SEEDS=1 DECO=off WORKERS=1)
wait_ok "$(eval_shards remote_env "$work/eval_remote" --array=0-1 --exclusive)" "remote eval"
merge "$work/eval_remote" "$work/eval_remote_merged" "$work/tables/remote"
check_log "$work/eval_remote_merged/episodes.jsonl" 2 "remote:ws://127.0.0.1:$port"
for i in 0 1; do
  grep -q "listening on ws://127.0.0.1:$port" "$work/eval_remote/server-$i.log" \
    || fail "shard $i started no server (eval_remote/server-$i.log)"
done
! (exec 3<> "/dev/tcp/127.0.0.1/$port") 2> /dev/null || fail "a policy server still listens on $port"
echo "slurm_test: 2-shard remote-policy evaluation, one server per job, in $((SECONDS - t)) s"

echo "slurm_test: PASS in $((SECONDS - start)) s"
