#!/bin/bash
# video-to-mp4.sh: a video file -> annotated roughness video, H.264 in MP4.
#
# usage: video-to-mp4.sh INPUT OUTPUT.mp4 [roughness-property=value ...]
#   e.g. video-to-mp4.sh scan.mkv scan-rough.mp4 pixel-size=0.02 \
#          scale-mode=fixed scale-min=0 scale-max=0.02
# The colour scale defaults to fixed here (scale-mode=fixed) so the
# recording does not flicker; pass scale-mode=auto to override.
# environment:
#   SR_BUILD_DIR   meson build folder holding gst-plugins/ (default: ../build
#                  next to this script)
#   SR_SFG_PROPS   properties for sfgblend, e.g. "height-scale=0.05"
#   SR_PRE_PROPS   properties for bilateral
#   SR_X264_PROPS  x264enc properties (default "speed-preset=veryfast")
# x264 needs an even width and height (4:2:0); the video keeps the input's
# size, so crop or scale odd-sized inputs first.
set -eu
if [ $# -lt 2 ]; then
  sed -n '2,/^set -eu/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
fi
in=$1 out=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
build=${SR_BUILD_DIR:-$here/../build}
[ -r "$in" ] || { echo "video-to-mp4.sh: cannot read '$in'" >&2; exit 1; }
export GST_PLUGIN_PATH="$build/gst-plugins${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
# shellcheck disable=SC2086
exec gst-launch-1.0 -e filesrc location="$in" ! decodebin ! videoconvert ! \
  skinstretch ! bilateral ${SR_PRE_PROPS:-} ! sobelgrad ! \
  sfgblend ${SR_SFG_PROPS:-} ! roughness scale-mode=fixed "$@" ! \
  videoconvert ! x264enc ${SR_X264_PROPS:-speed-preset=veryfast} ! \
  mp4mux ! filesink location="$out"
