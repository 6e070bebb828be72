#!/bin/bash
# The tele-palpation figures of docs/tele.md, on the loopback only (not a
# test: run by hand, takes a few minutes). For each condition a station and
# a bedside run for SECONDS; the station's session line gives the
# capture-to-force latency (median, p95), the bitrate and SRT's lost and
# dropped packets. Loss and delay go through tests/tele/lossy_relay.py on
# 127.0.0.1 (this machine's kernel has no netem; where it has, the same
# figures come from `unshare -n` + `tc qdisc add dev lo root netem`, see
# docs/tele.md).
#   usage: measure.sh [SECONDS] [WxH]     (defaults 20, 640x480)
#   environment: SR_SOURCE_ROOT, SR_BUILD_ROOT (default: this checkout, build/),
#   SR_TELE_VIDEO (a video to send instead of making one from skintestsrc)
here=$(cd "$(dirname "$0")" && pwd)
export SR_SOURCE_ROOT=${SR_SOURCE_ROOT:-$here/../..}
export SR_BUILD_ROOT=${SR_BUILD_ROOT:-$SR_SOURCE_ROOT/build}
. "$here/lib.sh"
secs=${1:-20}
size=${2:-640x480}
export SKINROUGH_TELE_FPS=30
export SKINROUGH_SRT_PASSPHRASE="measurement passphrase"
w=${size%x*} h=${size#*x}
video=${SR_TELE_VIDEO:-$work/skin.mp4}
[ -n "${SR_TELE_VIDEO:-}" ] || gst-launch-1.0 -q skintestsrc num-buffers=300 motion=handheld seed=3 ! \
  video/x-raw,width=$w,height=$h,framerate=30/1 ! videoconvert ! \
  x264enc speed-preset=ultrafast key-int-max=30 ! mp4mux ! \
  filesink location="$work/skin.mp4" || exit 1

run() { # run LABEL SRT_LATENCY LOSS DELAY_MS BITRATE
  local label=$1 lat=$2 loss=$3 delay=$4 rate=$5 sport bport
  sport=$(free_port)
  export SKINROUGH_SRT_LATENCY=$lat
  export SKINROUGH_TELE_LATENCY_CSV=$work/lat.csv
  spawn $((secs + 30)) "$work/st.txt" "$STATION" --headless "$sport"
  local st=$spawned
  wait_for "$work/st.txt" "listening on port" 20
  bport=$sport
  if [ "$loss" != 0 ] || [ "$delay" != 0 ]; then
    bport=$(free_port)
    spawn $((secs + 30)) "$work/relay.txt" $PY "$here/lossy_relay.py" "$bport" "$sport" \
      "$loss" "$delay" $((secs + 8))
  fi
  spawn $((secs + 30)) "$work/bs.txt" "$BEDSIDE" --file "$video" --bitrate "$rate" \
    "127.0.0.1:$bport"
  local bs=$spawned
  wait_for "$work/st.txt" "palpating" 20
  sleep 2
  sleep "$secs"
  kill -INT "$bs"; wait "$bs"
  kill -INT "$st"; wait "$st"
  printf '%-36s %s; %s\n' "$label" "$($PY - "$work/lat.csv" <<'PYEOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
if not rows:
    print("no frame reached the haptic sink"); sys.exit()
t0 = int(rows[0]["force_ns"]) + 3e9      # the first 3 s (start-up) left out
t1 = int(rows[-1]["force_ns"])
late = [r for r in rows if int(r["force_ns"]) >= t0]
lat = sorted((int(r["force_ns"]) - int(r["capture_ns"])) / 1e6 for r in late
             if int(r["capture_ns"]) >= 0)
q = lambda p: lat[min(len(lat) - 1, int(round(p * (len(lat) - 1))))]
span = max(1e-9, (t1 - t0) / 1e9)
print("capture to force %.0f ms median, %.0f ms p95, %.0f ms max; %.1f frames/s palpated"
      % (q(0.5), q(0.95), lat[-1], len(late) / span))
PYEOF
)" "$(grep 'session:' "$work/st.txt" | sed 's/.*frames, \([0-9]* kbit\/s\) received.*SRT packets \(.*\)/\1, SRT \2/')"
}
echo "size $size, 30 fps, $secs s a condition; $(date -u +%F)"
run "loopback, SRT latency 120 ms" 120 0 0 2000
run "loopback, SRT latency 40 ms" 40 0 0 2000
run "loopback, 120 ms, 1000 kbit/s" 120 0 0 1000
for lat in 40 120 300; do
  for loss in 0.02 0.10; do
    run "20 ms each way, loss $loss, lat $lat" $lat $loss 20 2000
  done
done
