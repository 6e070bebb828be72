#!/bin/bash
# image-to-png.sh: one image file (PNG, JPEG, ... anything decodebin reads)
# -> the annotated roughness map as a PNG of the image's size.
#
# usage: image-to-png.sh INPUT OUTPUT.png [roughness-property=value ...]
#   e.g. image-to-png.sh lesion.jpg lesion-rough.png pixel-size=0.02 \
#          roi-x=100 roi-y=80 roi-width=120 roi-height=90
# environment:
#   SR_BUILD_DIR   meson build folder holding gst-plugins/ (default: ../build
#                  next to this script)
#   SR_SFG_PROPS   properties for sfgblend, e.g. "height-scale=0.05"
#   SR_PRE_PROPS   properties for bilateral, e.g. "radius=3"
# The per-frame statistics are printed as the 'roughness' element message.
set -eu
if [ $# -lt 2 ]; then
  sed -n '2,/^set -eu/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
fi
in=$1 out=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
build=${SR_BUILD_DIR:-$here/../build}
[ -r "$in" ] || { echo "image-to-png.sh: cannot read '$in'" >&2; exit 1; }
export GST_PLUGIN_PATH="$build/gst-plugins${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
# shellcheck disable=SC2086
exec gst-launch-1.0 -m filesrc location="$in" ! decodebin ! videoconvert ! \
  skinstretch ! bilateral ${SR_PRE_PROPS:-} ! sobelgrad ! \
  sfgblend ${SR_SFG_PROPS:-} ! roughness "$@" ! videoconvert ! \
  video/x-raw,format=RGB ! pngenc ! filesink location="$out"
