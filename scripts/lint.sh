#!/usr/bin/env bash
# The habits the test command checks before it builds: every C++ file as the committed
# .clang-format writes it, and the Python free of what pyflakes finds (unused imports and
# variables, undefined names), and every seeded mutation of scripts/mutate.sh still applying.
# Prints the offending files; exit 1 when there are any.
set -euo pipefail
cd "$(dirname "$0")/.."
status=0
mapfile -t cpp < <(find app bench include python src tests -name node_modules -prune -o \
  \( -name '*.cpp' -o -name '*.h' \) -print | sort)
for f in "${cpp[@]}"; do
  if ! clang-format --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "lint: $f is not formatted (clang-format -i $f)"
    status=1
  fi
done
mapfile -t py < <(find examples python scripts tests setup.py -name node_modules -prune -o \
  -name '*.py' -print | sort)
if ! pyflakes3 "${py[@]}"; then status=1; fi
# The configuration's reader stays split by section: each part below 400 lines.
for f in src/io/config*.cpp; do
  if [ "$(wc -l <"$f")" -ge 400 ]; then
    echo "lint: $f has $(wc -l <"$f") lines: split it by section (at most 399)"
    status=1
  fi
done
# Every seeded mutation still applies to the sources (scripts/mutate.sh; nothing is built).
if ! MUTATE_CHECK=1 bash scripts/mutate.sh >/dev/null; then
  MUTATE_CHECK=1 bash scripts/mutate.sh | grep "^mutation" || true
  status=1
fi
[ "$status" -eq 0 ] && echo "lint: ${#cpp[@]} C++ files formatted, ${#py[@]} Python files clean"
exit "$status"
