#!/usr/bin/env bash
# ctest: scripts/reproduce_paper.sh --quick runs end to end and writes its report and figures.
#   tests/scripts/test_reproduce_quick.sh SOURCE_DIR HEXMPC_BINARY OUT_DIR
# Exit 77 (skipped) only when python3 with numpy and matplotlib is missing.
set -euo pipefail
src=$1 bin=$2 out=$3
rm -rf "$out"
rc=0
bash "$src/scripts/reproduce_paper.sh" --quick --hexmpc "$bin" --out "$out" || rc=$?
if [ $rc -ne 0 ]; then exit $rc; fi
fail=0
expect() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=$((fail + 1)); fi; }
expect "README.md written, in quick mode" "grep -q 'QUICK MODE' '$out/README.md'"
expect "the claims table has rows" "[ \$(grep -c '^| [0-9]' '$out/README.md') -ge 10 ]"
expect "no placeholder in the table" "! grep -qi 'todo\|tbd\|xxx' '$out/README.md'"
for f in paper-case1_states paper-case1_inputs recommended-case4_states recommended-case4_inputs bench; do
  expect "figure $f.png" "[ -s '$out/figures/$f.png' ]"
done
expect "summaries copied" "[ -s '$out/summaries/recommended-case1.json' ] && [ -s '$out/summaries/recommended-case1.stats.json' ]"
expect "equilibrium of case 4" "[ -s '$out/equilibrium/case4.json' ]"
expect "work directory (traces) removed" "[ ! -d '$out/work' ]"
echo "$((12 - fail)) passed, $fail failed"
[ $fail -eq 0 ]
