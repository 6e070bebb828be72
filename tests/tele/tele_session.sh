#!/bin/bash
# Tele-palpation end to end on the loopback: a bedside sends, the station
# palpates (nonzero force in the haptic log); the bedside is killed with
# SIGKILL mid-stream (station alive, warning lines, force exactly zero from
# watchdog + ramp after the last frame on); a second bedside connects
# (palpation again); Ctrl-C on the station exits 0 and leaves a playable MP4.
. "$(dirname "$0")/lib.sh"
port=$(free_port)
video=$work/skin.mp4
make_video "$video" 60
printf 'a passphrase for the loopback test\n' > "$work/pass"
chmod 600 "$work/pass"
export SKINROUGH_TELE_LATENCY_CSV=$work/lat.csv

SKINROUGH_SRT_PASSPHRASE="a passphrase for the loopback test" \
  spawn 300 "$work/station.txt" "$STATION" --headless --haptic sim \
  --log "$work/haptic.csv" --record "$work/rec.mp4" "$port"
station=$spawned
wait_for "$work/station.txt" "listening on port $port" 20 || fail "the station did not listen"

spawn 150 "$work/bedside1.txt" "$BEDSIDE" --file "$video" \
  --passphrase-file "$work/pass" "127.0.0.1:$port"
b1=$spawned
check "the station palpates the first bedside's video" \
  wait_for "$work/station.txt" "receiving 320x240 video; palpating" 30
# on a busy machine the chain's first frame can take seconds: go on once
# 20 frames have reached the haptic sink (one row each in the CSV)
check "frames reach the haptic sink" wait_rows "$work/lat.csv" 21 90
at=$(lines "$work/station.txt")
kill -KILL "$b1"; wait "$b1" 2>/dev/null
check "a warning says the video stopped" \
  wait_after "$work/station.txt" "$at" "warning: no video from the bedside" 5
check "a warning says the link was lost" \
  wait_after "$work/station.txt" "$at" "warning: link to the bedside lost" 10
check "the station is alive after the bedside was killed" alive "$station"
sleep 1

b2_ns=$($PY -c 'import time; print(time.monotonic_ns())')
spawn 150 "$work/bedside2.txt" "$BEDSIDE" --file "$video" \
  --passphrase-file "$work/pass" "127.0.0.1:$port"
b2=$spawned
check "a second bedside is palpated again" \
  wait_after "$work/station.txt" "$at" "video from the bedside again; palpation resumes" 30
n1=$(lines "$work/lat.csv")
check "frames of the second bedside reach the haptic sink" \
  wait_rows "$work/lat.csv" $((n1 + 20)) 90
kill -INT "$station"; wait "$station"; rc=$?
check "Ctrl-C on the station exits 0 (rc $rc)" [ "$rc" -eq 0 ]
kill -INT "$b2"; wait "$b2"; rc=$?
check "Ctrl-C on the bedside exits 0 (rc $rc)" [ "$rc" -eq 0 ]
check "the bedside said it connected with AES" \
  grep -q "connected to the station at 127.0.0.1:$port (SRT latency [0-9]* ms, AES-256)" \
  "$work/bedside2.txt"

# The haptic log against the frames' arrival times in its own time base
# (the latency CSV lists every frame that reached the sink):
# between the last frame of the first bedside + watchdog (0.1 s) + ramp
# (0.02 s) + 30 ms of scheduling slack and 20 ms (or force_t_err, how late
# force_t may be, if more) before the first frame of the second,
# every commanded force is exactly zero; before and after, some is not.
$PY - "$work/haptic.csv" "$work/lat.csv" "$b2_ns" <<'PYEOF' || fail "haptic log against the frames"
import csv, sys
rows = [list(map(float, r)) for r in list(csv.reader(open(sys.argv[1])))[1:]]
lat = list(csv.DictReader(open(sys.argv[2])))
b2_ns = int(sys.argv[3])  # CLOCK_MONOTONIC when the second bedside started
first = [float(r["force_t"]) for r in lat if int(r["force_ns"]) < b2_ns]
second = [float(r["force_t"]) for r in lat if int(r["force_ns"]) >= b2_ns]
bad = 0
def check(ok, text):
    global bad
    print(("ok: " if ok else "FAIL: ") + text)
    bad += not ok
