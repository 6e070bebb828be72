#!/bin/sh
# The main job: installs what is missing, builds skinrough, and runs the
# whole method on synthetic skin that the project makes itself (no camera):
#   1. skinsynth draws a skin image with lesions and its ground truth;
#   2. skinrough turns that image into every stage's fields, a mesh, the
#      annotated roughness map and statistics, over the whole image and over
#      the first lesion;
#   3. a live-style pipeline (skintestsrc with hand-held motion) runs the
#      chain at 640x480, 30 fps, records the annotated roughness video as
#      MP4, the statistics of every frame as CSV, and palpates the surface
#      with the simulated haptic device, logging every servo tick.
# Usage: tools/main-job.sh [OUTPUT_DIR]      (default: out)
set -eu
cd "$(dirname "$0")/.."
OUT=${1:-out}
BUILD=${BUILD:-build}
FRAMES=${FRAMES:-150}

sh tools/ci/install-deps.sh
if [ -f "$BUILD/build.ninja" ]; then
  meson setup --reconfigure "$BUILD" >/dev/null
else
  meson setup "$BUILD" >/dev/null
fi
ninja -C "$BUILD"

mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
T="$BUILD/tools"

echo "== 1/3 synthetic skin image with ground truth"
"$T/skinsynth" -o "$OUT/input" --count 1 --seed 7 --size 640x480 --scene mixed

# The first lesion's rectangle, for the region of interest.
ROI=$(python3 -c 'import json,sys; l=json.load(open(sys.argv[1]))["lesions"][0]["roi"]; print(",".join(str(int(v)) for v in l))' \
  "$OUT/input/sample-0000.json")

echo "== 2/3 skinrough on the image (region of interest $ROI)"
"$T/skinrough" "$OUT/input/sample-0000.png" -o "$OUT/image" --roi "$ROI" --no-progress

echo "== 3/3 live chain: $FRAMES frames at 640x480, annotated video, per-frame stats, haptic palpation"
mkdir -p "$OUT/video"
"$T/skinlaunch" --stats "$OUT/video/stats.csv" \
  --haptic-stats "$OUT/video/haptic-stats.csv" \
  skintestsrc scene=mixed motion=handheld seed=7 num-buffers="$FRAMES" is-live=true \
  ! video/x-raw,format=RGB,width=640,height=480,framerate=30/1 \
  ! skinstretch ! queue ! bilateral ! queue ! sobelgrad ! queue \
  ! sfgblend ! queue ! roughness scale-mode=fixed ! tee name=t \
  t. ! queue ! videoconvert ! x264enc speed-preset=veryfast tune=zerolatency \
  ! mp4mux ! filesink location="$OUT/video/roughness.mp4" \
  t. ! queue leaky=downstream max-size-buffers=2 \
  ! hapticsink device=sim log-file="$OUT/video/haptic.csv"

echo
echo "Results:"
echo "  ground truth (image, height, mesh, roughness): $OUT/input/"
echo "  stage fields (.npy), mesh:                      $OUT/image/mesh.ply"
echo "  annotated roughness map:                        $OUT/image/roughness.png"
echo "  statistics of the image (whole and ROI):        $OUT/image/stats.json"
echo "  annotated roughness video:                      $OUT/video/roughness.mp4"
echo "  statistics of every frame:                      $OUT/video/stats.csv ($(($(wc -l < "$OUT/video/stats.csv") - 1)) frames)"
echo "  haptic sim log (one row per servo tick):        $OUT/video/haptic.csv ($(($(wc -l < "$OUT/video/haptic.csv") - 1)) ticks)"
echo "  haptic servo figures (about once a second):     $OUT/video/haptic-stats.csv"
