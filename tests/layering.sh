#!/usr/bin/env bash
# Checks the layer rule: model -> ocp -> solver -> equilibrium -> sim -> io -> batch -> app.
# A second check beside the build: each layer is its own library compiling against only its own
# and the lower layers' directories (CMakeLists.txt), and tests/cmake/test_layer_headers.sh
# preprocesses every header that way. This grep also catches a relative "../io/..." path.
# A file in a layer may include only its own layer and the layers below it.
set -u
src=${1:?usage: layering.sh SRC_DIR}
layers=(model ocp solver equilibrium sim io batch app)
fail=0
for i in "${!layers[@]}"; do
  layer=${layers[$i]}
  [ -d "$src/$layer" ] || continue
  higher=("${layers[@]:$((i + 1))}")
  for h in "${higher[@]}"; do
    hits=$(grep -rnE "#include \"(\.\./)*$h/" "$src/$layer" 2>/dev/null)
    if [ -n "$hits" ]; then
      echo "layer '$layer' includes higher layer '$h':"
      echo "$hits"
      fail=1
    fi
  done
done
[ $fail = 0 ] && echo "layering: ok (${layers[*]})"
exit $fail