check(first and second and second[0] - first[-1] > 1.0,
      "frames from both bedsides reached the haptic sink, apart by more than 1 s")
if first and second:
    t1, t2 = first[-1], second[0]
    before = [r for r in rows if r[0] < t1]
    err = max(float(r["force_t_err"]) for r in lat)
    quiet = [r for r in rows if t1 + 0.15 < r[0] < t2 - max(0.02, err)]
    after = [r for r in rows if r[0] > t2]
    nz = lambda rs: sum(1 for r in rs if r[4] or r[5] or r[6])
    check(nz(before) > 0, "force while the first bedside sends (%d nonzero ticks of %d)"
          % (nz(before), len(before)))
    check(len(quiet) > 500 and nz(quiet) == 0,
          "force exactly zero from %.3f s (last frame %.3f s + 150 ms) to the next frame at %.3f s"
          " - %.0f ms (%d ticks, %d nonzero)" % (t1 + 0.15, t1, t2, 1e3 * max(0.02, err), len(quiet),
                                             nz(quiet)))
    check(nz(after) > 0, "force again with the second bedside (%d nonzero ticks of %d)"
          % (nz(after), len(after)))
peak = max((r[4] ** 2 + r[5] ** 2 + r[6] ** 2) ** 0.5 for r in rows)
check(peak <= 3.3 + 1e-9, "force within max-force 3.3 N (peak %.3f N)" % peak)
stamped = [r for r in lat if int(r["capture_ns"]) >= 0]
order = all(int(r["capture_ns"]) < int(r["arrive_ns"]) < int(r["force_ns"]) for r in stamped)
check(order and len(stamped) >= 40, "%d of %d frames at the haptic sink stamped at capture, "
      "arrival and sink, in order" % (len(stamped), len(lat)))
sys.exit(1 if bad else 0)
PYEOF

# The recording: its index was written (Ctrl-C finished it), it decodes.
$PY - "$work/rec.mp4" <<'PYEOF' || fail "the recording is not a playable MP4"
import sys, gi
gi.require_version("Gst", "1.0"); gi.require_version("GstPbutils", "1.0")
from gi.repository import Gst, GstPbutils
Gst.init(None)
info = GstPbutils.Discoverer.new(10 * Gst.SECOND).discover_uri(Gst.filename_to_uri(sys.argv[1]))
v = info.get_video_streams()
dur = info.get_duration() / 1e9
p = Gst.parse_launch("filesrc location=%s ! qtdemux ! h264parse ! avdec_h264 ! fakesink name=s"
                     % sys.argv[1])
n = [0]
p.get_by_name("s").get_static_pad("sink").add_probe(Gst.PadProbeType.BUFFER,
    lambda pad, i: (n.__setitem__(0, n[0] + 1), Gst.PadProbeReturn.OK)[1])
p.set_state(Gst.State.PLAYING)
msg = p.get_bus().timed_pop_filtered(30 * Gst.SECOND, Gst.MessageType.EOS | Gst.MessageType.ERROR)
p.set_state(Gst.State.NULL)
ok = (len(v) == 1 and v[0].get_width() == 320 and v[0].get_height() == 240 and dur > 5
      and msg is not None and msg.type == Gst.MessageType.EOS and n[0] >= 40)
print("%s: recording %d x %d, %.1f s, %d frames decoded" % ("ok" if ok else "FAIL",
      v[0].get_width() if v else 0, v[0].get_height() if v else 0, dur, n[0]))
sys.exit(0 if ok else 1)
PYEOF
[ "$failures" -eq 0 ] || { echo "--- station"; cat "$work/station.txt"; echo "--- bedsides"; cat "$work/bedside1.txt" "$work/bedside2.txt"; }
finish
