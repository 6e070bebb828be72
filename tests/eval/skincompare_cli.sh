#!/bin/bash
# skincompare_cli.sh: runs the skincompare executable on meshes this script
# writes, and checks its JSON against values worked out by hand.
# Usage: skincompare_cli.sh PATH_TO_SKINCOMPARE
set -u
SC=${1:?path to skincompare}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
HERE=$(cd "$(dirname "$0")" && pwd)
# checks: reads "name|python expression on j (the parsed JSON)" lines and
# evaluates them all in one python run.
checks() {
  python3 "$HERE/jsoncheck.py" "$T/out.json" || fail=1
}

# A: unit square at z = 0, two triangles, quality 1 2 3 4 (mean 2.5,
# population variance 1.25).
cat > "$T/a.ply" <<'P'
ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property float quality
element face 1
property list uchar int vertex_indices
end_header
0 0 0 1
1 0 0 2
1 1 0 3
0 1 0 4
4 0 1 2 3
P
# B: the square [-1, 2]^2 at z = 0.3, a 4 x 4 grid of quads, as OBJ.
{
  for y in -1 0 1 2; do for x in -1 0 1 2; do echo "v $x $y 0.3"; done; done
  for y in 0 1 2; do for x in 0 1 2; do
    a=$((y * 4 + x + 1)); echo "f $a $((a + 1)) $((a + 5)) $((a + 4))"
  done; done
} > "$T/b.obj"

"$SC" "$T/a.ply" "$T/b.obj" > "$T/out.json" 2> "$T/err.txt"
rc=$?
[ $rc -eq 0 ] || { echo "FAIL: exit $rc: $(cat "$T/err.txt")"; exit 1; }
# A's 4 vertices are 0.3 below B; from B: 4 vertices 0.3 away, 8 at
# sqrt(1.09), 4 at sqrt(2.09).
checks <<'C'
a_to_b|all(abs(j['a_to_b'][k] - 0.3) < 1e-6 for k in ('max','mean','rms'))
b_to_a max|abs(j['b_to_a']['max'] - math.sqrt(2.09)) < 1e-6
b_to_a mean|abs(j['b_to_a']['mean'] - (4*0.3 + 8*math.sqrt(1.09) + 4*math.sqrt(2.09))/16) < 1e-6
b_to_a rms|abs(j['b_to_a']['rms'] - math.sqrt((4*0.09 + 8*1.09 + 4*2.09)/16)) < 1e-6
hausdorff|abs(j['hausdorff'] - math.sqrt(2.09)) < 1e-6
roughness of A from quality|abs(j['a_roughness']['mean'] - 2.5) < 1e-6 and abs(j['a_roughness']['variance'] - 1.25) < 1e-6 and j['a_roughness']['source'] == 'quality'
roughness of the plane grid B computed: 0|j['b_roughness']['source'] == 'computed' and abs(j['b_roughness']['mean']) < 1e-9 and abs(j['b_roughness']['variance']) < 1e-12
rerr|abs(j['rerr'] - 2.5) < 1e-6
counts|j['a']['vertices'] == 4 and j['a']['triangles'] == 2 and j['b']['triangles'] == 18
no icp fields|j['align'] == 'none' and 'transform' not in j
C

# An OBJ square split along the other diagonal is not a skinrough grid
# mesh: no roughness, so no rerr.
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 2 3 4 1\n' > "$T/other.obj"
"$SC" "$T/other.obj" "$T/a.ply" > "$T/out.json" 2> "$T/err.txt" || { echo "FAIL: other.obj: $(cat "$T/err.txt")"; fail=1; }
checks <<'C'
non-grid OBJ has no roughness|j['a_roughness']['source'] == 'none' and j['a_roughness']['mean'] is None and j['rerr'] is None
same square: distances 0|j['hausdorff'] < 1e-12
C

# The same bumpy surface twice, the second moved by 4 degrees about z and
# (0.5, -0.3, 0.2); ICP must bring it back onto the first.
python3 - "$T" <<'PY'
import math, struct, sys
d = sys.argv[1]
n = 30
def z(x, y): return 2*math.sin(0.35*x)*math.cos(0.3*y) + 0.003*x*x + 0.4*math.sin(0.8*x + 0.5*y)
pts = [(x, y, z(x, y)) for y in range(n) for x in range(n)]
tris = []
for y in range(n - 1):
    for x in range(n - 1):
        a = y*n + x
        tris += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)]
