"""jsoncheck.py: the checks of the skincompare script tests.

Usage: python3 jsoncheck.py [--defs CODE] FILE [NAME=FILE ...]

Reads "name|python expression" lines on stdin and evaluates each with j =
FILE's JSON, NAME = each other FILE's JSON (None when it does not exist),
json, math, os and what CODE defines; prints "ok: name" or "FAIL: name"
for each, and the JSON of FILE after a failure. Exit status 1 when a check
failed or raised.
"""
import json
import math
import os
import sys


def main(argv):
    env = {"json": json, "math": math, "os": os}
    if len(argv) > 1 and argv[0] == "--defs":
        defs, argv = argv[1], argv[2:]
    else:
        defs = None
    j = json.load(open(argv[0]))
    env["j"] = j
    for a in argv[1:]:
        name, path = a.split("=", 1)
        env[name] = json.load(open(path)) if os.path.exists(path) else None
    if defs:
        exec(defs, env)
    bad = 0
    for line in sys.stdin:
        if not line.strip():
            continue
        name, expr = line.rstrip("\n").split("|", 1)
        ok = False
        try:
            ok = bool(eval(expr, env))
        except Exception as e:
            print("error in", name, e)
        print(("ok: " if ok else "FAIL: ") + name)
        bad |= not ok
    if bad:
        print(json.dumps(j, indent=1))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
