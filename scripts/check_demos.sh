#!/usr/bin/env bash
# Checks that the scripted demonstration of every task succeeds by its own predicates, EPISODES
# seeds per variation (issue 3's target: >= 98 % of 100), and writes results/demo_success.md.
#
#   bash scripts/check_demos.sh [EPISODES=100]
#
# Environment: WORKERS (0 = one per core), OUT (out/check: one report per task), TASKS (default:
# every task of `decobench tasks`). Resumable: a task whose report is already in OUT is not run
# again (delete OUT after changing the code or the tasks). Motion planning is budgeted in state
# checks, so the outcome does not depend on the machine's load or the number of workers.
set -euo pipefail
cd "$(dirname "$0")/.."

episodes=${1:-100}
workers=${WORKERS:-0}
out=${OUT:-out/check}
bin=build/decobench
[[ -x $bin ]] || bash scripts/build.sh
if ! [[ $episodes =~ ^[1-9][0-9]*$ ]]; then
  echo "check_demos.sh: EPISODES must be a positive integer, got '$episodes'" >&2
  exit 2
fi

tasks=${TASKS:-$("$bin" tasks | awk 'NR > 1 && $1 ~ /^[a-z_]+$/ { print $1 }')}
mkdir -p "$out"
for t in $tasks; do
  report="$out/$t.md"
  if [[ -s $report ]] && grep -q "^Overall:" "$report"; then
    echo "check_demos.sh: $t already checked ($report)"
    continue
  fi
  "$bin" generate --task "$t" --episodes "$episodes" --check --workers "$workers" \
    --report "$report.tmp" > /dev/null
  mv "$report.tmp" "$report"
  echo "check_demos.sh: $t: $(grep '^Overall:' "$report")"
done

# One table of every task's rows, with the overall rate.
{
  echo "# Scripted demonstration success"
  echo
  echo "Produced by \`${TASKS:+TASKS=\"$TASKS\" }bash scripts/check_demos.sh $episodes\`, which runs \`decobench generate --task <task>"
  echo "--episodes $episodes --check\` for every task. Each variation runs $episodes seeded episodes (seed 0, as"
  echo "the datasets); success is judged by the task's own predicates on the final state."
  echo
  echo "| task | kind | variation | success | rate | mean sim s | mean wall s | failures |"
  echo "|---|---|---|---|---|---|---|---|"
  for t in $tasks; do grep "^| $t |" "$out/$t.md"; done
  echo
  for t in $tasks; do grep "^| $t |" "$out/$t.md"; done |
    awk -F'|' '{ split($5, a, "/"); ok += a[1]; n += a[2]; if (a[2] > 0 && a[1] / a[2] < 0.98) low++ }
      END { printf "Overall: %d/%d (%.1f%%); variations below 98 %%: %d.\n", ok, n, 100 * ok / n, low }'
} > results/demo_success.md.tmp
mv results/demo_success.md.tmp results/demo_success.md
tail -1 results/demo_success.md
