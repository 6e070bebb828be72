#!/bin/bash
# The pipelines/ scripts end to end, no camera needed: image-to-png.sh writes
# a PNG of the image's size; video-to-mp4.sh writes an MP4 that decodes back
# (qtdemux ! h264parse ! avdec_h264) with the input's frame count;
# camera-live.sh runs with videotestsrc and fakesink. Skips (77) while an
# element of the chain is not built.
set -eu
root=${SR_SOURCE_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
export SR_BUILD_DIR=${SR_BUILD_ROOT:-$root/build}
export GST_PLUGIN_PATH="$SR_BUILD_DIR/gst-plugins"
# $tmp, check
. "$(dirname "$0")/../lib.sh"

for e in skinstretch bilateral sobelgrad sfgblend roughness x264enc mp4mux \
    qtdemux h264parse avdec_h264 pngenc pngdec; do
  # tools/ci/install-deps.sh installs all of these: a missing one is a failure.
  gst-inspect-1.0 "$e" > /dev/null 2>&1 || { echo "FAILED: element $e not found"; exit 1; }
done
for s in image-to-png.sh video-to-mp4.sh camera-live.sh; do
  check "$s executable" test -x "$root/pipelines/$s"
  check "$s has a usage comment" grep -q '^# usage: ' "$root/pipelines/$s"
done
check "usage on missing arguments" \
  bash -c "! '$root/pipelines/image-to-png.sh' 2> '$tmp/usage.txt' && grep -q usage '$tmp/usage.txt'"

# --- one image -> PNG
gst-launch-1.0 -q videotestsrc pattern=ball num-buffers=1 ! \
  video/x-raw,width=200,height=150 ! videoconvert ! pngenc ! \
  filesink location="$tmp/in.png"
check "image-to-png.sh runs" bash -c "'$root/pipelines/image-to-png.sh' \
  '$tmp/in.png' '$tmp/out.png' roi-x=20 roi-y=30 roi-width=50 roi-height=40 \
  > '$tmp/png.log'"
check "PNG written" test -s "$tmp/out.png"
gst-launch-1.0 -q filesrc location="$tmp/out.png" ! pngdec ! videoconvert ! \
  video/x-raw,format=GRAY8 ! capsfilter caps=video/x-raw,width=200,height=150 ! \
  filesink location="$tmp/png.raw" || true
check "PNG is 200x150" test "$(stat -c %s "$tmp/png.raw" 2>/dev/null || echo 0)" -eq $((200 * 150))
check "statistics message printed" grep -q 'roughness, timestamp=' "$tmp/png.log"
check "ROI in the message" grep -q 'roi-mean=' "$tmp/png.log"

# --- video file -> MP4, decoded back frame by frame
n=12
gst-launch-1.0 -q -e videotestsrc pattern=smpte num-buffers=$n ! \
  video/x-raw,width=160,height=120,framerate=10/1 ! videoconvert ! \
  x264enc speed-preset=ultrafast ! mp4mux ! filesink location="$tmp/in.mp4"
check "video-to-mp4.sh runs" "$root/pipelines/video-to-mp4.sh" "$tmp/in.mp4" \
  "$tmp/out.mp4" scale-max=0.1
check "MP4 written" test -s "$tmp/out.mp4"
gst-launch-1.0 -q filesrc location="$tmp/out.mp4" ! qtdemux ! h264parse ! \
  avdec_h264 ! videoconvert ! video/x-raw,format=GRAY8,width=160,height=120 ! \
  filesink location="$tmp/back.raw"
frames=$(( $(stat -c %s "$tmp/back.raw") / (160 * 120) ))
check "MP4 decodes back to $n frames (got $frames)" test "$frames" -eq $n

# --- camera script without a camera
check "camera-live.sh with videotestsrc and fakesink" env \
  SR_CAMERA_SOURCE="videotestsrc num-buffers=5" \
  SR_CAMERA_CAPS="video/x-raw,width=96,height=64" SR_CAMERA_SINK=fakesink \
  "$root/pipelines/camera-live.sh" alpha=0.5

# --- the annotated stream through a tee to an encoder and to hapticsink,
# which reads the surface from the SrSurfaceMeta
if gst-inspect-1.0 hapticsink > /dev/null 2>&1; then
  check "tee: annotated video to x264enc and hapticsink" gst-launch-1.0 -q \
    videotestsrc num-buffers=6 ! video/x-raw,width=96,height=64 ! \
    videoconvert ! skinstretch ! bilateral ! sobelgrad ! sfgblend ! \
    roughness ! tee name=t t. ! queue ! videoconvert ! x264enc ! \
    fakesink t. ! queue ! hapticsink device=sim log-file="$tmp/haptic.csv"
  check "hapticsink logged" test -s "$tmp/haptic.csv"
fi

echo "pipeline_rough: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
