#!/usr/bin/env bash
# Times the paper's full evaluation protocol with the oracle and DeCo: its 12 long-horizon tasks
# × 20 episodes × 3 seeds, one worker per core, from a fresh log. Writes the success tables
# results/eval_oracle_deco_full_long_horizon.{md,csv,tex} and the timing results/perf_full_protocol.md.
#
#   bash scripts/time_full_protocol.sh
#
# Environment: BIN (default build/decobench), WORKERS (0 = one per core), EPISODES (20), SEEDS (3).
set -euo pipefail
cd "$(dirname "$0")/.."

bin=${BIN:-build/decobench}
workers=${WORKERS:-0}
episodes=${EPISODES:-20}
seeds=${SEEDS:-3}
[[ -x $bin ]] || bash scripts/build.sh
tasks="put_in_without_close put_in_and_close take_out_without_close take_out_and_close
  put_two_in_same take_two_out_of_same put_two_in_different take_two_out_of_different
  box_exchange transfer_box sweep_and_drop retrieve_and_sweep"
out=out/full_protocol
stem=results/eval_oracle_deco_full
rm -rf "$out"  # a timing needs every episode run, none resumed
mkdir -p out
load=$(cut -d' ' -f1-3 /proc/loadavg)
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')

TIMEFORMAT='%R %U %S'
# shellcheck disable=SC2086  # the task list splits into words on purpose
{ time "$bin" eval --policy oracle --deco on --tasks $tasks --episodes "$episodes" \
    --seeds "$seeds" --workers "$workers" --out "$out" --tables "$stem" > "$out.log" 2>&1; } \
  2> "$out.time"
read -r wall user sys < "$out.time"
average=$(grep '^| \*\*Average' "${stem}_long_horizon.md" | cut -d'|' -f3 | tr -d ' *')
n=$(wc -l < "$out/episodes.jsonl")
ok=$(grep -c '"success":true' "$out/episodes.jsonl" || true)
minutes=$(awk -v w="$wall" 'BEGIN { printf "%.1f", w / 60 }')
verdict=$(awk -v w="$wall" 'BEGIN { print (w <= 600 ? "met" : "NOT met") }')

{
  echo "# The full protocol's time"
  echo
  echo "Produced by \`bash scripts/time_full_protocol.sh\`. Do not edit by hand."
  echo
  echo "- Machine: $cpu, $(nproc) cores; load average before the run: $load"
  echo "- Run: \`decobench eval --policy oracle --deco on --tasks <the paper's 12> --episodes $episodes --seeds $seeds --workers $workers\` from an empty log"
  echo "- Episodes: $n, successful: $ok; average success over the tasks: $average % (tables: ${stem}_long_horizon.md)"
  echo "- Wall time: **${wall} s ($minutes min)**; CPU: ${user} s user + ${sys} s system"
  echo
  echo "Target (issue 5): the full protocol with DeCo in <= 10 minutes on this 2-core machine: $verdict (${minutes} min)."
} > results/perf_full_protocol.md.tmp
mv results/perf_full_protocol.md.tmp results/perf_full_protocol.md
cat results/perf_full_protocol.md
