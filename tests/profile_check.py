#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The profile's call paths on tests/firmware/profile_probe.c against what its source says (issue 19).

usage: profile_check.py HIL CASE IMAGE OUT

Runs the case with --profile-function work, then checks, from profile.folded,
profile_worst.folded, coverage.json and the image's console (not the DWARF):
  - every instruction executed is in exactly one call path (the folded counts sum to the total);
  - leaf() through outer_a() and through outer_b() in the ratio 30:10;
  - the worst activation of work() is k = 8: its work;tick path is 8/36 of the run's, rare() is
    not in it, and work() had 8 activations;
  - the call path main;recurse x5;deepest measured _estack - SP bytes deep, SP and _estack as
    the image printed them;
  - the SysTick interrupts are exception frames on top of the interrupted path (the handler is
    always innermost), every return was paired with its call, and no path shows a frame that
    the source cannot produce (leaf only under outer_a or outer_b, tick only under work).
"""
import json
import os
import re
import subprocess
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def folded(path):
    paths = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            m = re.fullmatch(r"(\S+) (\d+)", line.rstrip("\n"))
            if not m:
                fail(f"{path}:{n}: not a collapsed-stack line: {line!r}")
            frames = tuple(m.group(1).split(";")[1:])  # the first is the image
            paths[frames] = paths.get(frames, 0) + int(m.group(2))
    return paths


def ending(paths, tail):
    return sum(n for p, n in paths.items() if p[-len(tail):] == tail)


def main():
    hil, case, image, out = sys.argv[1:5]
    bundle = os.path.join(out, "profile")
    cmd = [hil, "run", case, "--image", image, "--profile-function", "work", "--no-coverage-html", "--out", bundle]
    run = subprocess.run(cmd, capture_output=True, text=True)
    print(run.stdout + run.stderr)
    if run.returncode != 0:
        fail(f"expected exit 0, got {run.returncode}: {' '.join(cmd)}")
    with open(os.path.join(bundle, "coverage.json")) as f:
        cov = json.load(f)
    with open(os.path.join(bundle, "console.txt")) as f:
        console = f.read()
    total = folded(os.path.join(bundle, "profile.folded"))
    worst = folded(os.path.join(bundle, "profile_worst.folded"))
    checks = []

    def check(what, got, want):
        checks.append((what, got, want))

    check("folded sum = instructions", sum(total.values()), cov["instructions"])
    a, b = ending(total, ("outer_a", "leaf")), ending(total, ("outer_b", "leaf"))
    check("leaf via outer_a : via outer_b", (a * 10 == b * 30) and a > 0, True)
    t_all, t_worst = ending(total, ("work", "tick")), ending(worst, ("work", "tick"))
    check("worst work;tick = 8/36 of all", (t_worst * 36 == t_all * 8) and t_worst > 0, True)
    check("rare in the run", ending(total, ("work", "rare")) > 0, True)
    check("rare in the worst activation", ending(worst, ("work", "rare")), 0)
    check("work activations", cov["focus"]["activations"], 8)
    check("focus function", cov["focus"]["function"], "work")
    m = re.search(r"deepest sp (\d+) estack (\d+)", console)
    if not m:
        fail("the image printed no 'deepest sp N estack M' line: " + console[:200])
    want_depth = int(m.group(2)) - int(m.group(1))
    deep = [p for p in cov["call_paths"] if p["frames"][-7:] == ["main"] + ["recurse"] * 5 + ["deepest"]]
    check("paths main;recurse x5;deepest", len(deep), 1)
    check("its stack_bytes = _estack - SP", deep[0]["stack_bytes"] if deep else None, want_depth)
    check("unmatched returns", cov["unmatched_returns"], 0)
    handler_inner = all(p[-1] == "SysTick_Handler" for p in total if "SysTick_Handler" in p)
    check("SysTick_Handler always innermost", handler_inner, True)
    check("SysTick_Handler paths", sum(1 for p in total if p and p[-1] == "SysTick_Handler") > 3, True)
    allowed = {"leaf": {"outer_a", "outer_b"}, "tick": {"work"}, "rare": {"work"}, "deepest": {"recurse"}, "outer_a": {"main"},
               "outer_b": {"main"}, "work": {"main"}}
    bad = [";".join(p) for p in total for i, f in enumerate(p) if i and f in allowed and p[i - 1] not in allowed[f]]
    check("frames only under their callers", bad[:3], [])
    wrong = [f"{w}: expected {want}, got {got}" for w, got, want in checks if got != want]
    if wrong:
        fail("; ".join(wrong) + f" (bundle {bundle})")
    print("ok: " + "; ".join(f"{w} = {g}" for w, g, _ in checks))


main()
