#!/bin/bash
# tools_badinput.sh: the command-line tools on inputs that are missing,
# unreadable, truncated or garbage (images, PLY, OBJ, NPY). Each must exit
# non-zero with a message naming the file, and leave nothing in the output
# folder that looks like a result (no file at all, not even a temporary).
# Usage: tools_badinput.sh SKINROUGH SKINCOMPARE SKINEVAL_HELPER
set -u
SR=${1:?skinrough}
SC=${2:?skincompare}
EH=${3:?skineval-helper}
T=$(mktemp -d)
chmod 755 "$T"
trap 'rm -rf "$T"' EXIT
fail=0

# A command that runs as an unprivileged user, so chmod 000 means unreadable
# even when the suite runs as root.
as_nobody() {
  if [ "$(id -u)" = 0 ] && command -v setpriv >/dev/null; then
    setpriv --reuid=65534 --regid=65534 --clear-groups "$@"
  else
    "$@"
  fi
}

# expect_fail NAME NEEDLE OUTDIR CMD...: non-zero exit, stderr holds NEEDLE,
# OUTDIR (if not -) holds no file.
expect_fail() {
  local name=$1 needle=$2 out=$3
  shift 3
  local rc=0
  "$@" >"$T/stdout" 2>"$T/stderr" || rc=$?
  if [ $rc -eq 0 ]; then
    echo "FAIL: $name: exit 0"; fail=1; return
  fi
  if [ $rc -ge 128 ]; then
    echo "FAIL: $name: killed by signal $((rc - 128))"; cat "$T/stderr"; fail=1; return
  fi
  if ! grep -qF -- "$needle" "$T/stderr"; then
    echo "FAIL: $name: stderr does not name '$needle':"; cat "$T/stderr"; fail=1; return
  fi
  if [ "$out" != - ] && [ -d "$out" ] && [ -n "$(find "$out" -type f)" ]; then
    echo "FAIL: $name: left files in the output folder:"; find "$out" -type f
    fail=1; return
  fi
  echo "ok: $name (exit $rc: $(head -c 160 "$T/stderr" | tr '\n' ' '))"
}

# ---- images into skinrough -------------------------------------------------
gst-launch-1.0 -q videotestsrc num-buffers=1 pattern=snow ! \
  video/x-raw,width=48,height=32 ! pngenc ! filesink location="$T/good.png" \
  || { echo "FAIL: cannot write a PNG"; exit 1; }
head -c $(( $(stat -c %s "$T/good.png") / 2 )) "$T/good.png" > "$T/trunc.png"
head -c 40 "$T/good.png" > "$T/header_only.png"
python3 -c "import random,sys; r=random.Random(3); sys.stdout.buffer.write(bytes(r.randrange(256) for _ in range(5000)))" > "$T/garbage.png"
: > "$T/empty.png"
cp "$T/good.png" "$T/locked.png"; chmod 000 "$T/locked.png"
mkdir "$T/folder.png"
for f in missing.png trunc.png header_only.png garbage.png empty.png; do
  rm -rf "$T/out"; mkdir "$T/out"; chmod 777 "$T/out"
  expect_fail "skinrough $f" "$f" "$T/out" "$SR" "$T/$f" -o "$T/out" --no-progress
done
rm -rf "$T/out"; mkdir "$T/out"; chmod 777 "$T/out"
expect_fail "skinrough unreadable" "locked.png" "$T/out" \
  as_nobody "$SR" "$T/locked.png" -o "$T/out" --no-progress
# the good image works (so the failures above are about the input)
rm -rf "$T/out"; mkdir "$T/out"
if "$SR" "$T/good.png" -o "$T/out" --no-progress >/dev/null 2>"$T/stderr" &&
   [ -s "$T/out/stats.json" ] && [ -s "$T/out/mesh.ply" ]; then
  echo "ok: skinrough good.png"
else
  echo "FAIL: skinrough good.png"; cat "$T/stderr"; fail=1
fi
# an output folder that cannot be written: an error, nothing half written
mkdir "$T/ro"; chmod 555 "$T/ro"
expect_fail "skinrough read-only output" "ro" "$T/ro" \
  as_nobody "$SR" "$T/good.png" -o "$T/ro" --no-progress

# ---- meshes into skincompare --------------------------------------------
cp "$T/out/mesh.ply" "$T/good.ply"
head -c $(( $(stat -c %s "$T/good.ply") * 2 / 3 )) "$T/good.ply" > "$T/trunc.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n' > "$T/header.ply"
cp "$T/garbage.png" "$T/garbage.ply"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$T/good.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' > "$T/badindex.obj"
printf 'v 0 0 0\nv 1 0' > "$T/trunc.obj"
cp "$T/garbage.png" "$T/garbage.obj"
cp "$T/good.ply" "$T/locked.ply"; chmod 000 "$T/locked.ply"
for f in missing.ply trunc.ply header.ply garbage.ply badindex.obj trunc.obj garbage.obj; do
  expect_fail "skincompare $f" "$f" - "$SC" "$T/$f" "$T/good.ply"
  expect_fail "skincompare (B) $f" "$f" - "$SC" "$T/good.ply" "$T/$f"
done
expect_fail "skincompare unreadable" "locked.ply" - as_nobody "$SC" "$T/locked.ply" "$T/good.ply"

# ---- NPY into skineval-helper -------------------------------------------
python3 - "$T" <<'PY'
import struct, sys
d = sys.argv[1]
def npy(path, shape, data, descr="<f4"):
    h = "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (descr, repr(shape))
    h = h + " " * (63 - (len(h) + 10) % 64) + "\n"
    open(path, "wb").write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h.encode() + data)
good = struct.pack("<16f", *[float(i % 4) for i in range(16)])
npy(d + "/good.npy", (4, 4), good)
npy(d + "/trunc.npy", (4, 4), good[:30])
npy(d + "/dtype.npy", (4, 4), good, "<c16")
npy(d + "/shape.npy", (99999999, 99999999), good)
open(d + "/garbage.npy", "wb").write(open(d + "/garbage.png", "rb").read())
open(d + "/magic.npy", "wb").write(b"\x93NUMPY\x09\x00" + good)
PY
for f in missing.npy trunc.npy dtype.npy shape.npy garbage.npy magic.npy; do
  expect_fail "skineval-helper $f" "$f" - "$EH" heights --est "$T/$f" --truth "$T/good.npy"
done

if [ $fail -ne 0 ]; then
  echo "tools_badinput: FAILED"
  exit 1
fi
echo "tools_badinput: all passed"
