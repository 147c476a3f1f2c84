#!/usr/bin/env bash
# examples/detector_plugin built against the installed package, as a user
# outside the project would, then benchmarked beside cog on a recorded dataset
# (its accuracy bounded against the truth and against cog), replayed, run in
# the closed loop and in a campaign. Usage: detector_plugin_install_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build="$1"; src="$2"; python="$3"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
tool="$tmp/prefix/bin/beamguide"
[ -f "$tmp/prefix/include/beamguide/vision/detector_plugin.h" ] || { echo "install: detector_plugin.h missing"; exit 1; }
cmake -S "$src/examples/detector_plugin" -B "$tmp/plugin" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/plugin" -j 2 >/dev/null
plugin="$tmp/plugin/libwcentroid.so"

# bench on a recorded sweep (24 conditions x 20 frames), beside cog
"$tool" record --out "$tmp/ds" --frames 20 --format raw --threads 2 >/dev/null 2>&1
"$tool" bench --dataset "$tmp/ds" --detector-plugin "$plugin" --detectors wcentroid,cog --out "$tmp/bench" \
  --no-plots --quiet --threads 2 > "$tmp/bench.txt"
grep "| c015 |" "$tmp/bench.txt"
# where cog finds every spot (signal >= 3000 e): found too, no false detection,
# RMSE within 1.5 x the CRLB and no worse than 1.2 x cog's in the median
"$python" - "$tmp/bench/bench.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
mine = {r["condition"]: r for r in rows if r["detector"] == "wcentroid"}
cog = {r["condition"]: r for r in rows if r["detector"] == "cog"}
assert len(mine) == 24 and len(cog) == 24, (len(mine), len(cog))
bright = [c for c in mine if float(mine[c]["signal_e"]) >= 3000]
ratio = []
for c in bright:
    r = mine[c]
    assert float(r["detection_rate"]) == 1.0 and int(r["false_detections"]) == 0, r
    assert float(r["rmse_over_crlb"]) < 1.5, (c, r["rmse_over_crlb"])
    ratio.append(float(r["rmse_px"]) / float(cog[c]["rmse_px"]))
med = statistics.median(ratio)
print(f"wcentroid on {len(bright)} bright conditions: max rmse/crlb "
      f"{max(float(mine[c]['rmse_over_crlb']) for c in bright):.3f}, median rmse / cog's {med:.3f}")
assert med < 1.2, med
PY

# replay, the closed loop and a campaign by name
"$tool" replay "$tmp/ds" --detector-plugin "$plugin" --detector wcentroid --out "$tmp/replay" --quiet > "$tmp/replay.txt"
grep "replay: rmse" "$tmp/replay.txt"
"$tool" run "$src/sim/loop/scenarios/impulse_endpoint.yaml" --detector-plugin "$plugin" --set detector.name=wcentroid \
  --out "$tmp/run" --no-plots --quiet > "$tmp/run.txt"
grep -q "camera + wcentroid" "$tmp/run.txt" || { cat "$tmp/run.txt"; exit 1; }
grep "settle time" "$tmp/run.txt"
cat > "$tmp/c.yaml" <<YAML
name: plugin_campaign
scenario: $src/sim/loop/scenarios/impulse_endpoint.yaml
grid:
  - {key: detector.name, values: [wcentroid, cog]}
YAML
"$tool" campaign "$tmp/c.yaml" --detector-plugin "$plugin" --out "$tmp/camp" --jobs 2 --no-plots --quiet > "$tmp/camp.txt"
grep -q "2 runs, 2 ok, 0 failed" "$tmp/camp.txt" || { cat "$tmp/camp.txt"; exit 1; }
echo "install + detector plugin: ok"
