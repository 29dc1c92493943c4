#!/usr/bin/env bash
# The main job. Sets up, builds, then runs the embedded default pipeline.
# Today: renders the cameras of the workspace and the domain scenes to out/render/, generates
# scripted demonstrations of every source task into out/demos/<task>.hdf5 and refreshes
# results/perf.md. (Later stages - decompose, evaluate, tables - are added as they land.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
for scene in workspace drawer cupboard rubbish; do
  ./build/decobench render --scene "$scene" --out "out/render/$scene" --width 256 --height 256
done
./build/decobench generate --task source --episodes "${DECOBENCH_EPISODES:-4}" --seed 0 --out out/demos
./build/bench/perf_report --out results/perf.md
echo "run.sh: images in out/render/, demonstrations in out/demos/, figures in results/perf.md"
