#!/usr/bin/env bash
# Every header of a layer, preprocessed on its own with only that layer's include tree
# (build/layer-include/<layer>: its own and the lower layers' directories of src/). An #include of
# a higher layer is then "No such file": the check the per-layer libraries make for every .cpp,
# extended to the headers no .cpp of their own layer includes (e.g. sim/cgmres_controller.hpp).
# usage: test_layer_headers.sh SRC_DIR LAYER_INCLUDE_DIR CXX "EXTERNAL_INCLUDE_FLAGS"
set -u
src=${1:?usage} roots=${2:?usage} cxx=${3:?usage}
read -r -a external <<< "${4:-}"
layers=(model ocp solver equilibrium sim io batch app)
fail=0 count=0
for layer in "${layers[@]}"; do
  [ -d "$roots/$layer" ] || { echo "missing include tree $roots/$layer (configure first)"; exit 1; }
  for h in "$src/$layer"/*.hpp; do
    [ -e "$h" ] || continue
    count=$((count + 1))
    if ! out=$(echo "#include \"$layer/$(basename "$h")\"" |
               "$cxx" -std=c++17 -x c++ -E -o /dev/null -I"$roots/$layer" "${external[@]}" - 2>&1); then
      echo "layer '$layer': $(basename "$h") does not preprocess with only its own and lower layers:"
      echo "$out" | head -5
      fail=1
    fi
  done
done
[ $fail = 0 ] && echo "layer headers: ok ($count headers, each with only its layer's include tree)"
exit $fail
