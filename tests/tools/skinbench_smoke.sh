#!/bin/bash
# skinbench_smoke.sh: the benchmark tools run and say what they measured.
#  - bench-chain at 64x48 (a few frames): the CSV has every row for the size
#    (the pipeline's and the bilateral / sobel baselines' with their ratio),
#    the frame rate and latency are positive and finite, the servo ran near
#    its 1 kHz rate, the peak memory is there; a bad size is refused;
#  - skinbench against stub benchmarks that print known timings: the table
#    pairs each stage with its baseline, the ratio is stage / baseline
#    (worked out by hand below; bench-startup's starts against its
#    bilateral frame), the per-process peak memory column is
#    filled, and the CSV has the documented header; bench-synth's raster
#    render pairs with the reference render of its own light (plain with
#    plain, highlight+noise with highlight+noise).
# Timings themselves are not checked (benchmark figures, not timed tests).
#  - bench-startup at 64x48, two starts: both starts reach a first frame,
#    the rows skinbench reads are there with positive times, and the
#    second start's factor is its median over the bilateral frame's.
# Usage: skinbench_smoke.sh BENCH_CHAIN SKINBENCH BENCH_STARTUP
set -u
CHAIN=${1:?path to bench-chain}
SB=${2:?path to skinbench}
STARTUP=${3:?path to bench-startup}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
bad () { echo "FAIL: $*"; fail=1; }
# refuses_size TOOL OPTION PATTERN: TOOL OPTION 64 fails, its error
# matching PATTERN (it names what a size should look like)
refuses_size () {
  if "$1" "$2" 64 >/dev/null 2>"$T/err"; then
    bad "$(basename "$1") accepted size '64'"
  elif ! grep -q "$3" "$T/err"; then
    bad "$(basename "$1")'s error does not name the size:"; cat "$T/err"
  fi
}

# --- bench-chain, the whole pipeline at a small size ---
if ! "$CHAIN" --sizes 64x48 --frames 4 --warmup 2 --paced 4 --pre 2 --csv \
    >"$T/chain.csv" 2>"$T/chain.err"; then
  bad "bench-chain failed:"; cat "$T/chain.err"
fi
python3 - "$T/chain.csv" <<'EOF' || fail=1
import csv, math, sys
rows = {r["stage"]: r for r in csv.DictReader(open(sys.argv[1]))}
need = ["chain fps", "chain latency (paced)", "chain latency (full load)",
        "servo rate", "servo ticks late >1 period"] + \
       ["in-chain %s %s" % (e, k) for e in
        ("skinstretch", "bilateral", "sobelgrad", "sfgblend", "roughness")
        for k in ("wall", "cpu")]
ok = True
for n in need:
    if n not in rows:
        print("FAIL: bench-chain CSV has no row '%s'" % n); ok = False
if ok:
    f = lambda n, k="median": float(rows[n][k])
    if not (f("chain fps") > 0 and math.isfinite(f("chain fps"))):
        print("FAIL: fps %s" % rows["chain fps"]["median"]); ok = False
    if not (0 < f("chain latency (paced)") <= f("chain latency (paced)", "p95")):
        print("FAIL: latency median/p95 %s/%s" % (
            rows["chain latency (paced)"]["median"],
            rows["chain latency (paced)"]["p95"])); ok = False
    # default rate 1000 Hz; a loaded machine loses some ticks, not half
    if not (500 < f("servo rate") < 1100):
        print("FAIL: servo rate %s" % rows["servo rate"]["median"]); ok = False
    if not (0 <= f("servo ticks late >1 period") <= 100):
        print("FAIL: late fraction"); ok = False
    if not float(rows["chain fps"]["peak_mib"]) > 1:
        print("FAIL: no peak memory"); ok = False
    for st, base in (("pre bilateral (sr_bilateral_f32)",
                      "cv::bilateralFilter (baseline)"),
                     ("pre sobel (sr_sobel_f32 + mark)",
                      "cv::Sobel x+y (baseline)")):
        r, b = rows.get(st), rows.get("pre " + base)
        if not r or not b or r["baseline"] != base:
            print("FAIL: no %s row paired with %s" % (st, base)); ok = False
            continue
        if abs(float(r["ratio"]) - float(r["median"]) / float(b["median"])) \
                > 1e-3 * float(r["ratio"]):
            print("FAIL: %s ratio %s is not %s / %s" % (
                st, r["ratio"], r["median"], b["median"])); ok = False
    if any(r["size"] != "64x48" for r in rows.values()):
        print("FAIL: size column"); ok = False
