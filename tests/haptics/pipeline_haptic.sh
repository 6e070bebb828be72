#!/bin/sh
# The whole chain from videotestsrc into hapticsink device=sim, default
# properties (sync on, automatic real-time priority): the log has about
# `rate` rows a second, no |F| above max-force, the probe meets the
# surface, the 2 s stream is felt for about 2 s (played in time, not at
# CPU speed), and the rows after EOS have zero force.
set -eu
log="${TMPDIR:-/tmp}/pipeline_haptic-$$.csv"
trap 'rm -f "$log"' EXIT
gst-launch-1.0 -q videotestsrc num-buffers=40 pattern=ball ! \
  video/x-raw,width=160,height=120,framerate=20/1 ! skinstretch ! bilateral ! \
  sobelgrad ! sfgblend ! roughness ! \
  hapticsink device=sim max-force=3.3 log-file="$log"
awk -F, -v max=3.3 '
  NR == 1 { if ($0 != "t,x,y,z,fx,fy,fz") { print "bad header: " $0; bad = 1 }; next }
  { n++; t[n] = $1; f = sqrt($5*$5 + $6*$6 + $7*$7); F[n] = f
    if (f > max + 1e-9) { print "row " n ": |F| = " f " > " max; bad = 1 }
    if (f > 0.05) { contact++; if (!c0) c0 = $1; c1 = $1 } }
  END {
    if (n < 100) { print "only " n " rows"; exit 1 }
    rate = (n - 1) / (t[n] - t[1])
    printf "%d rows over %.2f s: %.0f rows/s, %d in contact\n", n, t[n] - t[1], rate, contact
    if (rate < 700 || rate > 1010) { print "rate " rate " is not about 1000"; bad = 1 }
    if (contact < 100) { print "the probe hardly met the surface"; bad = 1 }
    # 40 frames at 20 fps: 2 s of stream; the probe meets the first frame
    # after its 0.125 s approach
    printf "in contact from %.3f s to %.3f s\n", c0, c1
    if (c1 - c0 < 1.7 || c1 - c0 > 2.3) { print "the 2 s stream was felt for " c1 - c0 " s"; bad = 1 }
    for (i = n - 2; i <= n; i++) if (F[i] != 0) { print "row " i " after EOS: |F| = " F[i]; bad = 1 }
    exit bad }' "$log"
