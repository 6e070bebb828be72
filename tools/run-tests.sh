#!/bin/sh
# Installs what is missing, builds skinrough and runs the whole test suite.
# Ends with the line "N passed, N failed", counted from the test results:
# each Check test case counts once; a test program without Check cases
# counts as one.
# Usage: tools/run-tests.sh [BUILD_DIR]      (default: build)
set -eu
cd "$(dirname "$0")/.."
BUILD=${1:-build}
sh tools/install-deps.sh
if [ -f "$BUILD/build.ninja" ]; then
  meson setup --reconfigure "$BUILD" >/dev/null
else
  meson setup "$BUILD" >/dev/null
fi
ninja -C "$BUILD"
rc=0
meson test -C "$BUILD" --print-errorlogs --num-processes 2 || rc=$?
python3 tools/count-tests.py "$BUILD/meson-logs/testlog.json"
exit $rc
