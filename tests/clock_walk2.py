#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""I2C, USART2, WWDG, IWDG and DMA pacing after every clock change (issue 14 item 1),
judged by the virtual clock.

Runs tests/firmware/clock_walk2.c on its case, then reads the bundle's uart1_tx.tsv (the
virtual time at which each USART1 byte's stop bit ended) and events.tsv (I2C bytes on the
bus as the bench's analyser saw them, watchdog resets), and checks, on every configuration
of tests/clock_walk.py's walk and against that script's clock tree (RM0091 6.2, figure 12),
not against anything the chip models report:
  - dma: bytes from memory to USART1_TDR by DMA are one frame (10 x BRR / f_PCLK) apart;
  - xdma (the switch into a configuration, with the DMA running): one frame of the old clock
    apart before it, 10 x old BRR / new f_PCLK after it, and 10 x new BRR / new f_PCLK once
    the firmware paused the DMA request and re-programmed BRR;
  - i2c_hsi, i2c_sysclk: bytes of a 6-byte read from the L3GD20 are 9 SCL periods apart,
    tSCL = tSYNC1 + tSYNC2 + ((SCLL + 1) + (SCLH + 1)) x (PRESC + 1) / f_I2CCLK
    (RM0091 26.4.9), f_I2CCLK the HSI or SYSCLK by RCC_CFGR3.I2C1SW (6.4.13); with the
    analog filter off (ANFOFF), no digital filter and ideal edges, tSYNC1 + tSYNC2 is the
    synchronisation alone, taken as its minimum of 2 + 2 I2CCLK periods;
  - usart2_pclk, usart2_sysclk, usart2_hsi: 64 USART2 frames (10 x BRR / f_ck, f_ck by
    RCC_CFGR3.USART2SW) from the first TDR write to TC;
  - wwdg: from a refresh to 0x7F to EWIF (counter 0x40): 63 x 4096 x 2^WDGTB / f_PCLK
    (RM0091 25.3: t = t_PCLK x 4096 x 2^WDGTB x (T[5:0] + 1) to the reset);
  - wwdg_ppre: the same with PPRE divided once more part-way through a step (at the end of
    the '|' byte): the prescaler is a counter of PCLK periods, so those counted at the old
    PCLK stay counted, and the rest of the 63 x 4096 x 2^WDGTB follow at the new PCLK;
  - iwdg: from the last reload (PR 0, RLR 499) to the IWDG reset, with SYSCLK switched to the
    next configuration while it counts: (RLR + 1) x 4 x 2^PR / f_LSI with f_LSI the 40 kHz
    the bench's RCC model gives the LSI (the datasheet's typical value; 30 to 50 kHz on a
    part, datasheet 6.3.8), so it must not change with SYSCLK.
Each within 0.1 %. The table of errors is printed whether it passes or not.

usage: clock_walk2.py HIL CASE IMAGE OUT_DIR"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clock_walk import (  # noqa: E402
    FRAME_BITS, HSI_HZ, TOLERANCE, WALK, clocks, configuration, read_lines, run_case, verdict)

LSI_HZ = 40e3                   # the bench's LSI: datasheet 6.3.8 typical (30..50 kHz)
LSI_RANGE_HZ = (30e3, 50e3)
I2C_SYNC_CYCLES = 4             # tSYNC1 + tSYNC2, ANFOFF = 1, DNF = 0, ideal edges
I2C_BITS_PER_BYTE = 9
USART2_BYTES = 64
WWDG_PRESCALE = 4096
WWDG_STEPS = 0x7F - 0x40        # refresh to EWIF
MIN_GAPS = 5                    # gaps needed in each group of a DMA run
GYRO_ADDR = 0x6B

COLUMNS = ["dma", "xdma_old", "xdma_stale", "xdma_new", "i2c_hsi", "i2c_sysclk", "usart2_pclk", "usart2_sysclk",
           "usart2_hsi", "wwdg", "wwdg_ppre", "iwdg"]


def sysclk(name):
    return WALK[name][0]


def ppre_divider(code):
    return 1 if code < 4 else 2 << (code & 3)


def read_events(path):
    """[(t_ns, kind, detail)]"""
    out = []
    with open(path) as f:
        next(f)
        for row in f:
            parts = row.rstrip("\n").split("\t", 2)
            if len(parts) == 3:
                out.append((int(parts[0]), parts[1], parts[2]))
    return out


