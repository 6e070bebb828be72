#!/bin/bash
# The issue's example pipeline, by gst-launch-1.0 on a PNG of the test
# photograph: the file must hold 2 x W x H float32 values. Also checks that
# gst-inspect-1.0 finds the three elements with documented properties.
set -eu
photo=${SR_PRE_PHOTO:-/usr/share/doc/opencv-doc/examples/data/baboon.jpg}
# $tmp, check
. "$(dirname "$0")/../lib.sh"

[ -r "$photo" ] || { echo "missing test photograph $photo (install opencv-doc)"; exit 1; }
gst-launch-1.0 -q filesrc location="$photo" ! jpegdec ! videoconvert ! \
  video/x-raw,format=RGB ! pngenc ! filesink location="$tmp/photo.png"

for fmt in RGB GRAY8; do
  gst-launch-1.0 -q filesrc location="$tmp/photo.png" ! pngdec ! videoconvert ! \
    video/x-raw,format=$fmt ! skinstretch ! bilateral ! sobelgrad ! \
    filesink location="$tmp/g-$fmt.raw"
  check "g.raw $fmt holds 2*512*512 float32" \
    test "$(stat -c %s "$tmp/g-$fmt.raw")" -eq $((2 * 512 * 512 * 4))
done

# Odd size by videoscale: 2*385*289 floats.
gst-launch-1.0 -q filesrc location="$tmp/photo.png" ! pngdec ! videoconvert ! \
  videoscale ! video/x-raw,format=RGB,width=385,height=289 ! skinstretch ! \
  bilateral radius=3 sigma-space=1.5 sigma-range=0.1 ! sobelgrad saturation=0.95 ! \
  filesink location="$tmp/g-odd.raw"
check "g.raw 385x289 holds 2*385*289 float32" \
  test "$(stat -c %s "$tmp/g-odd.raw")" -eq $((2 * 385 * 289 * 4))

for e in skinstretch bilateral sobelgrad; do
  check "gst-inspect-1.0 $e" gst-inspect-1.0 "$e" > "$tmp/$e.txt"
done
check "bilateral properties documented" \
  bash -c "grep -A2 '^  radius' '$tmp/bilateral.txt' | grep -q 'Default 5' &&
           grep -A2 '^  sigma-space' '$tmp/bilateral.txt' | grep -q 'pixels' &&
           grep -A3 '^  sigma-range' '$tmp/bilateral.txt' | grep -q 'intensity'"
check "sobelgrad properties documented" \
  bash -c "grep -A3 '^  saturation' '$tmp/sobelgrad.txt' | grep -q 'off' &&
           grep -A3 '^  scale' '$tmp/sobelgrad.txt' | grep -q '0.125'"
check "skinstretch lists its formats" \
  bash -c "grep -q 'YUY2' '$tmp/skinstretch.txt' && grep -q 'GRAY16_LE' '$tmp/skinstretch.txt'"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
