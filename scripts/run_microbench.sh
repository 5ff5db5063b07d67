#!/usr/bin/env bash
# Runs the Google Benchmark microbenchmarks of bench/ (not part of ctest) and writes their JSON.
#   scripts/run_microbench.sh [OUT.json]      default: results/bench/microbench.json
# Builds hexmpc_microbench in $HEXMPC_BUILD_DIR (default build-mb, Release) when needed. Extra
# benchmark flags can be passed in $MICROBENCH_ARGS, e.g. MICROBENCH_ARGS="--benchmark_filter=BM_Update".
# Each benchmark runs 5 repetitions; only the aggregates (mean, median, stddev, cv) are reported.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HEXMPC_BUILD_DIR:-$root/build-mb}
out=${1:-$root/results/bench/microbench.json}
jobs=${JOBS:-2}

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j"$jobs" --target hexmpc_microbench
bin=$build/hexmpc_microbench
if [ ! -x "$bin" ]; then
  echo "run_microbench: $bin was not built (is Google Benchmark installed? find_package(benchmark))" >&2
  exit 1
fi

cpu=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -n1)
load=$(cut -d' ' -f1-3 /proc/loadavg)
echo "CPU model: ${cpu:-unknown}"
echo "load average before the run: $load ($(nproc) CPUs)"
mkdir -p "$(dirname "$out")"
# shellcheck disable=SC2086
"$bin" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out" --benchmark_out_format=json \
  --benchmark_context=cpu_model="${cpu:-unknown}" --benchmark_context=load_average="$load" \
  ${MICROBENCH_ARGS:-}
echo "CPU model: ${cpu:-unknown}"
echo "load average after the run: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "wrote $out"
