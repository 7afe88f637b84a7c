#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Time after every clock change (issue 14 item 1), judged by the virtual clock.

Runs tests/firmware/clock_walk.c on its case, then reads the bundle's uart1_tx.tsv (the
virtual time at which each USART1 byte's stop bit ended) and checks, on every clock
configuration of the walk, against this script's own clock tree (RM0091 6.2, figure 12;
the board's 8 MHz HSE crystal), not against anything the chip models report:
  - 100 SysTick periods on the processor clock (CLKSOURCE=1) and on HCLK/8 (CLKSOURCE=0),
    each programmed for 1 ms, last 100 ms of virtual time;
  - 100000 TIM2 counts at 1 MHz from TIMCLK last 100 ms, and TIM2 counted 100000 over
    each SysTick interval;
  - TIM3, left running with PSC 79 through every switch, counted TIMCLK / 80 x 100 ms
    over each SysTick interval (a timer follows a clock change while it counts);
  - back-to-back USART1 bytes are 10 bit times of BRR / f_PCLK apart;
  - a SysTick-interrupt millisecond counter: a 100 ms delay and a 50 ms timeout on the HSI
    and on the PLL, and 120 ticks across the switch between them (HAL_InitTick after it:
    the interrupted millisecond is lost, so 120 to 121 ms).
Each within 0.1 %. The table of errors is printed whether it passes or not.

usage: clock_walk.py HIL CASE IMAGE OUT_DIR"""
import subprocess
import sys

TOLERANCE = 1e-3
HSI_HZ, HSI48_HZ, HSE_HZ = 8e6, 48e6, 8e6  # RM0091 6.2.2, 6.2.3; the board's crystal
FRAME_BITS = 10                           # 8N1
TICKS, TICK_S = 100, 1e-3
TIM_COUNTS, TIM_HZ = 100000, 1e6
RUNNING_TIM_DIV = 80  # TIM3 PSC 79
HAL_DELAY_S, HAL_TIMEOUT_S, HAL_SWITCH_S = 0.100, 0.050, 0.120

# name: (SYSCLK, AHB divider, APB divider), from the clock tree, independently of the image.
WALK = {
    "hsi8": (HSI_HZ, 1, 1),
    "hsi48": (HSI48_HZ, 1, 1),
    "pll_hsi2_x12": (HSI_HZ / 2 * 12, 1, 1),
    "pll_hse_x6": (HSE_HZ * 6, 1, 1),
    "pll_hse_x6_hpre2": (HSE_HZ * 6, 2, 1),
    "pll_hse_x6_hpre2_ppre2": (HSE_HZ * 6, 2, 2),
    "pll_hse_x6_ppre4": (HSE_HZ * 6, 1, 4),
    "pll_hse_div2_x9": (HSE_HZ / 2 * 9, 1, 1),
    "hsi8_again": (HSI_HZ, 1, 1),
}
HAL_CLOCKS = ["hsi8", "pll_hse_x6"]


def clocks(name):
    sysclk, ahb, apb = WALK[name]
    hclk = sysclk / ahb
    pclk = hclk / apb
    return hclk, pclk, pclk if apb == 1 else 2 * pclk


def clock_tree(name):
    """{sysclk, hclk, pclk, timclk} in Hz, as an image's 'cfg' line names them."""
    return dict(zip(("sysclk", "hclk", "pclk", "timclk"), (WALK[name][0],) + clocks(name)))