sys.exit(0 if ok else 1)
EOF
refuses_size "$CHAIN" --sizes "not WxH"

# --- bench-startup: new processes to the chain's first frame ---
if ! "$STARTUP" --size 64x48 --starts 2 >"$T/start.txt" 2>"$T/start.err"; then
  bad "bench-startup failed:"; cat "$T/start.err"
fi
python3 - "$T/start.txt" <<'EOF' || fail=1
import re, sys
txt = open(sys.argv[1]).read()
row = lambda n: re.search(r"^\s*%s\s+median\s+([\d.]+) ms\s+p95\s+([\d.]+) ms"
                          r"(?:\s+x([\d.]+))?" % re.escape(n), txt, re.M)
ok = True
got = {}
for n in ("first start to first frame", "second start to first frame",
          "cv::bilateralFilter frame"):
    m = row(n)
    if not m or not float(m.group(1)) > 0:
        print("FAIL: bench-startup row %r missing or not positive" % n)
        ok = False
    else:
        got[n] = m
if ok:
    sec = float(got["second start to first frame"].group(1))
    cvm = float(got["cv::bilateralFilter frame"].group(1))
    x = float(got["second start to first frame"].group(3))
    if abs(x - sec / cvm) > 0.05 + 0.01 * x:
        print("FAIL: factor x%s is not %g / %g" % (x, sec, cvm)); ok = False
if txt.count("start ") < 2 or "first frame" not in txt:
    print("FAIL: bench-startup output:\n" + txt); ok = False
sys.exit(0 if ok else 1)
EOF
refuses_size "$STARTUP" --size "WxH"

# --- skinbench over stub benchmarks with known timings ---
mkdir "$T/stub"
cat >"$T/stub/bench-pre" <<'EOF'
#!/bin/sh
echo "bench-pre: 640x480 frame"
echo "  bilateral (sr_bilateral_f32)       median   12.000 ms   p95   13.000 ms   (n=8)"
echo "  cv::bilateralFilter (baseline)     median   10.000 ms   p95   11.000 ms   (n=8)"
echo "  sobel (sr_sobel_f32 + mark)        median    0.300 ms   p95    0.400 ms   (n=8)"
echo "  cv::Sobel x+y (baseline)           median    0.600 ms   p95    0.700 ms   (n=8)"
EOF
cat >"$T/stub/bench-sfg" <<'EOF'
#!/bin/sh
echo "$2 (1 vertices), 5 frames, FFTW threads 1"
echo "  dgp full grid (DCT-I)              median     5.00 ms   p95     6.00 ms   x1.00 of dgp"
echo "  CHOLMOD per-frame solve            median    40.00 ms   p95    41.00 ms   x8.00 of dgp"
echo "  full grid beside 1% holes          median     5.00 ms   p95     6.00 ms   x1.00 of dgp"
echo "  masked 1% moving holes (MG-PCG)    median    20.00 ms   p95    21.00 ms   x4.00 of dgp"
echo "  full grid beside 3% holes          median    10.00 ms   p95    11.00 ms   x1.00 of dgp"
echo "  masked 3% moving holes (MG-PCG)    median    30.00 ms   p95    31.00 ms   x3.00 of dgp"
EOF
cat >"$T/stub/bench-rough" <<'EOF'
#!/bin/sh
echo "surface field (K+R+stats)          median    3.00 ms  p95    4.00 ms  (cpu median 3.0 ms)"
echo "baseline double loop (K+R+mean)    median   30.00 ms  p95   31.00 ms  (cpu median 30 ms)"
EOF
cat >"$T/stub/bench-startup" <<'EOF'
#!/bin/sh
echo "bench-startup 1280x720, 3 starts, each a new process"
echo "  first start to first frame      median   1500.0 ms   p95   1500.0 ms   x7.5 of a bilateral frame"
echo "  second start to first frame     median    800.0 ms   p95    900.0 ms   x4.0 of a bilateral frame"
echo "  cv::bilateralFilter frame       median    200.0 ms   p95    210.0 ms   one thread"
EOF
cat >"$T/stub/bench-synth" <<'EOF'
#!/bin/sh
echo "32x24, hand-held, specular 0, noise 0:"
echo "  scene build          1.00 ms"
echo "  raster build         5.00 ms  (cpu, all threads     9.00 ms, once per scene)"
echo "  sample+render                     median    40.00 ms  p95    41.00 ms  (cpu median    40.00 ms)    25.0 fps"
echo "  reference                         median    20.00 ms  p95    21.00 ms  (cpu median    20.00 ms)    50.0 fps"
echo "  raster                            median     2.00 ms  p95     2.50 ms  (cpu median     2.00 ms)   500.0 fps"
echo "32x24, hand-held, specular 0.2, noise 0.01:"
echo "  sample+render, highlight+noise    median    50.00 ms  p95    51.00 ms  (cpu median    50.00 ms)    20.0 fps"
echo "  reference, highlight+noise        median    25.00 ms  p95    26.00 ms  (cpu median    25.00 ms)    40.0 fps"
echo "  raster, highlight+noise           median     5.00 ms  p95     6.00 ms  (cpu median     5.00 ms)   200.0 fps"
echo "  truth (vertices), highlight+noise median    30.00 ms  p95    31.00 ms  (cpu median    30.00 ms)    33.3 fps"
EOF
cat >"$T/stub/bench-chain" <<'EOF'
#!/bin/sh
echo "stage,size,median,p95,unit,baseline,baseline_median,ratio,peak_mib"
echo "chain fps,32x24,40,,fps,,,,12.5"
EOF
chmod +x "$T/stub/"*
if ! python3 "$SB" --tools "$T/stub" --sizes 32x24 --sfg-sizes 32x24 \
    --csv "$T/sb.csv" >"$T/sb.txt" 2>"$T/sb.err"; then
  bad "skinbench over stubs failed:"; cat "$T/sb.err"
