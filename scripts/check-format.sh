#!/usr/bin/env bash
# CI: the C++ files a change touches are clang-format-14 clean (.clang-format), and commit subjects
# are under 100 characters. "A change" is every commit since the one named in .ci/format-since, when
# formatting began to be enforced: a file any of them touched must be formatted whole, so the checked
# set grows as files are edited, and untouched files are not reformatted for the sake of it. In a
# work tree, uncommitted and untracked C++ files count as touched too (so --fix before `git add`
# formats a new file).
#
#   bash scripts/check-format.sh          # check (exit 1 on the first unformatted file or long subject)
#   bash scripts/check-format.sh --fix    # format the touched files in place
set -euo pipefail
cd "$(dirname "$0")/.."

since="$(tr -d '[:space:]' < .ci/format-since)"
fix=0
[ "${1:-}" = "--fix" ] && fix=1
formatter="$(command -v clang-format-14 || true)"
if [ -z "$formatter" ]; then
  echo "check-format: clang-format-14 is not installed (scripts/setup.sh installs it)" >&2
  exit 1
fi

if git cat-file -e "${since}^{commit}" 2>/dev/null; then
  log_range=("${since}..HEAD")
  # Committed since then, changed in the work tree, and new files not yet added (a clean clone,
  # as in CI, has only the first).
  files="$( (git diff --name-only --diff-filter=ACMR "$since" -- '*.cpp' '*.hpp'
    git ls-files --others --exclude-standard -- '*.cpp' '*.hpp') | sort -u)"
else
  # A shallow clone without that commit: check what the last commit touched.
  echo "check-format: commit $since not in this clone; checking the files of HEAD only" >&2
  log_range=(-1 HEAD)
  files="$(git diff-tree --no-commit-id --name-only --diff-filter=ACMR -r HEAD -- '*.cpp' '*.hpp' | sort -u)"
fi

status=0
count=0
for f in $files; do
  [ -f "$f" ] || continue
  count=$((count + 1))
  if [ "$fix" = 1 ]; then
    "$formatter" -i "$f"
  elif ! "$formatter" --dry-run --Werror "$f" 2> /dev/null; then
    echo "check-format: $f is not clang-format-14 clean; run: clang-format-14 -i $f" >&2
    status=1
  fi
done
echo "check-format: $count C++ files touched since ${since:0:7} checked"

while IFS= read -r line; do
  subject="${line#* }"
  if [ "${#subject}" -ge 100 ]; then
    echo "check-format: commit ${line%% *}: subject of ${#subject} characters (keep it under 100; details in the body)" >&2
    status=1
  fi
done < <(git log --format='%h %s' --no-merges "${log_range[@]}")
exit "$status"
