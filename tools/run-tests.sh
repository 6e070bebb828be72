#!/bin/sh
# Installs what is missing, builds skinrough and runs the whole test suite,
# then the same suite again under AddressSanitizer and
# UndefinedBehaviorSanitizer, and the core tests under LeakSanitizer
# (tools/ci/sanitize-tests.sh; SR_SANITIZE=0 skips that second pass).
# Ends with the line "N passed, N failed" over every run, counted from the
# test results: each Check test case counts once; a test program without
# Check cases counts as one.
# Usage: tools/run-tests.sh [BUILD_DIR]      (default: build)
set -eu
cd "$(dirname "$0")/.."
BUILD=${1:-build}
ASAN_BUILD=${BUILD}-asan
sh tools/ci/install-deps.sh
sh tools/ci/build.sh "$BUILD"
rc=0
meson test -C "$BUILD" --print-errorlogs --num-processes 2 || rc=$?
logs="$BUILD/meson-logs/testlog.json"
echo "plain build: $(python3 tools/ci/count-tests.py "$logs")"
if [ "${SR_SANITIZE:-1}" != 0 ]; then
  src=0
  rm -f "$ASAN_BUILD/meson-logs/testlog-asan.json" \
    "$ASAN_BUILD/meson-logs/testlog-lsan.json"
  sh tools/ci/sanitize-tests.sh "$ASAN_BUILD" || src=$?
  [ $src -eq 0 ] || rc=$src
  for f in testlog-asan.json testlog-lsan.json; do
    [ -f "$ASAN_BUILD/meson-logs/$f" ] && logs="$logs $ASAN_BUILD/meson-logs/$f"
  done
fi
# shellcheck disable=SC2086
python3 tools/ci/count-tests.py $logs
exit $rc
