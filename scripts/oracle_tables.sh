#!/usr/bin/env bash
# Regenerates the oracle's result tables from fresh logs:
#   results/eval_oracle_{long_horizon,atomic}.{md,csv,tex}   the oracle alone and with DeCo
#   results/eval_ablation_chaining_long_horizon.*            DeCo with K = 0 and K = 6 chaining poses
# (the full protocol's table and time: scripts/time_full_protocol.sh).
#
#   bash scripts/oracle_tables.sh
#
# Environment: BIN (default build/decobench), EPISODES (10; the ablation uses half), SEEDS (3).
set -euo pipefail
cd "$(dirname "$0")/.."

bin=${BIN:-build/decobench}
episodes=${EPISODES:-10}
seeds=${SEEDS:-3}
[[ -x $bin ]] || bash scripts/build.sh
out=out/oracle_tables
rm -rf "$out"
mkdir -p "$out"

echo "oracle_tables.sh: the oracle alone and with DeCo ($episodes episodes x $seeds seeds)"
"$bin" eval --policy oracle --deco both --tasks long_horizon atomic --episodes "$episodes" \
  --seeds "$seeds" --out "$out/main" --tables results/eval_oracle > "$out.main.log" 2>&1

half=$(( (episodes + 1) / 2 ))
echo "oracle_tables.sh: chaining ablation, K = 0 and K = 6 ($half episodes x $seeds seeds)"
for k in 0 6; do
  "$bin" eval --policy oracle --deco on --tasks long_horizon --episodes "$half" --seeds "$seeds" \
    --chaining-poses "$k" --variant "K=$k" --out "$out/ablation" \
    --tables results/eval_ablation_chaining > "$out.ablation_$k.log" 2>&1
done
grep -h '^| \*\*Average' results/eval_oracle_long_horizon.md results/eval_oracle_atomic.md \
  results/eval_ablation_chaining_long_horizon.md
