#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Coverage merged across gate shards (issue 19), run by ctest.

usage: coverage_shards.py HIL IMAGE SUITE CRITERIA OUT

The suite gated once unsharded and as 2 shards merged by `hil merge`, with --coverage-criteria
and --profile-function begin_period..end_period: the merged coverage.info, coverage.json,
profile.folded/svg and profile_worst.folded/svg byte-identical to the unsharded run's; the
shards leave the criteria to merge (each exits 0 though a limit fails on the whole suite),
and merge judges them as the unsharded gate does (exit 1, the same rows). Checked apart
from the bench's merge: the merged totals equal lcov -a's merge of the cases' tracefiles;
line, function and call-path counts are the sums of the cases' coverage.json, the worst
period is the largest case's. Shard folders are untrusted: a corrupt or missing case
coverage.json, a file name with a newline, or a shard without coverage beside one with it
is refused (exit 2, naming the file).
"""
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from coverage_gate import lcov_merged, summary as lcov_totals  # noqa: E402  (lcov's hit/found totals)

FOCUS = "begin_period..end_period"
COVERAGE_FILES = ("coverage.info", "coverage.json", "profile.folded", "profile.svg", "profile_worst.folded", "profile_worst.svg")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, expect):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != expect:
        fail(f"expected exit {expect}, got {p.returncode}\ncommand: {' '.join(cmd)}\noutput:\n{p.stdout}")
    return p.stdout


def read(path):
    with open(path, "rb") as f:
        return f.read()


def load(path):
    with open(path) as f:
        return json.load(f)


def case_bundles(shards):
    bundles = []
    for d in shards:
        bundles += [os.path.join(d, c["rel"]) for c in load(os.path.join(d, "suite.json"))["cases"]]
    return sorted(bundles, key=os.path.basename)


def check_against_cases(merged_dir, bundles):
    """The merged record against sums and maxima computed here from each case's coverage.json."""
    merged = load(os.path.join(merged_dir, "coverage.json"))
    cases = [load(os.path.join(b, "coverage.json")) for b in bundles]
    lines, entries, paths = {}, {}, {}
    for c in cases:
        for file, rec in c["files"].items():
            for f, line, n in rec["lines"]:
                lines[(f, line)] = lines.get((f, line), 0) + n
        for fn in c["function_list"]:
            entries[(fn["symbol"], fn["file"])] = entries.get((fn["symbol"], fn["file"]), 0) + fn["entries"]
        for p in c["call_paths"]:
            paths[tuple(p["frames"])] = paths.get(tuple(p["frames"]), 0) + p["instructions"]
    got_lines = {(f, line): n for rec in merged["files"].values() for f, line, n in rec["lines"]}
    if got_lines != lines:
        diff = [k for k in set(lines) | set(got_lines) if lines.get(k) != got_lines.get(k)][:5]
        fail(f"merged line counts are not the cases' sums, e.g. {[(k, lines.get(k), got_lines.get(k)) for k in diff]}")
    got_entries = {(fn["symbol"], fn["file"]): fn["entries"] for fn in merged["function_list"]}
    if got_entries != entries:
        fail("merged function entries are not the cases' sums")
    got_paths = {tuple(p["frames"]): p["instructions"] for p in merged["call_paths"]}
    if got_paths != paths:
        diff = [k for k in set(paths) | set(got_paths) if paths.get(k) != got_paths.get(k)][:3]
        fail(f"merged call-path instructions are not the cases' sums, e.g. {[(k, paths.get(k), got_paths.get(k)) for k in diff]}")
    worst = max(c["focus"]["worst_instructions"] for c in cases)
    if merged["focus"]["worst_instructions"] != worst or merged["focus"]["activations"] != sum(c["focus"]["activations"] for c in cases):
        fail(f"merged worst period {merged['focus']} is not the largest of the cases' "
             f"{[c['focus']['worst_instructions'] for c in cases]} (activations summed)")
    if worst <= 0:
        fail("no case profiled a worst period")
    # lcov's own merge of the cases' tracefiles gives the same totals.
    ours = lcov_totals(os.path.join(merged_dir, "coverage.info"))
    theirs = lcov_merged([os.path.join(b, "coverage.info") for b in bundles], os.path.join(merged_dir, "lcov_merged.info"))
    if ours != theirs:
        fail(f"the merged tracefile's totals {ours} differ from lcov -a's {theirs}")
    return ours, worst


