#!/usr/bin/env bash
# `beamguide run` stopped by SIGINT (Ctrl-C) or SIGTERM mid-run: it exits 128 +
# the signal and keeps what ran: the time series and events up to the stop
# (the last event "interrupted"), metrics.json with complete: false, and a
# recording marked complete: false with where it stopped.
# Usage: run_interrupt_test.sh BEAMGUIDE SOURCE_DIR
set -euo pipefail
tool="$1"; src="$2"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT

for sig in INT TERM; do
  out="$dir/run-$sig" rec="$dir/rec-$sig"
  "$tool" run "$src/sim/loop/scenarios/impulse_endpoint.yaml" --set duration_s=600 --out "$out" \
    --record "$rec" --no-plots --quiet > "$dir/out-$sig.txt" 2> "$dir/err-$sig.txt" &
  pid=$!
  # the loop is running once frames are being recorded
  for _ in $(seq 600); do
    [ -f "$rec/frames.csv" ] && [ "$(wc -l < "$rec/frames.csv")" -gt 20 ] && break
    sleep 0.1
  done
  kill -"$sig" "$pid"
  set +e; wait "$pid"; rc=$?; set -e
  want=$((128 + $(kill -l "$sig")))
  [ "$rc" -eq "$want" ] || { cat "$dir/err-$sig.txt"; echo "SIG$sig: exit $rc, not $want"; exit 1; }
  grep -q "interrupted at .* of 600 s; $out holds what ran" "$dir/err-$sig.txt" || { cat "$dir/err-$sig.txt"; exit 1; }
  grep -q '"complete": false' "$out/metrics.json" || { cat "$out/metrics.json"; exit 1; }
  grep -q '"interrupted_at_s"' "$out/metrics.json"
  [ "$(tail -n 1 "$out/events.csv" | cut -d, -f2)" = interrupted ] || { cat "$out/events.csv"; exit 1; }
  [ "$(wc -l < "$out/timeseries.csv")" -gt 20 ] || { echo "SIG$sig: the time series is nearly empty"; exit 1; }
  grep -q "^complete: false" "$rec/manifest.yaml" || { cat "$rec/manifest.yaml"; exit 1; }
  grep -q "interrupted_at_s" "$rec/manifest.yaml" || { cat "$rec/manifest.yaml"; exit 1; }
  # the interrupted recording reads back, every row it holds
  "$tool" replay "$rec" --detector cog --out "$dir/replay-$sig" > /dev/null 2>&1 || { echo "SIG$sig: replay failed"; exit 1; }
  echo "SIG$sig: exit $rc, $(($(wc -l < "$out/timeseries.csv") - 1)) samples and $(($(wc -l < "$rec/frames.csv") - 1)) frames kept: ok"
done
