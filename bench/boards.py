#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The paper's cases on every shipped board, side by side (issue 15's measurement).

Each board's image (build/firmware[-BOARD]/flight.elf, made from the one firmware source
with that board's generated header) is gated on a suite with --board; the table shows
each case's verdict per board and the Fig. 7 metrics of the headline. Then the headline's
wall time, each board's run interleaved with the others on this machine (medians).

  bench/boards.py [--build build] [--suite cases/paper] [--repeats 5] [--out out/boards]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

BOARDS = ["paper-rig", "stm32f072b-disco", "relocated"]
FIG7 = ["rise_time_s", "overshoot_pct", "settling_time_s", "steady_state_error_rad", "iae_rad_s", "peak_command",
        "deadline.worst_latency_us", "deadline.missed_periods"]


def image(build, board):
    return os.path.join(build, "firmware" if board == "paper-rig" else "firmware-" + board, "flight.elf")


def metric(m, dotted):
    for k in dotted.split("."):
        m = m.get(k) if isinstance(m, dict) else None
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--suite", default="cases/paper")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="out/boards")
    a = ap.parse_args()
    hil = os.path.join(a.build, "bin", "hil")
    verdicts, fig7 = {}, {}
    for board in BOARDS:
        out = os.path.join(a.out, board)
        print(f"gating {image(a.build, board)} on {a.suite} --board {board} ...", file=sys.stderr)
        subprocess.run([hil, "gate", image(a.build, board), "--suite", a.suite, "--board", board, "--out", out, "--jobs", "2"],
                       stdout=subprocess.DEVNULL, check=False)
        with open(os.path.join(out, "suite.json")) as f:
            for c in json.load(f)["cases"]:
                verdicts.setdefault(c["rel"], {})[board] = c["verdict"]
        with open(os.path.join(out, "paper", "fig7_cnf", "metrics.json") if os.path.isdir(os.path.join(out, "paper"))
                  else os.path.join(out, "fig7_cnf", "metrics.json")) as f:
            fig7[board] = json.load(f)
    print("| case | " + " | ".join(BOARDS) + " |\n|---|" + "---|" * len(BOARDS))
    for rel in sorted(verdicts):
        print(f"| {rel} | " + " | ".join(verdicts[rel].get(b, "-") for b in BOARDS) + " |")
    print("\n| Fig. 7 CNF metric | " + " | ".join(BOARDS) + " |\n|---|" + "---|" * len(BOARDS))
    for k in FIG7:
        print(f"| {k} | " + " | ".join(f"{metric(fig7[b], k):.6g}" if isinstance(metric(fig7[b], k), (int, float)) else "-"
                                        for b in BOARDS) + " |")
    # Headline wall time, the boards interleaved run by run so drift on a shared machine hits all alike.
    walls = {b: [] for b in BOARDS}
    case = os.path.join("cases", "paper", "fig7_cnf.yaml")
    for _ in range(a.repeats):
        for b in BOARDS:
            r = subprocess.run([hil, "run", case, "--board", b, "--image", image(a.build, b), "--out",
                                os.path.join(a.out, "wall", b)], capture_output=True, text=True)
            m = re.search(r"in ([0-9.]+) s wall", r.stdout)  # the bundle holds no wall time: it is not deterministic
            walls[b].append(float(m.group(1)) if m else float("nan"))
    print("\n| headline wall time (median of %d) | " % a.repeats + " | ".join(BOARDS) + " |\n|---|" + "---|" * len(BOARDS))
    base = statistics.median(walls[BOARDS[0]])
    print("| s | " + " | ".join(f"{statistics.median(walls[b]):.3f}" for b in BOARDS) + " |")
    print("| vs paper-rig | " + " | ".join(f"{statistics.median(walls[b]) / base:.3f}x" for b in BOARDS) + " |")


if __name__ == "__main__":
    main()
