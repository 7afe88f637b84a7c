#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Coverage of tests/firmware/coverage_probe.c against counts known from its source (issue 19).

usage: coverage_check.py HIL CASE IMAGE SOURCE OUT

Runs the case with --coverage, then checks coverage.info through lcov's own parser
(`lcov --summary` must accept it and agree with coverage.json's shares) and against the
source: counted() entered 37 times, its body line executed 37 times, never_called() 0 times,
the i % 3 branch 10 one way and 20 the other, the `armed` branch once one way and never the
other. The lines are found by their cov:NAME markers in the source, not through the DWARF.
A second run must give byte-identical coverage files (tracefile, JSON, profile, HTML).
"""
import json
import os
import re
import subprocess
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    hil, case, image, source, out = sys.argv[1:6]
    bundle = os.path.join(out, "probe")
    cmd = [hil, "run", case, "--image", image, "--coverage", "--out", bundle]
    run = subprocess.run(cmd, capture_output=True, text=True)
    print(run.stdout + run.stderr)
    if run.returncode != 1:  # the case's coverage criteria fail by design
        fail(f"expected exit 1, got {run.returncode}: {' '.join(cmd)}")
    marks = {}
    with open(source) as f:
        for n, line in enumerate(f, 1):
            m = re.search(r"cov:(\w+)", line)
            if m:
                marks[m.group(1)] = n
    info = os.path.join(bundle, "coverage.info")
    summary = subprocess.run(["lcov", "--summary", info, "--rc", "lcov_branch_coverage=1"], capture_output=True, text=True)
    print(summary.stdout + summary.stderr)
    if summary.returncode != 0:
        fail(f"lcov --summary {info} exited {summary.returncode}")
    with open(os.path.join(bundle, "coverage.json")) as f:
        cov = json.load(f)
    for what, key in (("lines", "lines"), ("functions", "functions"), ("branches", "branches")):
        m = re.search(what + r"\.+: ([0-9.]+)% \((\d+) of (\d+)", summary.stdout + summary.stderr)
        if not m:
            fail(f"lcov --summary printed no {what} share")
        hit, found = int(m.group(2)), int(m.group(3))
        if (hit, found) != (cov[key]["hit"], cov[key]["found"]):
            fail(f"{what}: lcov reads {hit} of {found}, coverage.json says {cov[key]['hit']} of {cov[key]['found']}")
    # The probe's own file in the tracefile.
    records, current = {}, None
    with open(info) as f:
        for line in f:
            line = line.strip()
            if line.startswith("SF:"):
                current = line[3:]
                records[current] = {"FNDA": {}, "DA": {}, "BRDA": {}}
            elif line.startswith("FNDA:"):
                count, name = line[5:].split(",", 1)
                records[current]["FNDA"][name] = int(count)
            elif line.startswith("DA:"):
                ln, count = line[3:].split(",")[:2]
                records[current]["DA"][int(ln)] = int(count)
            elif line.startswith("BRDA:"):
                ln, block, branch, taken = line[5:].split(",")
                records[current]["BRDA"].setdefault(int(ln), []).append(-1 if taken == "-" else int(taken))
    probe = [r for sf, r in records.items() if sf.endswith("/coverage_probe.c")]
    if len(probe) != 1:
        fail(f"no single SF for coverage_probe.c in {info}: {list(records)}")
    p = probe[0]
    checks = [
        ("FNDA counted", p["FNDA"].get("counted"), 37),
        ("FNDA never_called", p["FNDA"].get("never_called"), 0),
        ("DA counted_body", p["DA"].get(marks["counted_body"]), 37),
        ("DA never_body", p["DA"].get(marks["never_body"]), 0),
        ("BRDA thirds_branch", sorted(p["BRDA"].get(marks["thirds_branch"], [])), [10, 20]),
        ("BRDA armed_branch", sorted(p["BRDA"].get(marks["armed_branch"], [])), [0, 1]),
    ]
    bad = [f"{what}: expected {want}, got {got}" for what, got, want in checks if got != want]
    if bad:
        fail("; ".join(bad) + f" (tracefile {info})")
    for page in ("coverage_html/index.html", "profile.svg", "profile.folded"):
        if not os.path.isfile(os.path.join(bundle, page)):
            fail(f"{page} missing in {bundle}")
    with open(os.path.join(bundle, "report.html")) as f:
        if "coverage_html/index.html" not in f.read():
            fail("report.html does not link coverage_html/index.html")
    # The same image and case give the same coverage files, the HTML report included
    # (genhtml dates its pages from SOURCE_DATE_EPOCH).
    again = os.path.join(out, "again")
    run2 = subprocess.run([hil, "run", case, "--image", image, "--coverage", "--out", again], capture_output=True, text=True)
    if run2.returncode != 1:
        fail(f"second run exited {run2.returncode}")
    compared = 0
    for root, _, files in os.walk(bundle):
        for name in files:
            rel = os.path.relpath(os.path.join(root, name), bundle)
            if not (rel.startswith("coverage") or rel.startswith("profile")):
                continue
            with open(os.path.join(bundle, rel), "rb") as a, open(os.path.join(again, rel), "rb") as b:
                if a.read() != b.read():
                    fail(f"{rel} differs between two runs: {bundle} and {again}")
            compared += 1
    print(f"ok: {compared} coverage files identical in two runs; " + "; ".join(f"{w} = {g}" for w, g, _ in checks))


main()
