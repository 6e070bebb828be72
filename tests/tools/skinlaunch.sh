#!/bin/bash
# skinlaunch.sh: skinlaunch records one CSV row per roughness message, with
# the same numbers gst-launch-1.0 -m prints for that message, the frame
# timestamps of a 30 fps stream, the ROI columns when a region is set; and
# it fails cleanly (exit 2 for a bad description, 1 for a pipeline error)
# without leaving a statistics file behind.
# Usage: skinlaunch.sh SKINLAUNCH
set -u
SL=${1:?path to skinlaunch}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0 pass=0
check () { if eval "$2"; then pass=$((pass+1)); else echo "FAIL: $1"; fail=$((fail+1)); fi; }

CHAIN="videotestsrc pattern=ball num-buffers=5 ! video/x-raw,width=64,height=48,framerate=30/1 ! skinstretch ! bilateral ! sobelgrad ! sfgblend ! roughness roi-x=10 roi-y=8 roi-width=20 roi-height=10 ! fakesink"
# shellcheck disable=SC2086
"$SL" --quiet --stats "$T/s.csv" $CHAIN
check "exit 0 at EOS" "[ $? -eq 0 ]"
check "header + 5 rows" "[ \$(wc -l < '$T/s.csv') -eq 6 ]"
check "no temporary file left" "[ ! -e '$T/s.csv.tmp' ]"
check "timestamps of 30 fps" "awk -F, 'NR>1 { if (\$4 != int((NR-2)*1000000000/30)) bad=1 } END { exit bad }' '$T/s.csv'"
check "ROI columns" "awk -F, 'NR>1 { if (\$13 != 10 || \$14 != 8 || \$15 != 20 || \$16 != 10 || \$17 == \"\") bad=1 } END { exit bad }' '$T/s.csv'"

# The same pipeline through gst-launch-1.0 -m: its printed means, in order.
# shellcheck disable=SC2086
gst-launch-1.0 -m $CHAIN 2>/dev/null | grep -o ' mean=(double)[^,]*' | sed 's/.*)//' > "$T/gl.txt"
awk -F, 'NR>1 { print $6 }' "$T/s.csv" > "$T/sl.txt"
check "5 means from gst-launch" "[ \$(wc -l < '$T/gl.txt') -eq 5 ]"
check "means equal gst-launch's" "paste -d' ' '$T/gl.txt' '$T/sl.txt' | awk '{ d = \$1 - \$2; if (d < 0) d = -d; if (d > 1e-6 * (\$1 < 0 ? -\$1 : \$1) + 1e-12) bad=1 } END { exit bad }'"

"$SL" --quiet --stats "$T/bad.csv" "videotestsrc ! nosuchelement ! fakesink" 2>"$T/err1"
check "bad description: exit 2" "[ $? -eq 2 ]"
check "bad description: message" "grep -q 'cannot build the pipeline' '$T/err1'"
"$SL" --quiet --stats "$T/bad2.csv" filesrc location="$T/missing.png" ! decodebin ! fakesink 2>"$T/err2"
check "pipeline error: exit 1" "[ $? -eq 1 ]"
check "pipeline error: message names the source" "grep -q 'error from filesrc' '$T/err2'"
check "pipeline error: no statistics file" "[ ! -e '$T/bad2.csv' ] && [ ! -e '$T/bad2.csv.tmp' ]"
"$SL" 2>/dev/null
check "no description: exit 2" "[ $? -eq 2 ]"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