fi
python3 - "$T/sb.csv" <<'EOF' || fail=1
import csv, sys
lines = open(sys.argv[1]).read().splitlines()
ok = lines[0] == ("stage,size,median,p95,unit,baseline,baseline_median,"
                  "ratio,peak_mib")
if not ok:
    print("FAIL: CSV header %r" % lines[0])
rows = {r["stage"]: r for r in csv.DictReader(lines)}
# stage, expected baseline prefix, ratio = stage median / baseline median
want = [("bench-pre: bilateral (sr_bilateral_f32)", "cv::bilateralFilter", 1.2),
        ("bench-pre: sobel (sr_sobel_f32 + mark)", "cv::Sobel", 0.5),
        ("bench-sfg: dgp full grid (DCT-I)", "CHOLMOD per-frame", 0.125),
        ("bench-rough: surface field (K+R+stats)", "baseline double loop", 0.1),
        ("bench-sfg: masked 1% moving holes (MG-PCG)", "full grid beside 1%", 4.0),
        ("bench-sfg: masked 3% moving holes (MG-PCG)", "full grid beside 3%", 3.0),
        ("bench-startup: first start to first frame", "cv::bilateralFilter", 7.5),
        ("bench-startup: second start to first frame", "cv::bilateralFilter", 4.0),
        ("bench-synth: raster", "reference", 0.1),
        ("bench-synth: sample+render", "reference", 2.0),
        ("bench-synth: raster [cpu]", "reference [cpu]", 0.1),
        ("bench-synth: raster, highlight+noise", "reference, highlight+noise", 0.2),
        ("bench-synth: sample+render, highlight+noise",
         "reference, highlight+noise", 2.0)]
for st, base, ratio in want:
    r = rows.get(st)
    if not r:
        print("FAIL: no row %s" % st); ok = False; continue
    if not r["baseline"].startswith(base):
        print("FAIL: %s paired with %r" % (st, r["baseline"])); ok = False
    if abs(float(r["ratio"]) - ratio) > 1e-9:
        print("FAIL: %s ratio %s, expected %g" % (st, r["ratio"], ratio))
        ok = False
    if not float(r["peak_mib"]) > 0:
        print("FAIL: %s has no peak memory" % st); ok = False
for st, base in (("bench-synth: raster", "reference"),
                 ("bench-synth: raster, highlight+noise",
                  "reference, highlight+noise")):
    if st in rows and rows[st]["baseline"] != base:
        print("FAIL: %s paired with %r, not %r" % (st, rows[st]["baseline"],
                                                   base)); ok = False
if rows.get("bench-synth: truth (vertices), highlight+noise",
            {}).get("baseline", "x") != "":
    print("FAIL: the ground-truth row has a baseline"); ok = False
if rows.get("bench-pre: cv::Sobel x+y (baseline)", {}).get("ratio", "x") != "":
    print("FAIL: a baseline row has a ratio"); ok = False
c = rows.get("bench-chain: chain fps")
if not c or float(c["median"]) != 40 or c["unit"] != "fps":
    print("FAIL: chain row %r" % c); ok = False
sys.exit(0 if ok else 1)
EOF
exit $fail
