#!/usr/bin/env bash
# Seed corpora of the fuzz targets, from the shipped files (scenarios,
# campaigns), from the committed seeds beside this script (images, detector
# configs) and from two small datasets recorded now with this build's
# `beamguide record` (so the dataset seeds follow the current format).
# Usage: make_seeds.sh BEAMGUIDE_CLI SOURCE_DIR OUT_DIR
set -euo pipefail
cli=$1 src=$2 out=$3
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out"
mkdir -p "$out"
for t in scenario campaign manifest frames_csv raw_frames image detector_config detections; do mkdir -p "$out/$t"; done

cp "$src"/sim/loop/scenarios/*.yaml "$out/scenario/"
cp "$src"/sim/campaign/examples/*.yaml "$out/campaign/"
cp "$here"/seeds/scenario/* "$out/scenario/"
cp "$here"/seeds/campaign/* "$out/campaign/"
cp "$here"/seeds/image/* "$out/image/"
cp "$here"/seeds/detector_config/* "$out/detector_config/"
cp "$here"/seeds/detections/* "$out/detections/"
cp "$here"/seeds/manifest/* "$out/manifest/"

# three 16x12 frames with truth, in each storage
cat > "$out/record.yaml" <<'YAML'
seed: 3
frames_per_condition: 3
range_px: 2
renderer: {camera: {width_px: 16, height_px: 12, field_of_view_x_m: 1.6e-3}, bit_depth: 12}
sweep: {spot_sigma_px: [1.5], signal_e: [3000], background_e_per_px: [5], read_noise_e: [5], blur_px: [0]}
YAML
for storage in raw png; do
  "$cli" record --scenario "$out/record.yaml" --out "$out/template_$storage" --format "$storage" --threads 1 >/dev/null
  cp "$out/template_$storage/manifest.yaml" "$out/manifest/$storage.yaml"
done
cp "$out/template_raw/frames.csv" "$out/frames_csv/raw.csv"
cp "$out/template_png/frames.csv" "$out/frames_csv/png.csv"
cp "$out/template_raw/frames.raw" "$out/raw_frames/frames.raw"
for f in "$out"/template_png/frames/*.png; do
  { printf '\000'; cat "$f"; } > "$out/image/recorded_$(basename "$f")"
done
"$cli" replay "$out/template_png" --detector cog --out "$out/replay" --quiet >/dev/null
cp "$out/replay/detections.csv" "$out/detections/replay.csv"
echo "seeds in $out"
