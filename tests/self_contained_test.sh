#!/usr/bin/env bash
# No tracked file points at the folder beside the project that the founding
# brief came with (a user's clone has no such sibling).
set -euo pipefail
cd "$1"
sibling="shared"
pattern="\\.\\./${sibling}\\b"
self="tests/$(basename "$0")"
# grep's and xargs' exit codes say nothing useful here (no match in one batch
# of files is status 1): decide on the lines found
hits="$(git ls-files -z | xargs -0 grep -nIE -- "$pattern" 2>/dev/null | grep -v "^${self}:" || true)"
if [ -n "$hits" ]; then
  printf '%s\n' "$hits"
  echo "a tracked file reads the sibling ${sibling} folder (above)"; exit 1
fi
echo "no tracked file reads a sibling ${sibling} folder"
