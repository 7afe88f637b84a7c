#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Campaign tests (issue 20 items 2-4), run by ctest.

shards: the small campaign run once unsharded and as 3 shards merged: campaign.json,
campaign.md and campaign.html byte-identical; every instance in exactly one shard; the
statistics recomputed here from the bundles' metrics.json with nearest rank written
apart from the bench (value at rank ceil(p n / 100)), and the campaign criteria with them.

failed: a matrix with a failing instance: the suite exits 1, writes the instance out,
and that file run alone (hil run) gives the same verdict and the same metrics.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys


def run(cmd, expect):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != expect:
        sys.exit(f"expected exit {expect}, got {p.returncode}\ncommand: {' '.join(cmd)}\noutput:\n{p.stdout}")
    return p.stdout


def read(path):
    with open(path, "rb") as f:
        return f.read()


def lookup(metrics, dotted):
    x = metrics
    for part in dotted.split("."):
        if not isinstance(x, dict) or part not in x:
            return None
        x = x[part]
    return x if isinstance(x, (int, float)) and not isinstance(x, bool) else None


def nearest_rank(values, p):
    s = sorted(values)
    return s[max(1, math.ceil(p * len(s) / 100)) - 1]


def shards(hil, cases, out):
    shutil.rmtree(out, ignore_errors=True)
    whole = os.path.join(out, "whole")
    run([hil, "suite", cases, "--out", whole, "--jobs", "2"], 0)
    parts = []
    for i in (1, 2, 3):
        d = os.path.join(out, f"shard{i}")
        text = run([hil, "suite", cases, "--out", d, "--jobs", "2", "--shard", f"{i}/3"], 0)
        if "judged by hil merge" not in text:
            sys.exit(f"shard {i}/3 did not leave its campaign to merge:\n{text}")
        if os.path.exists(os.path.join(d, "campaign.json")):
            sys.exit(f"shard {i}/3 wrote campaign statistics of a part of the campaign")
        parts.append(d)
    merged = os.path.join(out, "merged")
    run([hil, "merge", "--out", merged] + parts, 0)
    for f in ("campaign.json", "campaign.md", "campaign.html"):
        a, b = read(os.path.join(whole, f)), read(os.path.join(merged, f))
        if a != b:
            sys.exit(f"{f} differs between the unsharded run and the 3 merged shards ({len(a)} vs {len(b)} bytes)")
    seen = []
    for d in parts:
        seen += [c["rel"] for c in json.load(open(os.path.join(d, "suite.json")))["cases"]]
    if len(seen) != len(set(seen)) or len(seen) < 9:
        sys.exit(f"instances not spread over the shards once each: {seen}")
    camp = json.load(open(os.path.join(whole, "campaign.json")))["campaigns"]
    if len(camp) != 1 or camp[0]["instances"] != len(seen):
        sys.exit(f"one campaign of {len(seen)} instances expected: {camp}")
    c = camp[0]
    names = [i["name"] for i in c["instance_list"]]
    if names != [f"{c['campaign']}@{k}" for k in range(len(names))]:
        sys.exit(f"instances not named NAME@K in order: {names}")
    # The statistics, recomputed from the bundles.
    rel = os.path.basename(cases.rstrip("/"))
    checked = 0
    for m in c["metrics"]:
        values, worst, worst_at = [], None, ""
        for k, name in enumerate(names):
            bundle = os.path.join(whole, name.split("@")[0] + "@" + str(k))
            metrics = json.load(open(os.path.join(bundle, "metrics.json")))
            v = lookup(metrics, m["name"])
            if v is None:
                continue
            values.append(v)
            if worst is None or (v < worst if m["worst_is"] == "min" else v > worst):
                worst, worst_at = v, name
        if m["measured"] != len(values):
            sys.exit(f"{m['name']}: {m['measured']} measured, the bundles hold {len(values)}")
        if not values:
            continue
        for p in (50, 95, 99):
            if m[f"p{p}"] != nearest_rank(values, p):
                sys.exit(f"{m['name']} p{p}: the bench says {m[f'p{p}']}, nearest rank of the bundles' values {nearest_rank(values, p)}")
        if m["min"] != min(values) or m["max"] != max(values) or m["worst"] != worst or m["worst_instance"] != worst_at:
            sys.exit(f"{m['name']}: min/max/worst {m['min']} {m['max']} {m['worst']} ({m['worst_instance']}), "
                     f"the bundles give {min(values)} {max(values)} {worst} ({worst_at})")
        checked += 1
    if checked < 2:
        sys.exit(f"only {checked} metrics had values to check")
    for row in c["criteria"]:
        if not row["pass"]:
            sys.exit(f"campaign criterion failed: {row['message']}")
    # Varied values really vary: every instance differs in each drawn path.
    for path in c["axes"]:
        vals = {tuple(v["value"] for v in i["values"] if v["path"] == path) for i in c["instance_list"]}
        if len(vals) != len(names):
            sys.exit(f"{path}: {len(vals)} distinct values over {len(names)} instances")
    print(f"ok: {len(names)} instances, {checked} metrics' statistics match the bundles; "
          f"unsharded and 3 merged shards give identical campaign files; {rel}")


def failed(hil, cases, out):
    shutil.rmtree(out, ignore_errors=True)
    suite = os.path.join(out, "suite")
    text = run([hil, "suite", cases, "--out", suite, "--jobs", "2"], 1)
    if "FAIL pass_fraction = 0.5" not in text:
        sys.exit(f"the campaign's default criterion (every instance passes) did not fail at 0.5:\n{text}")
    camp = json.load(open(os.path.join(suite, "campaign.json")))["campaigns"][0]
    bad = [i["name"] for i in camp["instance_list"] if i["verdict"] != "pass"]
    if bad != ["stuck_matrix@0"]:
        sys.exit(f"expected stuck_matrix@0 alone to fail: {bad}")
    written = os.path.join(suite, "failed_instances", "stuck_matrix@0.yaml")
    # The written-out case, beside the matrix case (its relative references hold there).
    copy = os.path.join(cases, "..", "reproduce_stuck_matrix@0.yaml")
    shutil.copyfile(written, copy)
    try:
        alone = os.path.join(out, "alone")
        run([hil, "run", copy, "--out", alone, "--quiet"], 1)
    finally:
        os.remove(copy)
    a = json.load(open(os.path.join(suite, "stuck_matrix@0", "metrics.json")))
    b = json.load(open(os.path.join(alone, "metrics.json")))
    if a != b:
        sys.exit("the written-out instance, run alone, gives other metrics than it did in the campaign")
    if read(os.path.join(suite, "stuck_matrix@0", "trace.csv")) != read(os.path.join(alone, "trace.csv")):
        sys.exit("the written-out instance, run alone, gives another trace than it did in the campaign")
    print("ok: the suite fails on pass_fraction 0.5; stuck_matrix@0.yaml alone reproduces its trace and metrics")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("test", choices=["shards", "failed"])
    ap.add_argument("--hil", required=True)
    ap.add_argument("--cases", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    (shards if a.test == "shards" else failed)(a.hil, a.cases, a.out)


if __name__ == "__main__":
    main()
