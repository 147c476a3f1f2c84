#!/usr/bin/env bash
# --detector-plugin on the command line: the test plugins of tests/vision/plugins
# in replay, bench and run, and the errors for a missing file, a library that
# is not ours and one built against another version (message and exit code).
# Usage: detector_plugin_cli_test.sh BEAMGUIDE PLUGIN_DIR SOURCE_DIR
set -euo pipefail
tool="$1"; plugins="$2"; src="$3"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
good="$plugins/libtest_good_plugin.so"
fail() { echo "FAIL: $*"; exit 1; }

# expect CODE TEXT CMD...: CMD exits with CODE and its stderr holds TEXT
expect() {
  local code="$1" text="$2"; shift 2
  set +e
  "$@" > "$dir/out.txt" 2> "$dir/err.txt"
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || { cat "$dir/err.txt"; fail "'$*' exited $rc, expected $code"; }
  grep -qF -- "$text" "$dir/err.txt" || { cat "$dir/err.txt"; fail "'$*': no '$text' in stderr"; }
  echo "ok ($rc): $(head -1 "$dir/err.txt")"
}

"$tool" record --out "$dir/ds" --frames 2 --format raw --threads 2 > /dev/null 2>&1

# the plugin's detector by name; the option before the positional source does not swallow it
"$tool" replay --detector-plugin "$good" "$dir/ds" --detector test-peak --out "$dir/replay" --quiet > "$dir/replay.txt" 2>&1
grep -q "found by test-peak" "$dir/replay.txt" || { cat "$dir/replay.txt"; fail "replay"; }
grep -qF "plugin: $(readlink -f "$good")" "$dir/replay/detector.yaml" || fail "detector.yaml names no plugin"
"$tool" bench --dataset "$dir/ds" --detector-plugin "$good" --detectors test-peak,cog --out "$dir/bench" \
  --no-plots --quiet --threads 2 > "$dir/bench.txt"
grep -q "^| test-peak | c000 |" "$dir/bench.txt" || { cat "$dir/bench.txt"; fail "bench row"; }
grep -q '"detector_plugins"' "$dir/bench/bench.json" || fail "bench.json names no plugin"

# errors
expect 3 "beamguide: input error: detector plugin '$dir/libmine.so': no such file" \
  "$tool" replay "$dir/ds" --detector-plugin "$dir/libmine.so" --detector mine
expect 2 "is not a beamguide detector plugin: it does not define beamguide_detector_plugin_v1" \
  "$tool" bench --dataset "$dir/ds" --detector-plugin "$plugins/libtest_not_a_plugin.so" --detectors cog --out "$dir/b2"
# a system library without the entry point (ldconfig may be outside PATH: /sbin)
libm="$( (PATH="$PATH:/sbin:/usr/sbin" ldconfig -p 2>/dev/null || true) | awk '/libm\.so\.6 /{print $NF; exit}')"
[ -n "$libm" ] || fail "no libm.so.6 found by ldconfig"
libm="$(readlink -f "$libm")"  # messages name the canonical path
if [ -n "$libm" ] && [ -f "$libm" ]; then
  expect 2 "detector plugin '$libm' is not a beamguide detector plugin" \
    "$tool" replay "$dir/ds" --detector-plugin "$libm" --detector cog
fi
version="$("$tool" --version | awk '{print $2}')"
expect 2 "was built against beamguide 0.0.9, this is beamguide $version: rebuild it" \
  "$tool" run "$src/sim/loop/scenarios/impulse_endpoint.yaml" --out "$dir/run" \
  --detector-plugin "$plugins/libtest_wrong_version_plugin.so"
expect 2 "detector 'cog' has the name of a built-in detector" \
  "$tool" campaign "$src/sim/campaign/examples/detector_latency.yaml" --out "$dir/camp" \
  --detector-plugin "$plugins/libtest_builtin_name_plugin.so"
expect 3 "cannot be loaded: " "$tool" replay "$dir/ds" --detector-plugin "$src/README.md" --detector cog
# a detector name that nothing registered lists the plugin's beside the built-ins
expect 2 "unknown spot detector 'mine'; known image detectors: moments-binary" \
  "$tool" replay "$dir/ds" --detector-plugin "$good" --detector mine
grep -qF "iso11146, test-peak, test-throws, test-null" "$dir/err.txt" || fail "the unknown-name list"
expect 2 "its factory threw: no licence for this detector" \
  "$tool" replay "$dir/ds" --detector-plugin "$good" --detector test-throws
echo "detector plugins on the command line: ok"
