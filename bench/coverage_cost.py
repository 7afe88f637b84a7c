#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The cost of `hil run --coverage` against a plain run (issue 19), interleaved.

usage: bench/coverage_cost.py [--hil build/bin/hil] [--case cases/paper/fig7_cnf.yaml] [--repeats 5] [--out out/coverage_cost]

Runs the case plain, then with --coverage, then plain again ... (interleaved, so a busy
machine slows both alike) and prints each run's wall time, the medians and their ratio.
The wall time of a run is what `hil run` takes end to end: QEMU's run, the evaluation, and
for --coverage the mapping onto the DWARF, the tracefile and genhtml. QEMU's part alone is
printed too (the "run: ... s wall" line of hil run). Nothing here is asserted by a test.
"""
import argparse
import re
import statistics
import subprocess
import time


def one(hil, case, out, coverage, html):
    cmd = [hil, "run", case, "--out", out] + (["--coverage"] + ([] if html else ["--no-coverage-html"]) if coverage else [])
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if r.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
    m = re.search(r"run: [0-9.]+ s virtual in ([0-9.]+) s wall", r.stdout)
    return wall, float(m.group(1)) if m else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hil", default="build/bin/hil")
    ap.add_argument("--case", default="cases/paper/fig7_cnf.yaml")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="out/coverage_cost")
    ap.add_argument("--no-html", action="store_true", help="--coverage without genhtml's report (as suite and gate run each case)")
    a = ap.parse_args()
    runs = {False: [], True: []}
    for k in range(a.repeats):
        for coverage in (False, True):
            wall, qemu = one(a.hil, a.case, f"{a.out}/{'coverage' if coverage else 'plain'}", coverage, not a.no_html)
            runs[coverage].append((wall, qemu))
            print(f"  {k + 1}/{a.repeats} {'--coverage' if coverage else 'plain     '}  {wall:7.3f} s end to end, {qemu:7.3f} s in QEMU", flush=True)
    med = {c: (statistics.median(w for w, _ in r), statistics.median(q for _, q in r)) for c, r in runs.items()}
    print(f"{a.case}, {a.repeats} interleaved pairs (medians):")
    print(f"  plain       {med[False][0]:7.3f} s end to end, {med[False][1]:7.3f} s in QEMU")
    print(f"  --coverage  {med[True][0]:7.3f} s end to end, {med[True][1]:7.3f} s in QEMU")
    print(f"  cost: x{med[True][0] / med[False][0]:.2f} end to end, x{med[True][1] / med[False][1]:.2f} in QEMU")


main()
