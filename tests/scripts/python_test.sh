#!/usr/bin/env bash
# Runs a Python test script with a python3 that has numpy and matplotlib ($PYTHON, python3 on PATH or
# Debian's /usr/bin/python3); exits 77 (ctest SKIP_RETURN_CODE) when there is none.
#   tests/scripts/python_test.sh SCRIPT.py [ARGS...]
set -euo pipefail
for p in ${PYTHON:-} python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import numpy, matplotlib' >/dev/null 2>&1; then
    exec "$p" "$@"
  fi
done
echo "python_test.sh: no python3 with numpy and matplotlib (scripts/setup.sh installs them); skipped" >&2
exit 77
