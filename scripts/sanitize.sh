#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer runs (GCC, RelWithDebInfo).
#
#   bash scripts/sanitize.sh [--record]   the fast part (CI): the rooms that parse outside input
#                                         (task, dataset, policy, eval, learn) instrumented, the
#                                         other rooms linked from the Release tree build/, and
#                                         the tests of those decoders; build dir build-asan/
#   bash scripts/sanitize.sh --all        every room and every test instrumented (about 35 min
#                                         of build on 2 cores); build dir build-asan-all/
#
# Any sanitizer report fails the run: UBSan does not recover, ASan/LSan abort, and every report
# (also from forked worker processes) is written to <build dir>/sanitizer-logs/ and counted.
# Mesa's OSMesa leaks are suppressed (scripts/lsan_suppressions.txt). A clean --all run, and a
# clean fast run with --record, rewrite their section of results/sanitizers.md.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
mode=fast
record=0
for arg in "$@"; do
  case "$arg" in
    --all) mode=all; record=1 ;;
    --record) record=1 ;;
    *) echo "sanitize.sh: unknown argument '$arg' (expected --all or --record)" >&2; exit 2 ;;
  esac
done
jobs=$(nproc)
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

# The rooms that decode outside input, and the tests of their decoders.
fast_rooms="task;provenance;parallel;dataset;policy;eval;learn"
fast_tests="task/spec_test.cc;task/registry_test.cc;dataset/io_test.cc;dataset/resume_test.cc"
fast_tests+=";policy/remote_codec_test.cc;policy/remote_websocket_test.cc;policy/remote_policy_test.cc"
fast_tests+=";eval/results_test.cc;eval/shard_merge_test.cc;parallel/shard_test.cc;learn/model_test.cc"
fast_tests+=";*/fuzz_regression_test.cc"
prebuilt_rooms=(sim render robot motion demo decompose export deco cli)

start=$(date +%s)
if [ "$mode" = fast ]; then
  dir=build-asan
  # The Release tree of scripts/build.sh: only the libraries of the uninstrumented rooms.
  if [ ! -f build/build.ninja ]; then
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" > /dev/null
  fi
  cmake --build build -j "$jobs" --target "${prebuilt_rooms[@]/#/decobench_}" > /dev/null
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
    -DDECOBENCH_SANITIZE=ON -DDECOBENCH_SANITIZE_ROOMS="$fast_rooms" \
    -DDECOBENCH_PREBUILT_DIR="$root/build" -DDECOBENCH_TEST_SOURCES="$fast_tests" \
    -DDECOBENCH_BUILD_BENCH=OFF > /dev/null
else
  dir=build-asan-all
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
    -DDECOBENCH_SANITIZE=ON -DDECOBENCH_SANITIZE_ROOMS="" -DDECOBENCH_PREBUILT_DIR="" \
    -DDECOBENCH_TEST_SOURCES="" -DDECOBENCH_BUILD_BENCH=OFF > /dev/null
fi
cmake --build "$dir" -j "$jobs" > "$dir/sanitize-build.log" 2>&1 || {
  tail -n 60 "$dir/sanitize-build.log"
  exit 1
}
built=$(date +%s)

logs="$root/$dir/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
common="log_path=$logs/report:print_stacktrace=1"
export ASAN_OPTIONS="$common:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="$common:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan_suppressions.txt:print_suppressions=0"
status=0
ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 1200 > "$dir/sanitize-test.log" 2>&1 ||
  status=$?
finished=$(date +%s)
reports=$(find "$logs" -type f | wc -l)
summary=$(grep -E "tests passed|tests failed" "$dir/sanitize-test.log" | tail -n 1)
echo "sanitize.sh ($mode): $summary; $reports sanitizer report(s); build $((built - start)) s," \
  "tests $((finished - built)) s (logs: $dir/sanitize-test.log, $dir/sanitizer-logs/)"
if [ "$reports" -gt 0 ]; then
  for f in "$logs"/*; do
    echo "---- $f"
    head -n 40 "$f"
  done
fi
if [ "$status" -ne 0 ] || [ "$reports" -gt 0 ]; then
  grep -E "^\s+[0-9]+ - |Failed|Exception" "$dir/sanitize-test.log" | head -n 40 || true
  exit 1
fi

if [ "$record" -eq 1 ]; then
  if [ "$mode" = fast ]; then title="Fast part (CI: \`.ci/run\`)"; else title="Whole suite"; fi
  rooms_note=""
  if [ "$mode" = fast ]; then
    rooms_note="; instrumented rooms ${fast_rooms//;/, }, the others linked from the Release tree build/"
  fi
  dirty=""
  git diff --quiet HEAD -- src include tests fuzz cmake || dirty=" plus uncommitted changes"
  section=$(cat <<EOF
<!-- begin $mode -->
## $title

Command: \`bash scripts/sanitize.sh $*\` (build dir \`$dir/\`, GCC $(gcc -dumpfullversion),
RelWithDebInfo, \`-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined\`$rooms_note).
Date: $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD)$dirty, $(nproc) cores.

| tests | sanitizer reports | build (wall) | tests (wall) |
|---|---|---|---|
| $summary | $reports | $((built - start)) s | $((finished - built)) s |
<!-- end $mode -->
EOF
)
  out=results/sanitizers.md
  old=""
  [ -f "$out" ] && old=$(cat "$out")
  {
    echo "# Sanitizer runs (AddressSanitizer + UndefinedBehaviorSanitizer)"
    echo
    echo "Written by \`scripts/sanitize.sh\` after a clean run (0 failed tests, 0 reports)."
    for m in fast all; do
      echo
      if [ "$m" = "$mode" ]; then
        echo "$section"
      elif grep -q "<!-- begin $m -->" <<< "$old"; then
        sed -n "/<!-- begin $m -->/,/<!-- end $m -->/p" <<< "$old"
      else
        flag=--record
        name="Fast part"
        if [ "$m" = all ]; then flag=--all; name="Whole suite"; fi
        echo "<!-- begin $m -->"
        echo "## $name: no clean run recorded yet (\`bash scripts/sanitize.sh $flag\`)"
        echo "<!-- end $m -->"
      fi
    done
  } > "$out.tmp"
  mv "$out.tmp" "$out"
  echo "sanitize.sh: recorded in $out"
fi
