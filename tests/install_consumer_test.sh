#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and
# runs examples/consumer against it, and imports the installed Python module.
# Usage: install_consumer_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build="$1"; src="$2"; python="$3"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
# the layout a user gets
for f in bin/beamguide include/beamguide/vision/spot_detector.h include/beamguide/common/errors.h \
         lib/cmake/beamguide/beamguideConfig.cmake lib/cmake/beamguide/beamguideConfigVersion.cmake \
         share/beamguide/scripts/plot_run.py share/beamguide/scenarios/impulse_endpoint.yaml \
         share/beamguide/arm_presets/koren1987.yaml share/beamguide/arm_presets/koren1987-rigid.yaml; do
  [ -e "$tmp/prefix/$f" ] || { echo "install: $f missing"; exit 1; }
done
[ ! -e "$tmp/prefix/include/common" ] || { echo "install: a generic include/common"; exit 1; }
cmake -S "$src/examples/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
# ViSP and Bullet must not reach the consumer's compile or link line
if grep -Eqi 'visp|bullet' "$tmp/consumer/CMakeFiles/consumer.dir/flags.make" "$tmp/consumer/CMakeFiles/consumer.dir/link.txt"; then
  echo "install: ViSP or Bullet leaks into a user of beamguide::vision / ::control"; exit 1
fi
cmake --build "$tmp/consumer" -j 2 >/dev/null
"$tmp/consumer/consumer"
# the installed tool finds its share folder, and the installed Python module imports
"$tmp/prefix/bin/beamguide" info | grep -q "share $tmp/prefix/share/beamguide"
"$tmp/prefix/bin/beamguide" paper --help >/dev/null
PYTHONPATH="$tmp/prefix/lib/python3/dist-packages" "$python" -c \
  "import beamguide, sys; img, t = beamguide.render(30.2, 40.7); m = beamguide.detect(img, 'gauss-mle'); print('python:', m['status'], round(m['u_px'] - t['u_px'], 4), round(m['v_px'] - t['v_px'], 4)); sys.exit(0 if m['found'] else 1)"
echo "install + consumer: ok"
