#!/usr/bin/env python3
"""Counts test results from one or more of meson's testlog.json files (one
per run of the suite) and prints the closing line 'N passed, N failed'. A test program that prints Check's summary
('NN%: Checks: C, Failures: F, Errors: E') counts C cases, of which F+E
failed; a program that exits non-zero with every case passing counts one
more failure (a crash after the summary). Any other program counts once."""
import json
import re
import sys

summary = re.compile(r"\d+%: Checks: (\d+), Failures: (\d+), Errors: (\d+)")
passed = failed = skipped = 0
def lines():
    for path in sys.argv[1:]:
        with open(path, encoding="utf-8", errors="replace") as f:
            yield from f


if True:
    for line in lines():
        line = line.strip()
        if not line:
            continue
        t = json.loads(line)
        res = t.get("result", "")
        out = (t.get("stdout") or "") + (t.get("stderr") or "")
        if res == "SKIP":
            skipped += 1
            continue
        cases = summary.findall(out)
        if cases:
            c = sum(int(a) for a, _, _ in cases)
            bad = sum(int(b) + int(e) for _, b, e in cases)
            passed += c - bad
            failed += bad
            if res != "OK" and bad == 0:
                failed += 1
        elif res in ("OK", "EXPECTEDFAIL"):
            passed += 1
        else:
            failed += 1
tail = ", %d skipped" % skipped if skipped else ""
print("%d passed, %d failed%s" % (passed, failed, tail))
