#!/usr/bin/env bash
# Configures and builds DeCoBench (Release) into build/. Used by test.sh and run.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j "$jobs" >> build.log 2>&1 || { tail -n 60 build.log; exit 1; }
echo "build.sh: built into build/ (log: build.log)"
