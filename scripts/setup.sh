#!/usr/bin/env bash
# Installs the Debian 12 packages hexmpc needs to build and test, only those that are missing.
# Safe to run again: when everything is present it installs nothing and changes nothing.
set -euo pipefail

packages=(
  build-essential cmake
  libeigen3-dev        # Eigen: fixed-size linear algebra on the hot path
  libcli11-dev         # CLI11: command line
  nlohmann-json3-dev   # nlohmann-json: scenario files and summaries
  libsundials-dev      # SUNDIALS CVODE: the plant integrator
  libnlopt-cxx-dev     # NLopt (SLSQP): the Appendix B equilibrium optimisation
  libgtest-dev         # GoogleTest
  libbenchmark-dev     # Google Benchmark
  parallel             # GNU parallel: the sharded-sweep test (tests/batch) and docs/sweeps.md
  clang-14             # clang and libFuzzer's runtime: the fuzz target (scripts/ci-sanitize.sh, fuzz/)
  clang-format-14      # the format check of the files a change touches (scripts/check-format.sh)
  libclang-rt-14-dev
  python3-matplotlib   # figures: scripts/plot_*.py and scripts/reproduce_paper.sh
  python3-numpy
  python3-dev          # the Python module (bindings/python): headers,
  pybind11-dev         #   pybind11 (py::array, exception translation),
  pybind11-json-dev    #   nlohmann::json <-> dict (saves a hand-written converter),
  python3-pytest       #   its tests (tests/python, run by ctest)
  python3-pandas       #   trace_frame(), SweepResult.frame() and examples/python/sweep_pivot.py
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all build dependencies are installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