def i2c_byte_ends(events, lo_ns, hi_ns):
    """Byte end times (ns) of the first read segment from the gyro that began in [lo, hi]."""
    for t, kind, detail in events:
        if kind != "i2c_seg" or not lo_ns <= t <= hi_ns:
            continue
        w = detail.split()
        if w[1] != str(GYRO_ADDR) or w[2] != "R":
            continue
        t0 = int(w[w.index("t0") + 1])
        return [t0 + int(b.replace("-", "+").split("+")[1]) for b in w[w.index("bytes") + 1:]]
    return None


def main():
    out, rerun, failures = run_case(sys.argv)
    lines = read_lines(out + "/uart1_tx.tsv")
    events = read_events(out + "/events.tsv")
    iwdg_resets = [t for t, kind, d in events if kind == "watchdog" and d.startswith("IWDG counter reached 0")]
    rows = {}
    notes = []

    def measure(config, what, got_s, want_s):
        err = got_s / want_s - 1
        rows.setdefault(config, {})[what] = err
        if abs(err) > TOLERANCE:
            failures.append(f"{config}: {what}: expected {want_s * 1e6:.3f} us +- 0.1 %, virtual time says "
                            f"{got_s * 1e6:.3f} us ({err * 100:+.4f} %)")

    def worst(config, what, gaps_s, want_s):
        if len(gaps_s) < MIN_GAPS:
            failures.append(f"{config}: {what}: {len(gaps_s)} byte gaps to measure, at least {MIN_GAPS} needed")
            return
        measure(config, what, max(gaps_s, key=lambda g: abs(g - want_s)), want_s)

    def frame_s(pclk, b):
        return FRAME_BITS * b / pclk

    def marks(chars):
        t = {c: ns for ns, c in chars if c in "<>"}
        return (t["<"], t[">"]) if "<" in t and ">" in t else None

    cfg, brr = None, None
    xdma_chars = None
    for text, chars in lines:
        w = text.split()
        if not w:
            continue
        if w[0] == "cfg":
            cfg, brr = configuration(text, w, ("sysclk", "hclk", "pclk"), failures)
            continue
        if w[0] == "xdma":
            xdma_chars = [ns for ns, c in chars if c == "S"]
            continue
        if w[0] == "xdma_info":
            a, b = w[w.index("from") + 1], w[w.index("to") + 1]
            brr_old, brr_new = int(w[w.index("brr_old") + 1]), int(w[w.index("brr_new") + 1])
            s0, n1, m = (int(w[w.index(k) + 1]) for k in ("s0", "n1", "m"))
            if xdma_chars is None or a not in WALK or b not in WALK:
                failures.append(f"xdma: garbled: {text!r}")
                continue
            ends = xdma_chars  # ends[k - 1]: byte k's stop-bit end
            gap = {k: (ends[k - 1] - ends[k - 2]) * 1e-9 for k in range(2, len(ends) + 1)}
            pa, pb = clocks(a)[1], clocks(b)[1]
            worst(b, "xdma_old", [gap[k] for k in range(2, s0) if k in gap], frame_s(pa, brr_old))
            worst(b, "xdma_stale", [gap[k] for k in range(n1, m + 1) if k in gap], frame_s(pb, brr_old))
            worst(b, "xdma_new", [gap[k] for k in range(m + 2, len(ends) + 1)], frame_s(pb, brr_new))
            xdma_chars = None
            continue
        if cfg is None:
            continue
        hclk, pclk, _ = clocks(cfg)
        if w[0] == "dma":
            times = [ns for ns, c in chars if c == "D"]
            worst(cfg, "dma", [(y - x) * 1e-9 for x, y in zip(times, times[1:])], frame_s(pclk, brr))
        elif w[0] == "i2c":
            which, timingr = w[1], int(w[w.index("timingr") + 1], 16)
            mk = marks(chars)
            ends = i2c_byte_ends(events, *mk) if mk else None
            if not ends or len(ends) < 2:
                failures.append(f"{cfg}: i2c_{which}: no gyro read on the bus between the markers of {text!r}")
                continue
            presc, sclh, scll = timingr >> 28, (timingr >> 8) & 0xFF, timingr & 0xFF
            f = HSI_HZ if which == "hsi" else sysclk(cfg)
            t_scl = (((scll + 1) + (sclh + 1)) * (presc + 1) + I2C_SYNC_CYCLES) / f
            worst(cfg, "i2c_" + which, [(y - x) * 1e-9 for x, y in zip(ends, ends[1:])],
                  I2C_BITS_PER_BYTE * t_scl)
        elif w[0] == "usart2":
            which, b2 = w[1], int(w[w.index("brr") + 1])
            mk = marks(chars)
            if not mk:
                failures.append(f"{cfg}: usart2_{which}: markers missing in {text!r}")
                continue
            f = {"pclk": pclk, "sysclk": sysclk(cfg), "hsi": HSI_HZ}[which]
            measure(cfg, "usart2_" + which, (mk[1] - mk[0]) * 1e-9, USART2_BYTES * frame_s(f, b2))
        elif w[0] in ("wwdg", "wwdg_ppre"):
            tb = int(w[w.index("wdgtb") + 1])
            mk = marks(chars)
            if not mk:
                failures.append(f"{cfg}: {w[0]}: markers missing in {text!r}")
                continue
            step = WWDG_PRESCALE * 2 ** tb
            if w[0] == "wwdg":
                want = WWDG_STEPS * step / pclk
            else:
                slow = hclk / ppre_divider(int(w[w.index("ppre_to") + 1]))
                bar = [ns for ns, c in chars if c == "|"]
                if not bar:
                    failures.append(f"{cfg}: wwdg_ppre: no '|' at the switch in {text!r}")
                    continue
                before_s = (bar[0] - mk[0]) * 1e-9 + frame_s(pclk, brr)  # refresh ('<' written) to the switch
                want = before_s + (WWDG_STEPS * step - before_s * pclk) / slow
                into_step = (before_s * pclk / step) % 1
                if not 0.1 <= into_step <= 0.9:
                    failures.append(f"{cfg}: wwdg_ppre: the switch fell {into_step:.2f} into a step; the test needs "
                                    "it inside one (0.1..0.9)")
            measure(cfg, w[0], (mk[1] - mk[0]) * 1e-9, want)
        elif w[0] == "iwdg":
            pr, rlr = int(w[w.index("pr") + 1]), int(w[w.index("rlr") + 1])
            t_lt = [ns for ns, c in chars if c == "<"]
            if not t_lt:
                failures.append(f"{cfg}: iwdg: marker missing in {text!r}")
                continue
            start = t_lt[0] - round(frame_s(pclk, brr) * 1e9)
            after = [t for t in iwdg_resets if t > start]
            if not after:
                failures.append(f"{cfg}: iwdg: no IWDG reset in events.tsv after its reload at {start} ns")
                continue
            want = (rlr + 1) * 4 * 2 ** pr / LSI_HZ
            got = (after[0] - start) * 1e-9
            measure(cfg, "iwdg", got, want)
            lsi_seen = LSI_HZ * want / got
            if not LSI_RANGE_HZ[0] <= lsi_seen <= LSI_RANGE_HZ[1]:
                failures.append(f"{cfg}: iwdg: the LSI it implies, {lsi_seen:.0f} Hz, is outside the datasheet's "
                                f"{LSI_RANGE_HZ[0]:.0f}..{LSI_RANGE_HZ[1]:.0f} Hz")
        elif w[0] == "iwdg_counting_on":
            if w[w.index("lsirdy") + 1] != "1":
                notes.append(f"{cfg}: RCC_CSR.LSIRDY reads 0 while the IWDG runs (RM0091 6.2.5: a started IWDG "
                             "forces the LSI on)")

    firsts = list(WALK)[:1]
    for name in WALK:
        for what in COLUMNS:
            if what.startswith("xdma") and name in firsts:
                continue
            if what not in rows.get(name, {}):
                failures.append(f"{name}: {what}: no measurement in the bundle (the run ended before it, or its "
                                "line is garbled)")

    print("error against virtual time, % (dma/xdma: worst byte spacing; i2c: worst byte on the bus; usart2: 64 "
          "frames; wwdg: refresh to EWIF; iwdg: reload to reset at the model's 40 kHz LSI; xdma_*: the switch "
          "into this configuration)")
    print("config".ljust(24) + "".join(c.rjust(15) for c in COLUMNS))
    for name in WALK:
        r = rows.get(name, {})
        print(name.ljust(24) + "".join((f"{r[c] * 100:+.4f}" if c in r else "").rjust(15) for c in COLUMNS))
    for n in sorted(set(notes)):
        print("note: " + n)
    return verdict(failures, rerun, out)


if __name__ == "__main__":
    sys.exit(main())
