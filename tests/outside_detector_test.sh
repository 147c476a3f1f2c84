#!/usr/bin/env bash
# The README's three commands with a detector written outside the project
# (examples/outside_detector, numpy only): record the frozen benchmark, run the
# detector on it, score its file beside cog. Usage: outside_detector_test.sh BEAMGUIDE PYTHON SOURCE_DIR
set -euo pipefail
tool="$1"; python="$2"; src="$3"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
"$tool" record --preset benchmark-v1 --out "$dir/benchmark-v1" > "$dir/record.txt"
grep -q "this is the published benchmark-v1 checksum" "$dir/record.txt" || { cat "$dir/record.txt"; exit 1; }
"$python" "$src/examples/outside_detector/detect_centroid.py" "$dir/benchmark-v1" > "$dir/centroid.csv"
"$tool" score "$dir/benchmark-v1" "$dir/centroid.csv" --name centroid --compare cog --no-plots --quiet \
  --out "$dir/score" > "$dir/score.txt"
for want in "every one of the 1600 frames has a row" "| centroid | c015 |" "| cog | c015 |"; do
  grep -qF -- "$want" "$dir/score.txt" || { cat "$dir/score.txt"; echo "missing: $want"; exit 1; }
done
echo "score of an outside detector on benchmark-v1: ok"
