#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""hil gate --coverage-criteria on the flight image (issue 19).

usage: coverage_gate.py HIL IMAGE SUITE CRITERIA OUT

The gate must fail (exit 1) on a coverage limit the suite does not meet and list what is
uncovered; gate.md links the merged HTML report; the merged tracefile passes lcov's parser,
and lcov's own merge of the cases' tracefiles (lcov -a) gives the same summary as the gate's;
each case's deepest stack agrees with the firmware's own stack watermark.
"""
import glob
import os
import re
import subprocess
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def summary(info):
    r = subprocess.run(["lcov", "--summary", info, "--rc", "lcov_branch_coverage=1"], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"lcov --summary {info} exited {r.returncode}: {r.stdout}{r.stderr}")
    text = r.stdout + r.stderr
    shares = {}
    for what in ("lines", "functions", "branches"):
        m = re.search(what + r"\.+: [0-9.]+% \((\d+) of (\d+)", text)
        if not m:
            fail(f"lcov --summary {info} printed no {what} share:\n{text}")
        shares[what] = (int(m.group(1)), int(m.group(2)))
    return shares


def lcov_merged(tracefiles, merged):
    """lcov's own merge (lcov -a) of the tracefiles into `merged`, and its hit/found totals."""
    args = ["lcov", "--quiet", "--rc", "lcov_branch_coverage=1", "-o", merged]
    for t in tracefiles:
        args += ["-a", t]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"lcov -a failed: {r.stdout}{r.stderr}")
    return summary(merged)


def main():
    hil, image, suite, criteria, out = sys.argv[1:6]
    cmd = [hil, "gate", image, "--suite", suite, "--coverage-criteria", criteria, "--out", out, "--jobs", "2"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    text = run.stdout + run.stderr
    print(text)
    if run.returncode != 1:
        fail(f"expected exit 1 (a coverage limit not met), got {run.returncode}: {' '.join(cmd)}")
    for want in (r"GATE: NOT RELEASABLE", r"FAIL coverage of the image: functions [0-9.]+ % .*uncovered: .*function \S+ never called",
                 r"PASS coverage of the image: lines"):
        if not re.search(want, text):
            fail(f"gate output does not match /{want}/")
    with open(os.path.join(out, "gate.md")) as f:
        md = f.read()
    for want in ("(coverage_html/index.html)", "Functions no case entered:", "| coverage.functions_pct | FAIL |"):
        if want not in md:
            fail(f"gate.md lacks {want!r}")
    if not os.path.isfile(os.path.join(out, "coverage_html", "index.html")):
        fail("no merged HTML report")
    cases = sorted(glob.glob(os.path.join(out, "**", "coverage.info"), recursive=True))
    cases = [c for c in cases if os.path.dirname(c) != out]
    if len(cases) < 2:
        fail(f"expected a tracefile per case, found {cases}")
    ours, theirs = summary(os.path.join(out, "coverage.info")), lcov_merged(cases, os.path.join(out, "lcov_merged.info"))
    if ours != theirs:
        fail(f"the gate's merge {ours} differs from lcov -a's {theirs}")
    # The deepest stack the plugin measured against the firmware's own painted watermark
    # (stack_watermark.cpp, reported over the link): a second instrument of the same quantity.
    # The firmware scans a slice per call, so its figure may lag (more free), never lead.
    import json
    for c in cases:
        bundle = os.path.dirname(c)
        with open(os.path.join(bundle, "coverage.json")) as f:
            st = json.load(f)["stack"]
        with open(os.path.join(bundle, "metrics.json")) as f:
            fw = json.load(f)["firmware"].get("min_stack_free_bytes")
        measured = st["top"] - st["bottom"] - st["deepest_bytes"]
        if fw is None or not 0 <= fw - measured <= 64:
            fail(f"{bundle}: the plugin measured {measured} stack bytes never touched, the firmware's watermark says {fw}")
        print(f"  {os.path.basename(bundle)}: stack never touched {measured} bytes measured, {fw} by the firmware's watermark")
    print(f"ok: {len(cases)} cases merged; hit/found {ours} as lcov -a merges them")


if __name__ == "__main__":
    main()
