#!/usr/bin/env bash
# The main job. Sets up, builds, then runs the embedded default pipeline.
# Today: renders the workspace scene's four cameras to out/render/ and refreshes results/perf.md.
# (Later stages - generate, decompose, evaluate, tables - are added here as they land.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/decobench render --scene workspace --out out/render --width 256 --height 256
./build/bench/perf_report --out results/perf.md
echo "run.sh: images in out/render/, figures in results/perf.md"
