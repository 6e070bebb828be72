#!/bin/sh
# Sets up the meson build folder BUILD_DIR (reconfigures it when it already
# has a build), with the meson options given, then builds it.
# Usage: tools/ci/build.sh BUILD_DIR [MESON_OPTION ...]
# BUILD_DIR is taken from the top of the source tree.
set -eu
cd "$(dirname "$0")/../.."
BUILD=$1
shift
if [ -f "$BUILD/build.ninja" ]; then
  meson setup --reconfigure "$BUILD" "$@" >/dev/null
else
  meson setup "$BUILD" "$@" >/dev/null
fi
ninja -C "$BUILD"
