#!/usr/bin/env bash
# Libraries write data; the tool draws it. No library source (common, control,
# guidance, vision, sim, data) starts a process or names a Python script: the
# plotting calls live in apps/plots.h.
set -euo pipefail
cd "$1"
pattern='std::system\(|popen\(|exec[lv]p?\(|\.py\b'
# decide on the lines found (grep's exit code is 1 when a batch has no match)
hits="$(git ls-files -z -- common control guidance vision sim data | grep -zE '\.(cc|h)$' |
        xargs -0 grep -nE -- "$pattern" 2>/dev/null || true)"
if [ -n "$hits" ]; then
  printf '%s\n' "$hits"
  echo "a library starts a process or a script (above): plotting belongs to apps/"; exit 1
fi
echo "no library starts a process or a script"