def run_case(argv):
    """Runs `hil run CASE --image IMAGE --out OUT_DIR` from argv (HIL CASE IMAGE OUT_DIR):
    (OUT_DIR, the command to rerun, the failures so far)."""
    hil, case, image, out = argv[1:5]
    cmd = [hil, "run", case, "--image", image, "--out", out, "--quiet"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    failures = []
    if run.returncode != 0:
        failures.append(f"hil run exited {run.returncode} (expected 0):\n{run.stdout}{run.stderr}")
    return out, " ".join(cmd), failures


def configuration(text, words, believed, failures):
    """(name, BRR) of a 'cfg' line, the clocks it names in `believed` (keys of clock_tree)
    checked against the clock tree; (None, None) for a configuration not in WALK."""
    cfg, brr = words[1], int(words[words.index("brr") + 1])
    if cfg not in WALK:
        failures.append(f"unknown configuration {cfg!r} in line {text!r}")
        return None, None
    tree = clock_tree(cfg)
    claimed = tuple(float(words[words.index(k) + 1]) for k in believed)
    want = tuple(tree[k] for k in believed)
    if claimed != want:
        failures.append(f"{cfg}: the image believes {'/'.join(believed)} {claimed}, the clock tree says {want}")
    return cfg, brr


def verdict(failures, rerun, out):
    """Prints the failures and the command to rerun, or PASS; returns the exit status."""
    if failures:
        print("\nFAIL: " + "\nFAIL: ".join(failures))
        print(f"\nrerun: {rerun}\nbundle: {out}")
        return 1
    print(f"\nPASS: every interval within {TOLERANCE * 100:g} % of virtual time (bundle: {out})")
    return 0


def read_lines(path):
    """[(text, [(t_ns, char), ...])] per line of USART1 output."""
    lines, cur = [], []
    with open(path) as f:
        next(f)
        for row in f:
            t, byte = row.split("\t")[:2]
            c = chr(int(byte, 16))
            if c == "\n":
                lines.append(("".join(ch for _, ch in cur), cur))
                cur = []
            else:
                cur.append((int(t), c))
    if cur:
        lines.append(("".join(ch for _, ch in cur), cur))
    return lines


def main():
    out, rerun, failures = run_case(sys.argv)
    lines = read_lines(out + "/uart1_tx.tsv")
    rows = {}       # config -> {measurement: relative error}
    seen = set()    # (config, measurement) checked
    cfg, brr = None, None

    def frame_s(config, b):
        return FRAME_BITS * b / clocks(config)[1]

    def measure(config, what, got_s, want_s, lo_s=None, hi_s=None):
        lo = (lo_s if lo_s is not None else want_s) * (1 - TOLERANCE)
        hi = (hi_s if hi_s is not None else want_s) * (1 + TOLERANCE)
        err = got_s / want_s - 1
        rows.setdefault(config, {})[what] = err
        seen.add((config, what))
        if not lo <= got_s <= hi:
            failures.append(f"{config}: {what}: expected {want_s * 1e3:.4f} ms"
                            + (f" (range {lo * 1e3:.4f}..{hi * 1e3:.4f} ms)" if lo_s or hi_s else " +- 0.1 %")
                            + f", virtual time says {got_s * 1e3:.4f} ms ({err * 100:+.3f} %)")

    def interval(chars, start_cfg, start_brr, end_cfg, end_brr):
        """Seconds from the '<' byte's TDR write to the '>' byte's (stop-bit end minus one frame)."""
        t = {c: ns for ns, c in chars if c in "<>"}
        if "<" not in t or ">" not in t:
            return None
        return (t[">"] * 1e-9 - frame_s(end_cfg, end_brr)) - (t["<"] * 1e-9 - frame_s(start_cfg, start_brr))

    pending_switch = None  # (bytes, configuration and BRR at its start) until the next cfg line
    switch_s = None
    for i, (text, chars) in enumerate(lines):
        words = text.split()
        if not words:
            continue
        if words[0] == "cfg":
            cfg, brr = configuration(text, words, ("hclk", "pclk", "timclk"), failures)
            if cfg is None:
                continue
            if pending_switch is not None:
                chars0, cfg0, brr0 = pending_switch
                switch_s = interval(chars0, cfg0, brr0, cfg, brr)
                if switch_s is None:
                    failures.append("hal switch: markers missing")
                else:
                    measure("hal " + cfg0 + " -> " + cfg, "switch", switch_s, HAL_SWITCH_S,
                            HAL_SWITCH_S, HAL_SWITCH_S + TICK_S)
                pending_switch = None
            continue
        if cfg is None:
            continue
        if words[0] == "uart":
            times = [ns for ns, c in chars if c == "U"]
            gaps = [(b - a) * 1e-9 for a, b in zip(times, times[1:])]
            if len(gaps) < 8:
                failures.append(f"{cfg}: uart burst too short: {text!r}")
                continue
            measure(cfg, "uart_frame", max(gaps, key=lambda g: abs(g - frame_s(cfg, brr))), frame_s(cfg, brr))
        elif words[0] == "systick":
            which = words[1]
            got = interval(chars, cfg, brr, cfg, brr)
            if got is None:
                failures.append(f"{cfg}: systick {which}: markers missing in {text!r}")
                continue
            measure(cfg, "systick_" + which, got, TICKS * TICK_S)
            for tim, hz in (("tim2", TIM_HZ), ("tim3", clocks(cfg)[2] / RUNNING_TIM_DIV)):
                if tim in words:
                    counts = int(words[words.index(tim) + 1])
                    measure(cfg, f"{tim}_per_systick_{which}", counts / hz, TICKS * TICK_S)
        elif words[0] == "tim2":
            got = interval(chars, cfg, brr, cfg, brr)
            if got is None:
                failures.append(f"{cfg}: tim2: markers missing in {text!r}")
                continue
            measure(cfg, "tim2", got, TIM_COUNTS / TIM_HZ)
        elif words[0] == "hal":
            got = interval(chars, cfg, brr, cfg, brr) if words[1] != "switch" else None
            if words[1] == "switch":
                pending_switch = (chars, cfg, brr)
            elif got is None:
                failures.append(f"{cfg}: {text!r}: markers missing")
            elif words[1] == "delay":
                measure("hal " + cfg, "delay", got, HAL_DELAY_S)
            elif words[1] == "timeout":
                measure("hal " + cfg, "timeout", got, HAL_TIMEOUT_S)

    walk_checks = ["uart_frame", "systick_cpu", "systick_ref", "tim2", "tim2_per_systick_cpu", "tim2_per_systick_ref",
                   "tim3_per_systick_cpu", "tim3_per_systick_ref"]
    for name in WALK:
        for what in walk_checks:
            if (name, what) not in seen:
                failures.append(f"{name}: {what}: no measurement in the bundle (the run ended before it, or its line is garbled)")
    for name in HAL_CLOCKS:
        for what in ("delay", "timeout"):
            if ("hal " + name, what) not in seen:
                failures.append(f"hal {name}: {what}: no measurement in the bundle")
    if switch_s is None:
        failures.append("hal switch: no measurement in the bundle")

    cols = walk_checks + ["delay", "timeout"]
    print("rate error against virtual time, % (systick_*: 100 SysTick periods; tim2: 100000 TIM2 counts; "
          "tim*_per_systick_*: TIM2, TIM3 over the SysTick interval; uart_frame: worst byte spacing)")
    print("config".ljust(30) + "".join(c.rjust(22) for c in cols))
    for name, r in rows.items():
        if "switch" in r:
            print(f"{name}: 120 SysTick interrupts across the switch took {switch_s * 1e3:.4f} ms "
                  f"(allowed {HAL_SWITCH_S * 1e3:g}..{(HAL_SWITCH_S + TICK_S) * 1e3:g} ms +- 0.1 %: "
                  "HAL_InitTick drops the millisecond it interrupts)")
        else:
            print(name.ljust(30) + "".join((f"{r[c] * 100:+.4f}" if c in r else "").rjust(22) for c in cols))
    return verdict(failures, rerun, out)


if __name__ == "__main__":
    sys.exit(main())
