# shellcheck shell=bash disable=SC2034
# Shared by the tele-palpation script tests (sourced, bash). Everything runs
# on 127.0.0.1, on a free port of its own, and every process it starts is
# bounded by a timeout and killed by its PID on exit.
set -u
src=${SR_SOURCE_ROOT:?SR_SOURCE_ROOT is not set (run through meson test)}
build=${SR_BUILD_ROOT:?SR_BUILD_ROOT is not set (run through meson test)}
export SR_BUILD_DIR=$build
export GST_PLUGIN_PATH="$build/gst-plugins"
export SKINROUGH_TELE_REPORT=0
# a smaller frame rate keeps the chain light on a shared machine
export SKINROUGH_TELE_FPS=${SKINROUGH_TELE_FPS:-15}
PY=${SR_PYTHON:-/usr/bin/python3}
BEDSIDE="$src/pipelines/tele-bedside.sh"
STATION="$src/pipelines/tele-station.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/sr-tele.XXXXXX")
pids=""
guards=""
failures=0

# spawn SECONDS OUT COMMAND...: runs COMMAND in the background with its
# output in OUT; $spawned is its PID (the program itself: the scripts exec
# python), killed after SECONDS if still running.
spawn() {
  local limit=$1 out=$2; shift 2
  "$@" > "$out" 2>&1 &
  spawned=$!
  pids="$pids $spawned"
  ( sleep "$limit"; kill -KILL "$spawned" 2>/dev/null ) > /dev/null 2>&1 &
  guards="$guards $!"
  disown $! 2>/dev/null || true
}

cleanup() {
  for p in $pids $guards; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
  if [ "$failures" -eq 0 ]; then rm -rf "$work"; else echo "kept $work"; fi
}
trap cleanup EXIT

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }
check() { # check "what" command...
  local what=$1; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}

# A UDP port on 127.0.0.1 that nothing holds now.
free_port() {
  $PY -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# wait_for FILE PATTERN SECONDS: until the extended regex shows up in FILE.
wait_for() {
  local i=0 n=$(( $3 * 10 ))
  while [ $i -lt $n ]; do
    grep -Eq -- "$2" "$1" 2>/dev/null && return 0
    sleep 0.1; i=$((i + 1))
  done
  return 1
}

# wait_after FILE N PATTERN SECONDS: as wait_for, in the lines after line N.
wait_after() {
  local i=0 n=$(( $4 * 10 ))
  while [ $i -lt $n ]; do
    tail -n "+$(( $2 + 1 ))" "$1" 2>/dev/null | grep -Eq -- "$3" && return 0
    sleep 0.1; i=$((i + 1))
  done
  return 1
}
lines() { if [ -f "$1" ]; then wc -l < "$1"; else echo 0; fi; }
# wait_rows FILE N SECONDS: until FILE has at least N lines.
wait_rows() {
  local i=0 n=$(( $3 * 10 ))
  while [ $i -lt $n ]; do
    [ "$(lines "$1")" -ge "$2" ] && return 0
    sleep 0.1; i=$((i + 1))
  done
  return 1
}

alive() { kill -0 "$1" 2>/dev/null; }

# The test video: skinrough's synthetic skin (skintestsrc, hand-held
# motion), 320x240, encoded to MP4 with x264.
make_video() {
  gst-launch-1.0 -q skintestsrc num-buffers=${2:-45} motion=handheld seed=3 ! \
    video/x-raw,width=320,height=240,framerate=15/1 ! videoconvert ! \
    x264enc speed-preset=ultrafast key-int-max=15 ! mp4mux ! \
    filesink location="$1" || { echo "cannot make the test video"; exit 1; }
}

# nonzero_force LOG [T0 [T1]]: number of haptic log rows with t in [T0, T1)
# whose force is not exactly zero.
nonzero_force() {
  awk -F, -v a="${2:-0}" -v b="${3:-1e30}" \
    'NR > 1 && $1 >= a && $1 < b && ($5 != 0 || $6 != 0 || $7 != 0) { n++ }
     END { print n + 0 }' "$1"
}

finish() {
  if [ "$failures" -eq 0 ]; then echo "all checks passed"; exit 0; fi
  echo "$failures check(s) failed"; exit 1
}
