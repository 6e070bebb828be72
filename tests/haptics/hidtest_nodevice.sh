#!/bin/sh
# skinhidtest with no HID device attached: every mode that needs a device
# fails with exit status 1 and a sentence; --encode needs none and prints
# the output report of docs/haptics.md. Argument "no-hidapi": a build
# without hidapi, whose sentences say so.
set -u
tool="$SR_BUILD_ROOT/tools/skinhidtest"
fail=0
check () {  # expected-status pattern command...
  want=$1; pat=$2; shift 2
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" -ne "$want" ]; then echo "FAIL: $* exited $rc, wanted $want: $out"; fail=1; fi
  case "$out" in *"$pat"*) ;; *) echo "FAIL: $* said '$out', wanted '$pat'"; fail=1;; esac
}
if [ "${1:-hidapi}" = no-hidapi ]; then
  # built without hidapi: every mode that needs a device says so
  check 1 "built without hidapi" "$tool" --list
  check 1 "built without hidapi" "$tool"
  check 2 "unknown" "$tool" --bogus
  check 0 "02 01 03 00 00 00 00 00 fa 00 00 00 24 fa ff ff" "$tool" --encode 0.25,-1.5,3.3
  exit $fail
fi
check 1 "no HID devices found" "$tool" --list
check 1 "vendor-id 0x1209 product-id 0x0001" "$tool"
check 1 "vendor-id 0x16c0 product-id 0x0486" "$tool" --vid 0x16c0 --pid 0x0486
check 1 "/dev/hidraw-none" "$tool" --path /dev/hidraw-none
check 2 "unknown" "$tool" --bogus
check 2 "FX,FY,FZ" "$tool" --force 1,2
# 0.25, -1.5, 3.3 N: 250, -1500, 3300 mN little-endian, flags 0x0003
check 0 "02 01 03 00 00 00 00 00 fa 00 00 00 24 fa ff ff" "$tool" --encode 0.25,-1.5,3.3
check 0 "e4 0c 00 00 e4 0c 00 00 00 00" "$tool" --encode 0.25,-1.5,3.3
exit $fail
