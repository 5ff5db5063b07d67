#!/usr/bin/env bash
# HEXMPC_MARCH is validated at configure time: a value the compiler refuses, or one that is not a
# CPU name, stops cmake with an error naming the option; nothing is built. Configure only.
#   test_march_option.sh SOURCE_DIR CXX_COMPILER
set -u
src=$1
cxx=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect_refused() {  # $1: value, $2: text the error must contain
  local dir="$tmp/b$RANDOM"
  if cmake -S "$src" -B "$dir" -DCMAKE_CXX_COMPILER="$cxx" -DHEXMPC_BUILD_TESTS=OFF -DHEXMPC_BUILD_BENCH=OFF \
      -DHEXMPC_MARCH="$1" >"$tmp/log" 2>&1; then
    echo "FAIL: HEXMPC_MARCH=\"$1\" was accepted"
    fail=1
  elif ! grep -q "$2" "$tmp/log"; then
    echo "FAIL: HEXMPC_MARCH=\"$1\": the error does not say \"$2\":"
    cat "$tmp/log"
    fail=1
  else
    echo "ok: HEXMPC_MARCH=\"$1\" refused"
  fi
}
expect_refused "not-a-cpu-xyz" "HEXMPC_MARCH: .* does not accept -march=not-a-cpu-xyz"
expect_refused "native;rm -rf" "HEXMPC_MARCH: expected a CPU name"
exit $fail