def coverage_section(gate_md):
    text = read(gate_md).decode()
    at = text.find("## Firmware coverage")
    if at < 0:
        fail(f"{gate_md} has no coverage section")
    return text[at:]


def refused(hil, out, shards, want):
    text = run([hil, "merge", "--out", out] + shards, 2)
    if not re.search(want, text):
        fail(f"merge refused, but its message does not match /{want}/:\n{text}")


def main():
    hil, image, suite, criteria, out = sys.argv[1:6]
    shutil.rmtree(out, ignore_errors=True)
    gate = [hil, "gate", image, "--suite", suite, "--coverage-criteria", criteria, "--profile-function", FOCUS, "--jobs", "2"]
    whole = os.path.join(out, "whole")
    whole_text = run(gate + ["--out", whole], 1)  # the criteria fail on the whole suite
    shards = []
    for i in (1, 2):
        d = os.path.join(out, f"shard{i}")
        text = run(gate + ["--out", d, "--shard", f"{i}/2"], 0)
        if "judged by hil merge" not in text:
            fail(f"shard {i}/2 did not leave its coverage criteria to merge:\n{text}")
        shards.append(d)
    merged = os.path.join(out, "merged")
    merged_text = run([hil, "merge", "--out", merged] + shards, 1)
    for f in COVERAGE_FILES:
        a, b = read(os.path.join(whole, f)), read(os.path.join(merged, f))
        if a != b:
            fail(f"{f} differs between the unsharded gate and the 2 merged shards ({len(a)} vs {len(b)} bytes)")
    rows = lambda text: sorted(re.findall(r"^  (?:PASS|FAIL) coverage of .*$", text, re.M))
    if not rows(whole_text) or rows(whole_text) != rows(merged_text):
        fail(f"merge judged the coverage criteria otherwise than the unsharded gate:\n{rows(whole_text)}\n{rows(merged_text)}")
    if coverage_section(os.path.join(whole, "gate.md")) != coverage_section(os.path.join(merged, "gate.md")):
        fail("gate.md's coverage section differs between the unsharded gate and the merge")
    g_whole, g_merged = load(os.path.join(whole, "gate.json"))["coverage"], load(os.path.join(merged, "gate.json"))["coverage"]
    if g_whole != g_merged:
        fail(f"gate.json coverage differs: {g_whole} vs {g_merged}")
    totals, worst = check_against_cases(merged, case_bundles(shards))

    # Untrusted shard folders.
    bad = os.path.join(out, "bad")
    shutil.copytree(shards[0], bad)
    victim = os.path.join(bad, load(os.path.join(bad, "suite.json"))["cases"][0]["rel"], "coverage.json")
    original = read(victim)
    with open(victim, "w") as f:
        f.write("{")
    refused(hil, os.path.join(out, "m1"), [bad, shards[1]], r"coverage\.json: not a coverage\.json the bench wrote")
    cov = json.loads(original)
    file = next(iter(cov["files"]))
    cov["files"][file + "\nDA:1,1"] = cov["files"].pop(file)
    with open(victim, "w") as f:
        json.dump(cov, f)
    refused(hil, os.path.join(out, "m2"), [bad, shards[1]], r"coverage\.json: file .* holds a control character")
    os.remove(victim)
    refused(hil, os.path.join(out, "m3"), [bad, shards[1]], r"coverage\.json: missing")
    with open(victim, "wb") as f:
        f.write(original)
    plain = os.path.join(out, "plain2")
    run([hil, "gate", image, "--suite", suite, "--jobs", "2", "--shard", "2/2", "--out", plain], 0)
    refused(hil, os.path.join(out, "m4"), [bad, plain], r"recorded no coverage")
    print(f"ok: 2 shards merged as the unsharded gate; lines/functions/branches hit of found {totals}, as lcov -a merges the"
          f" cases; worst period {worst} instructions; 4 bad shard folders refused")


main()
