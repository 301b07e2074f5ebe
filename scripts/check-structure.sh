#!/usr/bin/env bash
# The structure's rules, checked: no source file over 600 lines and no function over 80 lines
# (tests, generated tables and third-party code aside), and no path outside the repository in an
# #include of the library. Prints each offender; exit 1 when there is one.
# Usage: scripts/check-structure.sh [--functions-only|--files-only]   (needs universal-ctags)
set -euo pipefail
cd "$(dirname "$0")/.."
max_file_lines=600
max_function_lines=80
command -v ctags >/dev/null || { echo "check-structure: needs universal-ctags (scripts/setup.sh)" >&2; exit 2; }

# The project's code: every C++ file but the tests (their tables and fixtures may be long).
mapfile -t sources < <(git ls-files '*.hpp' '*.cpp' '*.h' | grep -vE '^(tests|build)' || true)
status=0

if [ "${1:-}" != --functions-only ]; then
  for f in "${sources[@]}"; do
    n=$(wc -l < "$f")
    if [ "$n" -gt "$max_file_lines" ]; then
      echo "file over $max_file_lines lines: $f ($n)"
      status=1
    fi
  done
fi

if [ "${1:-}" != --files-only ]; then
  # ctags gives each function's first and last line (a lambda is part of its function).
  while IFS=$'\t' read -r name file first last; do
    if [ $(( last - first + 1 )) -gt "$max_function_lines" ]; then
      echo "function over $max_function_lines lines: $file:$first $name ($(( last - first + 1 )))"
      status=1
    fi
  done < <(ctags --c++-kinds=f --fields=+ne --language-force=C++ -o - "${sources[@]}" 2>/dev/null |
           awk -F'\t' '{line=""; end=""; for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) line = substr($i, 6); if ($i ~ /^end:/) end = substr($i, 5) }
                        if (line != "" && end != "") print $1 "\t" $2 "\t" line "\t" end}')
fi

if grep -rnE '#include *"\.\./' include src 2>/dev/null; then
  echo "an #include above the library's own folders (above)"
  status=1
fi
exit "$status"
