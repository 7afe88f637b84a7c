#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fig. 7 driven through an RC receiver against Fig. 7 driven over the link: runs both cases
and checks that the step-response metrics of the receiver-driven run are within 2 % of the
link-driven run's: each within 2 % of the link's value, or within 0.1 when the link's is 0
(overshoot_pct of a response without overshoot).

usage: rc_within_2pct.py HIL OUT LINK_CASE RC_CASE RC_IMAGE"""
import json
import subprocess
import sys

METRICS = ["rise_time_s", "overshoot_pct", "settling_time_s", "iae_rad_s", "peak_command"]


def run(hil, case, out, image=None):
    cmd = [hil, "run", case, "--out", out] + (["--image", image] if image else [])
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stdout}{p.stderr}")
    with open(out + "/metrics.json") as f:
        return json.load(f)


def main():
    hil, out, link_case, rc_case, rc_image = sys.argv[1:6]
    a = run(hil, link_case, out + "/link")
    b = run(hil, rc_case, out + "/rc", rc_image)
    bad = []
    for k in METRICS:
        x, y = a.get(k), b.get(k)
        if not isinstance(x, (int, float)) or not isinstance(y, (int, float)):
            bad.append(f"{k}: not in both metrics.json ({x}, {y})")
            continue
        tol = 0.02 * abs(x) if x != 0 else 0.1
        ok = abs(y - x) <= tol
        print(f"{k}: link {x:.6g} rc {y:.6g} diff {100 * (y - x) / x if x else y - x:+.3f}{' %' if x else ''} {'ok' if ok else 'FAIL'}")
        if not ok:
            bad.append(k)
    if bad:
        sys.exit("not within 2 %: " + ", ".join(bad))
    print("rc within 2 % of link: PASS")


if __name__ == "__main__":
    main()
