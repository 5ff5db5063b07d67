#!/usr/bin/env bash
# CI, after the README test command (.ci/run): the same code under AddressSanitizer and
# UndefinedBehaviorSanitizer, then the scenario/sweep fuzz target. Any sanitizer report, test
# failure or fuzz finding fails the script. Build directories of its own: build-sanitize and
# build-fuzz. On 2 cores it took 16 min from clean (build 11, unit tests 1, fuzz build 3, fuzz 1).
#
#   bash scripts/ci-sanitize.sh            # everything
#   HEXMPC_FUZZ_SECONDS=300 bash scripts/ci-sanitize.sh fuzz   # only the fuzz step, longer
set -euo pipefail
cd "$(dirname "$0")/.."

steps="${1:-all}"
fuzz_seconds="${HEXMPC_FUZZ_SECONDS:-60}"
# Every report aborts the process (so the test or run fails); leaks are reported at exit.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

elapsed() { echo "$(( $(date +%s) - $1 )) s"; }

if [ "$steps" = all ] || [ "$steps" = sanitize ]; then
  t0=$(date +%s)
  # -O1 instead of Debug's -O0: Eigen at -O0 under ASan is ~10x slower; NDEBUG stays off, so
  # Eigen's and the standard library's assertions stay on. One copy of the kernels: the clones
  # (src/solver/cpu_dispatch.hpp) are the same source, flattened twice, and under ASan that took
  # src/io/method_cgmres.cpp from 182 s to 484 s to compile; the AVX2 clone gives the same bits
  # as this copy (CpuDispatch.EveryCloneGivesTheBaselineBits, in the release build's tests).
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DHEXMPC_SANITIZE=ON \
    -DHEXMPC_BUILD_BENCH=OFF -DHEXMPC_KERNEL_CLONES=OFF
  cmake --build build-sanitize -j2
  echo "ci-sanitize: ASan+UBSan build: $(elapsed "$t0")"

  t0=$(date +%s)
  # The fast unit tests (ctest -L unit; the 20 s closed loops of tests/integration are label long),
  # except the two Python figure tests (plot_scripts, reproduce_paper_quick): they spend their
  # time in matplotlib (about 4 min under ASan) and run the binary on what the closed loop below
  # and the C/GMRES unit tests already cover; and install_find_package, which builds an outside
  # project against the installed tree (a minute, and the release build runs it).
  ctest --test-dir build-sanitize -L unit -E '^(plot_scripts|reproduce_paper_quick|install_find_package)$' --output-on-failure -j2
  echo "ci-sanitize: unit tests under ASan+UBSan: $(elapsed "$t0")"

  t0=$(date +%s)
  # One short closed loop through the real binary: C/GMRES case 1, 0.5 s.
  rm -rf build-sanitize/ci-run
  log=build-sanitize/ci-run.log
  if ! ./build-sanitize/hexmpc run configs/recommended/case1.json --set /simulation/duration=0.5 \
      --out build-sanitize/ci-run >"$log" 2>&1; then
    cat "$log"
    echo "ci-sanitize: the closed-loop run failed" >&2
    exit 1
  fi
  cat "$log"
  if grep -qE "AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:" "$log"; then
    echo "ci-sanitize: sanitizer report in the closed-loop run" >&2
    exit 1
  fi
  grep -q '"status": "' build-sanitize/ci-run/summary.json
  echo "ci-sanitize: closed-loop run under ASan+UBSan: $(elapsed "$t0")"
fi

if [ "$steps" = all ] || [ "$steps" = fuzz ]; then
  t0=$(date +%s)
  cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
    -DHEXMPC_FUZZ=ON -DHEXMPC_BUILD_TESTS=OFF -DHEXMPC_BUILD_BENCH=OFF
  cmake --build build-fuzz -j2 --target hexmpc_fuzz_scenario
  echo "ci-sanitize: fuzz build: $(elapsed "$t0")"

  t0=$(date +%s)
  # Seed corpus: every config, the committed seeds (with --set lines) and the hostile files.
  rm -rf build-fuzz/corpus build-fuzz/artifacts
  mkdir -p build-fuzz/corpus build-fuzz/artifacts
  find configs fuzz/seeds tests/data/bad -type f \( -name '*.json' -o -name '*.txt' \) | while read -r f; do
    cp "$f" "build-fuzz/corpus/$(echo "$f" | tr '/' '_')"
  done
  log=build-fuzz/fuzz.log
  set +e
  ./build-fuzz/hexmpc_fuzz_scenario -max_total_time="$fuzz_seconds" -max_len=8192 -dict=fuzz/scenario.dict \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/ \
    build-fuzz/corpus >"$log" 2>&1
  rc=$?
  set -e
  grep -E "^stat::|^Done " "$log" || true
  if [ "$rc" -ne 0 ] || [ -n "$(ls -A build-fuzz/artifacts)" ]; then
    tail -n 60 "$log"
    echo "ci-sanitize: the fuzz target found a defect (exit $rc); the input is in build-fuzz/artifacts/" >&2
    exit 1
  fi
  echo "ci-sanitize: fuzzing: $(elapsed "$t0")"
fi
