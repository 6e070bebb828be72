#!/bin/bash
# meshlab_crosscheck.sh: skincompare's one-sided distances against MeshLab's
# Hausdorff Distance filter (vertex sampling, MaxDist beyond the diagonal)
# on two meshes that differ in shape and extent. Agreement within 1% is the
# issue's requirement; here within 1e-4 relative (MeshLab prints 6 digits).
# Skipped (exit 77) when meshlabserver or xvfb-run is not installed
# (Debian: apt-get install meshlab xvfb xauth).
# Usage: meshlab_crosscheck.sh PATH_TO_SKINCOMPARE
set -u
SC=${1:?path to skincompare}
command -v meshlabserver > /dev/null && command -v xvfb-run > /dev/null || {
  echo "meshlabserver or xvfb-run missing: skipped"; exit 77; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
python3 "$(dirname "$0")/make_meshes.py" "$T" 120 || exit 1
"$SC" "$T/noisy.ply" "$T/truth.ply" > "$T/sc.json" || exit 1
( cd "$T" && xvfb-run -a meshlabserver -i noisy.ply truth.ply -s hausdorff.mlx ) \
  > "$T/ml.txt" 2>&1 || { cat "$T/ml.txt"; exit 1; }
python3 - "$T/sc.json" "$T/ml.txt" <<'PY'
import json, re, sys
j = json.load(open(sys.argv[1]))
lines = [l for l in open(sys.argv[2]) if l.startswith('LOG') and 'max' in l and 'RMS' in l]
# MeshLab logs, per filter run, the distances and then the same normalised
# by the diagonal; the first and third such lines are the two directions.
vals = [dict(zip(('min', 'max', 'mean', 'rms'), map(float, re.findall(r'[-0-9.e]+(?=\s|$)', l.split(':', 1)[1])[-4:]))) for l in lines]
if len(vals) < 4:
    print("could not read MeshLab's output"); sys.exit(1)
bad = 0
for name, ml in (('a_to_b', vals[0]), ('b_to_a', vals[2])):
    for k in ('max', 'mean', 'rms'):
        ours = j[name][k]
        rel = abs(ours - ml[k]) / max(abs(ml[k]), 1e-12)
        ok = rel < 1e-4 or abs(ours - ml[k]) < 2e-6
        print("%s %s %s: skincompare %.6f MeshLab %.6f" % ("ok:" if ok else "FAIL:", name, k, ours, ml[k]))
        bad |= not ok
sys.exit(1 if bad else 0)
PY
