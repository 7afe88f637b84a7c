#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The call-path profile across resets, on the flight firmware (issue 19).

usage: profile_reset_check.py HIL CASE OUT

Runs a fault case whose firmware HardFaults mid-period and resets itself (the case's own
criteria check that), with --profile-function begin_period..end_period, and checks that:
  - the period the reset cut short is abandoned, not judged (focus.abandoned >= 1);
  - the worst judged period executed fewer instructions than one 5 ms period can hold at the
    case's instruction cost (32 ns) (a period cut by a reset, run on to the next end_period after the
    reboot, would count the whole boot: 1.5 million instructions before the fix);
  - every return was paired with its call across the reset (unmatched_returns 0).
"""
import json
import os
import subprocess
import sys


def main():
    hil, case, out = sys.argv[1:4]
    bundle = os.path.join(out, "reset")
    cmd = [hil, "run", case, "--profile-function", "begin_period..end_period", "--no-coverage-html", "--out", bundle]
    run = subprocess.run(cmd, capture_output=True, text=True)
    print(run.stdout + run.stderr)
    if run.returncode != 0:
        print(f"FAIL: expected exit 0, got {run.returncode}: {' '.join(cmd)}")
        sys.exit(1)
    with open(os.path.join(bundle, "coverage.json")) as f:
        cov = json.load(f)
    focus = cov["focus"]
    budget = int(5e-3 / 32e-9)  # the case runs at the default 32 ns an instruction
    checks = [("abandoned activations >= 1", focus["abandoned"] >= 1, True),
              (f"worst judged period < {budget} instructions", focus["worst_instructions"] < budget, True),
              ("unmatched returns", cov["unmatched_returns"], 0)]
    bad = [f"{w}: expected {want}, got {got}" for w, got, want in checks if got != want]
    if bad:
        print("FAIL: " + "; ".join(bad) + f" (focus {focus}, bundle {bundle})")
        sys.exit(1)
    print(f"ok: {focus['activations']} activations, {focus['abandoned']} abandoned, worst {focus['worst_instructions']} instructions")


main()
