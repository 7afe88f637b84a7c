#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The tuning study (controller.md E7, Fig. 8), on both plants, with `hil tune`: the CNF's
five gains (kp, kdu, kdd, beta, gamma) searched jointly for the fastest 2 % settling with at
most 5 % overshoot, and the PD's two (kp, kd) searched the same way (the same optimiser,
bound, budget, starts and seed), beside the printed CNF gains run as they are. Writes
OUT/tuning.md with the search space, the optimiser, the number of evaluations, every number,
and whether the paper's Fig. 8 claim (the PD at the same overshoot takes over twice as long
to settle) holds for the tuned laws. The test asserts what E7 says must be true: the tuned
CNF settles faster than the printed one. The claim itself is reported, either way.
usage: tuning_study.py HIL CNF_RIG_CASE PD_RIG_CASE CNF_MODEL_CASE PD_MODEL_CASE OUT [EVALUATIONS]"""
import json
import os
import subprocess
import sys

hil, cnf_rig, pd_rig, cnf_model, pd_model, out = sys.argv[1:7]
EVALUATIONS = int(sys.argv[7]) if len(sys.argv) > 7 else 80  # per law and plant: the ctest's wall-time budget
STARTS, SEED, OVERSHOOT_PCT = 2, 1, 5.0  # two starts: one per core here
# The search space: the printed gain inside each range (kp 0.1, kdu 0.01, kdd 0.1, beta 35,
# gamma pi/4; the PD's kd 0.02 / 0.033 / 0.09), ranges a few times wider than the printed gains.
CNF_SPACE = [("kp", 0.02, 0.5), ("kdu", 0.0, 0.1), ("kdd", 0.0, 0.3), ("beta", 5.0, 100.0), ("gamma", 0.05, 1.2)]
PD_SPACE = [("kp", 0.02, 0.5), ("kd", 0.0, 0.3)]
KEYS = ["overshoot_pct", "rise_time_s", "settling_time_s", "settling_time_5pct_s", "iae_rad_s", "peak_command"]
os.makedirs(out, exist_ok=True)


def run(case, bundle):
    subprocess.run([hil, "run", case, "--out", bundle, "--quiet"], check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(bundle, "metrics.json")) as f:
        return json.load(f)


def tune(case, space, dest):
    cmd = [hil, "tune", case, "--minimize", "settling_time_s", "--subject-to", f"overshoot_pct<={OVERSHOOT_PCT:g}",
           "--evaluations", str(EVALUATIONS), "--starts", str(STARTS), "--seed", str(SEED), "--out", dest]
    for name, lo, hi in space:
        cmd += ["--vary", f"{name}={lo:g}..{hi:g}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    print(r.stdout.splitlines()[-1] if r.stdout else r.stderr, flush=True)
    if r.returncode not in (0, 1):
        sys.exit(f"tuning_study: {' '.join(cmd)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
    with open(os.path.join(dest, "tune.json")) as f:
        summary = json.load(f)
    best = None
    if summary["best"] is not None:
        with open(os.path.join(dest, "best", "metrics.json")) as f:
            best = json.load(f)
    return summary, best, " ".join(cmd[2:])


def fmt(v):
    return "-" if v is None else f"{v:.3g}"


def gains(summary):
    return ", ".join(f"{k} {v:.4g}" for k, v in summary["best"]["params"].items()) if summary["best"] else "none feasible"


lines = ["# Tuning study: the CNF and the PD each tuned by `hil tune`, against the printed CNF", "",
         f"Both laws searched the same way: `hil tune`, NLopt's COBYLA, {STARTS} starts (start 0 at the case's own "
         f"gains, the others drawn from seed {SEED}), {EVALUATIONS} evaluations per law and plant (each a `hil run` of "
         f"the unmodified firmware), minimising the 2 % settling time of the 1 rad step subject to overshoot <= "
         f"{OVERSHOOT_PCT:g} %. Search space (the box; the printed gains lie inside it):", "",
         "- CNF: " + ", ".join(f"{n} in [{lo:g}, {hi:g}]" for n, lo, hi in CNF_SPACE),
         "- PD: " + ", ".join(f"{n} in [{lo:g}, {hi:g}]" for n, lo, hi in PD_SPACE), "",
         "The paper's Fig. 8 claim: the PD with the CNF's overshoot takes over twice as long to settle.",
         "COBYLA is a local method and the budget is small for five gains: the claim is judged on the best "
         "each search found (`start_runs` in each tune.json says why each start stopped), not on a proven optimum.", ""]
ok = True
for plant, cnf_case, pd_case in [("Bullet rig (paper-450)", cnf_rig, pd_rig), ("paper's model (7)", cnf_model, pd_model)]:
    tag = "rig" if "rig" in plant else "model"
    printed = run(cnf_case, f"{out}/{tag}_cnf_printed")
    cnf_summary, cnf, cnf_cmd = tune(cnf_case, CNF_SPACE, f"{out}/{tag}_cnf_tune")
    pd_summary, pd, pd_cmd = tune(pd_case, PD_SPACE, f"{out}/{tag}_pd_tune")
    def found(summary):
        b = summary["best"]
        return f"start {b['start']} evaluation {b['evaluation']}" if b else "none"
    lines += [f"## {plant}", "", "| law | gains | evaluations (feasible) | " + " | ".join(KEYS) + " |",
              "|---" * (len(KEYS) + 3) + "|"]
    rows = [("CNF printed", "kp 0.1, kdu 0.01, kdd 0.1, beta 35, gamma 0.785", "1", printed),
            ("CNF tuned", gains(cnf_summary), f"{cnf_summary['evaluations']} ({cnf_summary['feasible']})", cnf),
            ("PD tuned", gains(pd_summary), f"{pd_summary['evaluations']} ({pd_summary['feasible']})", pd)]
    for law, g, n, m in rows:
        lines.append(f"| {law} | {g} | {n} | " + " | ".join(fmt(m[k]) if m else "-" for k in KEYS) + " |")
    lines += ["", f"- commands: `hil tune {cnf_cmd}` and `hil tune {pd_cmd}`",
              f"- tables of every evaluation: `{tag}_cnf_tune/evaluations.csv`, `{tag}_pd_tune/evaluations.csv`; "
              f"the best as cases: `{tag}_cnf_tune/best.yaml`, `{tag}_pd_tune/best.yaml` (found at: CNF "
              f"{found(cnf_summary)}, PD {found(pd_summary)})"]
    if cnf and pd and cnf["settling_time_s"] and pd["settling_time_s"]:
        ratio = pd["settling_time_s"] / cnf["settling_time_s"]
        verdict = "holds" if ratio > 2 else "does not hold"
        lines.append(f"- tuned PD / tuned CNF 2 % settling at overshoot <= {OVERSHOOT_PCT:g} %: {ratio:.3g}; "
                     f"the paper's claim (> 2) **{verdict}** on the {plant}")
    else:
        lines.append("- no ratio: a law found no feasible setting")
    if cnf is None or printed["settling_time_s"] is not None and cnf["settling_time_s"] >= printed["settling_time_s"]:
        ok = False
        lines.append(f"- **E7 not confirmed on the {plant}: the tuned CNF does not settle faster than the printed one**")
    else:
        lines.append(f"- E7: the tuned CNF settles in {fmt(cnf['settling_time_s'])} s against the printed gains' "
                     f"{fmt(printed['settling_time_s'])} s")
    lines.append("")
with open(os.path.join(out, "tuning.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
sys.exit(0 if ok else 1)
