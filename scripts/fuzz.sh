#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with Debian's clang-14 (-fsanitize=fuzzer,address,
# undefined; only the rooms each decoder needs) into build-fuzz/ and runs each for a bounded time
# from its seed corpus fuzz/corpus/<target>/. Fails if any target crashes, leaks, times out on an
# input or breaks a sanitizer check; the input is left in build-fuzz/crashes/<target>/.
#
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET] [--runs N] [--seed S] [--record] [--no-build]
#                        [TARGET ...]
#
# SECONDS_PER_TARGET defaults to 60. Targets: remote_codec websocket task_yaml episode_log
# learned_model dataset_reader (default: all). New inputs found are kept in build-fuzz/corpus/
# (not in git) and reused by the next run. --runs N stops each target after N inputs (or the
# seconds, whichever comes first) and --seed S fixes libFuzzer's random seed: with both and an
# empty build-fuzz/corpus/ (a fresh clone, as in CI) every machine tries the same inputs in the
# same order, so a CI failure reproduces. --record appends each run (target, seconds,
# executions, crashes) to results/fuzzing.md and updates its cumulative table. --no-build runs
# the targets already in build-fuzz/ as they are.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
all_targets=(remote_codec websocket task_yaml episode_log learned_model dataset_reader)
seconds=60
record=0
build=1
targets=()
limits=()
expect=""
for arg in "$@"; do
  if [ -n "$expect" ]; then
    if [[ "$arg" == '' || "$arg" == *[!0-9]* ]]; then
      echo "fuzz.sh: --$expect needs a non-negative integer, got '$arg'" >&2
      exit 2
    fi
    limits+=("-$expect=$arg")
    expect=""
    continue
  fi
  case "$arg" in
    --record) record=1 ;;
    --no-build) build=0 ;;
    --runs) expect=runs ;;
    --seed) expect=seed ;;
    '' | *[!0-9]*)
      if [[ " ${all_targets[*]} " == *" $arg "* ]]; then
        targets+=("$arg")
      else
        echo "fuzz.sh: unknown argument '$arg' (targets: ${all_targets[*]})" >&2
        exit 2
      fi
      ;;
    *) seconds=$arg ;;
  esac
done
if [ -n "$expect" ]; then
  echo "fuzz.sh: --$expect needs a value" >&2
  exit 2
fi
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
if [ "$seconds" -lt 1 ]; then
  echo "fuzz.sh: SECONDS_PER_TARGET must be at least 1" >&2
  exit 2
fi
for tool in clang-14 clang++-14; do
  command -v "$tool" > /dev/null || {
    echo "fuzz.sh: $tool not found; run bash scripts/setup.sh (clang-14, libfuzzer-14-dev)" >&2
    exit 1
  }
done

dir=build-fuzz
if [ "$build" -eq 1 ]; then
  launcher=()
  if command -v ccache > /dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  flags="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer"
  flags+=" -fno-sanitize-recover=undefined"
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DDECOBENCH_FUZZ=ON -DDECOBENCH_BUILD_TESTS=OFF -DDECOBENCH_BUILD_BENCH=OFF \
    > "$dir.configure.log" 2>&1 || {
    cat "$dir.configure.log"
    exit 1
  }
  rm -f "$dir.configure.log"
  build_start=$(date +%s)
  cmake --build "$dir" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" > "$dir/fuzz-build.log" 2>&1 || {
    tail -n 60 "$dir/fuzz-build.log"
    exit 1
  }
  echo "fuzz.sh: built ${#targets[@]} target(s) in $(($(date +%s) - build_start)) s"
fi

export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan_suppressions.txt:print_suppressions=0"
failed=0
rows=()
for t in "${targets[@]}"; do
  corpus="$dir/corpus/$t"
  crashes="$dir/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  if [ ! -x "$dir/fuzz/fuzz_$t" ]; then
    echo "fuzz.sh: $dir/fuzz/fuzz_$t is not built (run without --no-build)" >&2
    exit 1
  fi
  mkdir -p "$dir/logs"
  log="$dir/logs/$t-$(date -u +%Y%m%dT%H%M%S)-$$.log"
  rc=0
  run_start=$(date +%s)
  # The first folder collects new inputs; the seeds in git are read only.
  "$dir/fuzz/fuzz_$t" -max_total_time="$seconds" "${limits[@]}" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$crashes/" "$corpus" "fuzz/corpus/$t" > "$log" 2>&1 ||
    rc=$?
  elapsed=$(($(date +%s) - run_start))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  execs=${execs:-0}
  found=0
  if [ "$rc" -ne 0 ]; then
    found=1
    failed=1
    echo "fuzz.sh: $t FAILED (exit $rc), input in $crashes/; the report:" >&2
    grep -E "ERROR|SUMMARY|runtime error|Test unit written|==[0-9]+==" "$log" | head -n 20 >&2 || true
  fi
  echo "fuzz.sh: $t: $elapsed s, $execs executions, $found crash(es) (log: $log)"
  rows+=("| $(date -u '+%Y-%m-%d %H:%M') | $t | $elapsed | $execs | $found |")
done

if [ "$record" -eq 1 ]; then
  out=results/fuzzing.md
  runs=()
  if [ -f "$out" ]; then
    mapfile -t runs < <(sed -n '/<!-- runs -->/,$p' "$out" | grep '^| 20' || true)
  fi
  runs+=("${rows[@]}")
  {
    echo "# Fuzzing (libFuzzer, clang-14, -fsanitize=fuzzer,address,undefined)"
    echo
    echo "Written by \`bash scripts/fuzz.sh SECONDS --record\` (each run appends its rows; the"
    echo "totals add every recorded run). A crash is any sanitizer report, uncaught exception,"
    echo "leak, or input slower than 10 s; docs/fuzzing.md lists each one found and its fix."
    echo "Machine: $(nproc) cores, shared."
    echo
    echo "| target | runs | seconds | executions | crashes |"
    echo "|---|---|---|---|---|"
    printf '%s\n' "${runs[@]}" | awk -F'|' '
      { t = $3; gsub(/ /, "", t); if (!(t in n)) order[++k] = t;
        n[t]++; s[t] += $4; e[t] += $5; c[t] += $6 }
      END { for (i = 1; i <= k; i++) { t = order[i];
        printf "| %s | %d | %d | %d | %d |\n", t, n[t], s[t], e[t], c[t] } }'
    echo
    echo "<!-- runs -->"
    echo "| date (UTC) | target | seconds | executions | crashes |"
    echo "|---|---|---|---|---|"
    printf '%s\n' "${runs[@]}"
  } > "$out.tmp"
  mv "$out.tmp" "$out"
  echo "fuzz.sh: recorded in $out"
fi
exit "$failed"
