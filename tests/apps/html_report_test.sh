#!/usr/bin/env bash
# report.html of a run (with its animation) and of a campaign, opened in a real
# headless browser (Debian's chromium): no console message, a screenshot that
# is not blank, the animation decoded, the runs table sorted by #sort=COLUMN,
# and nothing loaded from outside the file. Skips (77) without chromium.
# Usage: html_report_test.sh BEAMGUIDE PYTHON SOURCE_DIR
set -euo pipefail
tool="$1" python="$2" src="$3"
browser="$(command -v chromium || command -v chromium-browser || true)"
if [ -z "$browser" ]; then echo "SKIP: no chromium (apt-get install chromium)"; exit 77; fi
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# open FILE[#fragment]: DOM on stdout; the console's lines in $dir/console
open_page() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars --enable-logging=stderr --v=0 \
    --virtual-time-budget=5000 --dump-dom "file://$1" 2>"$dir/log"
  grep 'CONSOLE' "$dir/log" >"$dir/console" || true
}
screenshot() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars --window-size=1200,1600 \
    --screenshot="$2" "file://$1" 2>/dev/null >/dev/null
  # not blank: grey levels spread, and 3% of the page dark (text, tables, figures)
  "$python" - "$2" <<'EOF'
import sys
import numpy as np
from PIL import Image
a = np.asarray(Image.open(sys.argv[1]).convert("L"), dtype=float)
ink = float((a < 200).mean())
print(f"{sys.argv[1]}: {a.shape[1]}x{a.shape[0]}, grey sd {a.std():.1f}, {100 * ink:.0f}% ink")
sys.exit(0 if a.shape == (1600, 1200) and a.std() > 20 and ink > 0.03 else 1)
EOF
}
self_contained() {  # every src= and href= of the page is a data: URI or a fragment
  if grep -oE '(src|href)="[^"#d][^"]*"' "$1" | grep -v '^src="data:' | grep -v '^href="data:' >"$dir/outside"; then
    cat "$dir/outside"; fail "$1 loads something from outside itself"
  fi
}

"$tool" run "$src/sim/loop/scenarios/impulse_endpoint.yaml" --set duration_s=0.8 --animate --quiet \
  --out "$dir/run" >/dev/null 2>"$dir/run.err" || { cat "$dir/run.err"; fail "run --animate"; }
[ -f "$dir/run/report.html" ] || fail "run wrote no report.html"
self_contained "$dir/run/report.html"
grep -q 'data:video/mp4;base64,' "$dir/run/report.html" || fail "the animation is not embedded"
grep -q 'data:image/png;base64,' "$dir/run/report.html" || fail "the figures are not embedded"
grep -q 'link1_length_m: 0.3' "$dir/run/report.html" || fail "the resolved config is not in the report"
open_page "$dir/run/report.html" >"$dir/run.dom"
[ ! -s "$dir/console" ] || { cat "$dir/console"; fail "console messages in the run's report"; }
grep -q 'data-decoded="1280x720"' "$dir/run.dom" || fail "the browser did not decode the 1280x720 animation"
screenshot "$dir/run/report.html" "$dir/run.png" || fail "the run report's screenshot is blank"

cat >"$dir/c.yaml" <<EOF
name: html_test
seed: 1
seeds_per_point: 1
set: [duration_s=0.6]
variants:
  - {name: endpoint, scenario: $src/sim/loop/scenarios/impulse_endpoint.yaml}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 8]}
  - {key: arm.initial_q2_deg, values: [60, 120]}
EOF
"$tool" campaign "$dir/c.yaml" --out "$dir/camp" --jobs 2 --quiet >/dev/null 2>"$dir/camp.err" ||
  { cat "$dir/camp.err"; fail "campaign"; }
self_contained "$dir/camp/report.html"
grep -q 'data:image/png;base64,' "$dir/camp/report.html" || fail "the heatmaps are not embedded"
# the run with the largest max_error_mm, from campaign.csv: the first row once sorted descending
top="$("$python" - "$dir/camp/campaign.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(max(rows, key=lambda r: float(r["max_error_mm"]))["id"])
EOF
)"
bottom="$("$python" -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(min(r, key=lambda x: float(x['max_error_mm']))['id'])" "$dir/camp/campaign.csv")"
[ "$top" != "$bottom" ] || fail "the campaign's runs do not differ in max_error_mm"
for order in "-max_error_mm $top" "max_error_mm $bottom"; do
  set -- $order
  open_page "$dir/camp/report.html#sort=$1" >"$dir/camp.dom"
  [ ! -s "$dir/console" ] || { cat "$dir/console"; fail "console messages in the campaign's report (#sort=$1)"; }
  first="$("$python" -c "import re,sys; s=open(sys.argv[1]).read(); s=s[s.index('id=\"runs\"'):]; print(re.search(r'<tbody>\s*<tr><td>([^<]*)', s).group(1))" "$dir/camp.dom")"
  [ "$first" = "$2" ] || fail "#sort=$1 puts $first first, not $2"
done
screenshot "$dir/camp/report.html" "$dir/camp.png" || fail "the campaign report's screenshot is blank"
echo "run and campaign reports: self-contained, no console message, animation decoded, sorted, not blank"
