#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# trace.csv's trace_pins columns of tests/emulator/pins.yaml against the image's own timing
# (tests/firmware/pins.c): LD3 (PC6) is 0 until SysTick's 100th tick, then toggles every 100
# ticks of 1 ms; PA8 carries TIM1_CH1 at 20 kHz, sampled at 1 ms rows (20 whole periods): one level.
import csv, sys

rows = list(csv.DictReader(open(sys.argv[1])))
assert rows and "pin_ld3_red" in rows[0] and "pin_PA8" in rows[0], f"no trace_pins columns in {sys.argv[1]}: {list(rows[0])[-4:]}"
boot = None
for r in rows:  # the first 1: the 100th SysTick tick after the image starts it
    if r["pin_ld3_red"] == "1":
        boot = float(r["t_s"]) - 0.1
        break
assert boot is not None and 0 <= boot < 0.01, f"LD3 never rose in its first 100 ms: start {boot}"
wrong = []
for r in rows:
    t = float(r["t_s"]) - boot
    if t < 0.002 or abs((t % 0.1) - 0.05) > 0.048:  # away from the boot and each toggle
        continue
    want = "1" if int(t / 0.1) % 2 == 1 else "0"
    if r["pin_ld3_red"] != want:
        wrong.append((r["t_s"], r["pin_ld3_red"], want))
assert not wrong, f"pin_ld3_red differs from the 100 ms toggle at {len(wrong)} rows, first {wrong[:3]}"
pa8 = {r["pin_PA8"] for r in rows if float(r["t_s"]) > 0.05}
# 20 kHz sampled every 1 ms (a whole number of its periods): the same phase, one level, every row.
assert pa8 in ({"0"}, {"1"}), f"pin_PA8 after TIM1 started is not one level: {pa8}"
print(f"ok: {len(rows)} rows, LD3 from {boot * 1e3:.3f} ms on the 100 ms toggle, PA8 levels {sorted(pa8)}")
