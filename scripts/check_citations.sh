#!/usr/bin/env bash
# The citation index: every equation of both seeds must be cited with its token where it is
# implemented ([seed000 eq.1]..[seed000 eq.3], [seed001 eq.1]..[seed001 eq.7]; sections as
# [seed001 §4.5.2]). Prints token -> files; fails when an equation is cited nowhere in src/.
# Run from anywhere: bash scripts/check_citations.sh [--markdown]
set -euo pipefail
cd "$(dirname "$0")/.."
equations=("000 1" "000 2" "000 3" "001 1" "001 2" "001 3" "001 4" "001 5" "001 6" "001 7")
missing=0
for e in "${equations[@]}"; do
  set -- $e
  token="[seed$1 eq.$2]"
  files=$(grep -rlF "$token" src apps | sort | tr '\n' ' ')
  if [ -z "$files" ]; then
    echo "check_citations: $token is cited nowhere in src/ or apps/" >&2
    missing=1
  elif [ "${MD:-}" = 1 ] || [ "${1:-}" = --markdown ]; then
    echo "| \`$token\` | $(echo "$files" | sed 's/ $//; s/ /, /g') |"
  else
    echo "$token: $files"
  fi
done
exit $missing
