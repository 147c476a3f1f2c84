#!/usr/bin/env bash
# No tracked file points outside the project (a user's clone has no ../shared).
set -euo pipefail
cd "$1"
if git ls-files -z | xargs -0 grep -nI -- '\.\./shared' -- 2>/dev/null | grep -v '^tests/self_contained_test.sh:'; then
  echo "a tracked file reads ../shared (above)"; exit 1
fi
echo "no tracked file reads ../shared"
