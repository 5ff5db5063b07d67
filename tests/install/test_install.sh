#!/usr/bin/env bash
# cmake --install the build tree into a fresh prefix, build tests/install/consumer against it with
# find_package(hexmpc), run its one controller update, and compare the six thrusts with the first
# row of `hexmpc run` for the same scenario (u1_cmd..u6_cmd): the installed library is the CLI's.
#   test_install.sh BUILD_DIR SOURCE_DIR HEXMPC_BINARY WORK_DIR
set -euo pipefail
build=$1 src=$2 hexmpc=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for h in io/scenario.hpp sim/plant.hpp model/airframe.hpp; do
  [ -f "$work/prefix/include/hexmpc/$h" ] || { echo "not installed: include/hexmpc/$h" >&2; exit 1; }
done
[ ! -e "$work/prefix/include/hexmpc/app" ] || { echo "the CLI's app/ headers were installed" >&2; exit 1; }
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/consumer" -j2 > "$work/build.log"
scenario="$src/configs/recommended/case1.json"
got=$("$work/consumer/hexmpc_consumer" "$scenario")
"$hexmpc" run "$scenario" --set /simulation/duration=0.001 --out "$work/cli" --quiet
want=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "u1_cmd") c = i }
                NR == 2 { print $c "," $(c+1) "," $(c+2) "," $(c+3) "," $(c+4) "," $(c+5) }' "$work/cli/trace.csv")
echo "installed library: $got"
echo "hexmpc run:        $want"
[ -n "$got" ] && [ "$got" = "$want" ]
