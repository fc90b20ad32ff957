#!/usr/bin/env bash
# Fails if any C++ source is not formatted with the project's .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
cf=$(command -v clang-format-14 || command -v clang-format)
files=$(git ls-files '*.h' '*.cc' 2>/dev/null || find include source tests benchmarks -name '*.h' -o -name '*.cc')
[[ -n "$files" ]] || files=$(find include source tests benchmarks -name '*.h' -o -name '*.cc')
bad=0
for f in $files; do
  [[ -f "$f" ]] || continue
  if ! "$cf" --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f"; bad=1
  fi
done
[[ $bad -eq 0 ]] && echo "all $(echo $files | wc -w) sources formatted"
exit $bad