c, s = math.cos(math.radians(4)), math.sin(math.radians(4))
moved = [(c*x - s*y + 0.5, s*x + c*y - 0.3, zz + 0.2) for x, y, zz in pts]
def write_bin(path, P, q):
    with open(path, 'wb') as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                b"property float x\nproperty float y\nproperty float z\n"
                b"property float quality\nelement face %d\n"
                b"property list uchar int vertex_indices\nend_header\n" % (len(P), len(tris)))
        for p in P: f.write(struct.pack('<4f', p[0], p[1], p[2], q))
        for t in tris: f.write(struct.pack('<B3i', 3, *t))
write_bin(d + '/truth.ply', pts, 0.25)
write_bin(d + '/moved.ply', moved, 0.75)
write_bin(d + '/scaled.ply', [(1.05*x, 1.05*y, 1.05*zz) for x, y, zz in moved], 0.75)
PY
"$SC" "$T/moved.ply" "$T/truth.ply" --align icp > "$T/out.json" 2> "$T/err.txt" || { echo "FAIL: icp run: $(cat "$T/err.txt")"; fail=1; }
# bounding-box diagonal of the truth surface is about 41.4; 1e-3 of it.
# The transform undoes the rotation: its upper-left entries are cos and
# sin of -4 degrees.
checks <<'C'
icp hausdorff|j['hausdorff'] < 1e-3 * 41
icp fields|j['align'] == 'icp' and 1 <= j['iterations'] < 100 and j['icp_converged'] and j['scale'] == 1
icp rotation|abs(j['transform'][0][0] - math.cos(math.radians(4))) < 1e-4 and abs(j['transform'][0][1] - math.sin(math.radians(4))) < 1e-4
rerr|abs(j['rerr'] - 0.5) < 1e-6
C

# The moved copy also scaled by 1.05: --scale recovers 1/1.05.
"$SC" "$T/scaled.ply" "$T/truth.ply" --align icp --scale > "$T/out.json" 2> "$T/err.txt" || { echo "FAIL: icp --scale run: $(cat "$T/err.txt")"; fail=1; }
checks <<'C'
icp --scale hausdorff|j['hausdorff'] < 1e-3 * 41
icp --scale recovers the scale|abs(j['scale'] - 1/1.05) < 1e-5 and j['icp_converged']
C

# Malformed input: a clear message on stderr and exit status 1.
head -c 200 "$T/truth.ply" > "$T/trunc.ply"
python3 -c "import random,sys; r=random.Random(7); sys.stdout.buffer.write(bytes(r.randrange(256) for _ in range(3000)))" > "$T/garbage.ply"
{ printf 'ply\nformat binary_little_endian 1.0\nelement vertex 50\nproperty float x\nproperty float y\nproperty float z\nelement face 40\nproperty list uchar int vertex_indices\nend_header\n'; cat "$T/garbage.ply"; } > "$T/garbage2.ply"
printf 'v 0 0 0\nv 1 0 0\nf 1 2 7\n' > "$T/bad.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n' > "$T/points.obj"
for f in trunc.ply garbage.ply garbage2.ply bad.obj points.obj missing.ply; do
  "$SC" "$T/$f" "$T/truth.ply" > "$T/out.json" 2> "$T/err.txt"
  rc=$?
  if [ $rc -eq 1 ] && grep -q "$f" "$T/err.txt" && [ ! -s "$T/out.json" ]; then
    echo "ok: $f refused: $(cat "$T/err.txt")"
  else
    echo "FAIL: $f gave exit $rc, stderr '$(cat "$T/err.txt")'"; fail=1
  fi
done
# Command-line mistakes: exit status 2.
for args in "$T/a.ply" "--align sideways $T/a.ply $T/b.obj" "--scale $T/a.ply $T/b.obj" "--bogus $T/a.ply $T/b.obj"; do
  # shellcheck disable=SC2086
  "$SC" $args > /dev/null 2> "$T/err.txt"
  rc=$?
  if [ $rc -eq 2 ] && grep -q "usage" "$T/err.txt"; then echo "ok: '$args' refused"; else echo "FAIL: '$args' exit $rc"; fail=1; fi
done
"$SC" --help > "$T/help.txt" && grep -q "SYNOPSIS" "$T/help.txt" && grep -q -- "--align icp" "$T/help.txt" \
  && echo "ok: --help" || { echo "FAIL: --help"; fail=1; }
exit $fail
