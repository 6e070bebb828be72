#!/bin/bash
# icp_photo.sh: skincompare's ICP on meshes of a real photograph made by
# skinrough, and on skinsynth's ground truth against the chain's estimate.
#  - known rigid motions and similarities of a photo mesh are undone: the
#    transform found equals the inverse of the one applied (worked out in
#    photo_meshes.py from the motion, not by skincompare);
#  - two reconstructions of the same photo (dgp, poisson) that no motion
#    brings together: ICP never reports larger distances than --align none
#    (both runs of skincompare measure with the same distance code, the
#    start figures come from the run without ICP);
#  - truth against estimate: converges, never worse, the scale stays in
#    its bounds;
#  - an iteration limit too small: icp_converged false, a warning, exit 0.
# Usage: icp_photo.sh SKINCOMPARE SKINROUGH SKINSYNTH
set -u
SC=${1:?skincompare}
SR=${2:?skinrough}
SY=${3:?skinsynth}
PHOTO=/usr/share/doc/opencv-doc/examples/data/baboon.jpg
HERE=$(cd "$(dirname "$0")" && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
if [ ! -f "$PHOTO" ]; then
  echo "FAIL: $PHOTO missing (opencv-doc, tools/ci/install-deps.sh)"; exit 1
fi

# check FILE: "name|python expression" lines on stdin, j = FILE's JSON,
# g = $T/given.json (the same pair without ICP) when it exists.
check() {
  python3 "$HERE/jsoncheck.py" --defs '
def pooled(r):
    na, nb = r["a"]["vertices"], r["b"]["vertices"]
    return math.sqrt((r["a_to_b"]["rms"]**2 * na + r["b_to_a"]["rms"]**2 * nb) / (na + nb))
def terr(name):
    e = m["motions"][name]
    return max([abs(j["transform"][i][k] / j["scale"] - e["R"][i][k]) for i in range(3) for k in range(3)] +
               [abs(j["transform"][i][3] - e["t"][i]) / 100 for i in range(3)])
' "$1" g="$T/given.json" m="$T/m/motions.json" || fail=1
}

# Meshes of the photo: dgp and poisson reconstructions, top-left 97 x 97
# vertices of each (heights about 0.6 over an extent of 96: a nearly flat
# surface, the case that used to slide).
for meth in dgp poisson; do
  "$SR" "$PHOTO" -o "$T/$meth" --method "$meth" > "$T/sr.log" 2>&1 \
    || { echo "FAIL: skinrough --method $meth: $(tail -3 "$T/sr.log")"; exit 1; }
done
mkdir -p "$T/m" "$T/p"
python3 "$HERE/photo_meshes.py" "$T/dgp/height.npy" "$T/m" 97 || exit 1
python3 "$HERE/photo_meshes.py" "$T/poisson/height.npy" "$T/p" 97 || exit 1

# Known motions, rigid: the inverse motion within 1e-5 (rotation entries;
# translation 1e-3 of a pixel), distances at float rounding.
for mo in rot2z rot3 tilt; do
  "$SC" "$T/m/$mo.ply" "$T/m/truth.ply" --align icp > "$T/out.json" 2> "$T/err.txt" \
    || { echo "FAIL: $mo: $(cat "$T/err.txt")"; fail=1; continue; }
  check "$T/out.json" <<C
$mo: transform is the inverse motion|terr("$mo") < 1e-5
$mo: distances at rounding|j["hausdorff"] < 1e-4
$mo: converged, rms below its start|j["icp_converged"] and j["icp_rms"] <= j["icp_rms_start"] and j["scale"] == 1
C
done
# Similarities: 1.05 and 0.95, undone with --scale.
for mo in scaled shrunk; do
  "$SC" "$T/m/$mo.ply" "$T/m/truth.ply" --align icp --scale > "$T/out.json" 2> "$T/err.txt" \
    || { echo "FAIL: $mo: $(cat "$T/err.txt")"; fail=1; continue; }
  check "$T/out.json" <<C
$mo: scale is the inverse|abs(j["scale"] - m["motions"]["$mo"]["s"]) < 1e-6
$mo: transform is the inverse motion|terr("$mo") < 1e-5
$mo: distances at rounding|j["hausdorff"] < 1e-4
$mo: scale reported in bounds|j["scale_range"] == [0.5, 2] and not j["scale_at_bound"] and j["icp_converged"]
C
done

# Never worse: dgp against poisson of the same photo.
never_worse() {   # A B label
  "$SC" "$1" "$2" > "$T/given.json" 2> "$T/err.txt" || { echo "FAIL: $3 as given"; fail=1; return; }
  for opt in "" "--scale"; do
    # shellcheck disable=SC2086
    "$SC" "$1" "$2" --align icp $opt > "$T/out.json" 2> "$T/err.txt" \
      || { echo "FAIL: $3 icp $opt: $(cat "$T/err.txt")"; fail=1; continue; }
    check "$T/out.json" <<C
$3 $opt: hausdorff not above as given|j["hausdorff"] <= g["hausdorff"] * (1 + 1e-6)
$3 $opt: pooled rms not above as given|pooled(j) <= pooled(g) * (1 + 1e-6)
$3 $opt: start figures are the as-given ones|abs(j["icp_rms_start"] - pooled(g)) <= 1e-6 * pooled(g) and abs(j["icp_hausdorff_start"] - g["hausdorff"]) <= 1e-6 * g["hausdorff"]
$3 $opt: converged|j["icp_converged"] and j["icp_stop"] in ("tolerance", "exact")
$3 $opt: scale bounded|0.5 <= j["scale"] <= 2 and ("$opt" != "" or j["scale"] == 1)
C
  done
  rm -f "$T/given.json"
}
never_worse "$T/m/truth.ply" "$T/p/truth.ply" "photo dgp vs poisson"

# Synthetic ground truth against the chain's estimate of its image.
"$SY" -o "$T/syn" --size 96x96 > /dev/null 2>&1 || { echo "FAIL: skinsynth"; exit 1; }
"$SR" "$T/syn/sample-0000.png" -o "$T/est" > "$T/sr.log" 2>&1 || { echo "FAIL: skinrough on the synthetic image"; exit 1; }
never_worse "$T/syn/sample-0000.ply" "$T/est/mesh.ply" "truth vs estimate"

# Not converged: one iteration on a 3-degree motion.
"$SC" "$T/m/rot3.ply" "$T/m/truth.ply" --align icp --max-iterations 1 > "$T/out.json" 2> "$T/err.txt"
rc=$?
if [ $rc -eq 0 ] && grep -q "warning: ICP did not converge in 1 iterations" "$T/err.txt"; then
  echo "ok: non-convergence warned, exit 0"
else
  echo "FAIL: --max-iterations 1: exit $rc, stderr '$(cat "$T/err.txt")'"; fail=1
fi
check "$T/out.json" <<'C'
non-convergence in the JSON|j["icp_converged"] is False and j["icp_stop"] == "iteration limit" and j["iterations"] == 1
still not worse|j["icp_rms"] <= j["icp_rms_start"]
C

# Option mistakes: exit 2 with the usage line.
for args in "--align icp --scale --scale-range 1.2,2" "--align icp --scale --scale-range 0.5" \
            "--align icp --scale-range 0.5,2" "--align icp --max-iterations 0" \
            "--align icp --max-iterations x"; do
  # shellcheck disable=SC2086
  "$SC" "$T/m/truth.ply" "$T/p/truth.ply" $args > /dev/null 2> "$T/err.txt"
  rc=$?
  if [ $rc -eq 2 ] && grep -q "usage" "$T/err.txt"; then echo "ok: '$args' refused"; else echo "FAIL: '$args' exit $rc"; fail=1; fi
done
exit $fail
