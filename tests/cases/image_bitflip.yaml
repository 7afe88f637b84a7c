# The boot-time image check: run on flight_bitflip.bin (flight.bin with one bit of a
# reserved vector-table word flipped, so the code runs as usual and only the CRC-32 no
# longer matches the trailer). The firmware must say so in its Boot frame (FaultImage,
# bit 12 = 4096, alone), refuse Arm (it is sent at 1.5 s) and keep every ESC at the safe
# pulse for the whole run. An image without the check would boot with no fault and
# fly the step: boot_faults 0 and max_esc_us about 1700.
name: image_bitflip
labels: [fault, firmware]
rig: paper-450
duration_s: 4
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
criteria:
  firmware.boots: {min: 1, max: 1}
  firmware.boot_faults: {min: 4096, max: 4096}   # FaultImage only
  firmware.last_faults: {min: 4096, max: 4127}   # FaultImage in flight too (and FaultLinkRx, the refused Arm)
  max_esc_us: {max: 1000}                        # never driven: the safe pulse throughout
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
