# Fig. 1: open-loop 3-2-1-1 excitation for system identification. The firmware
# drives u itself (mode identify); `hil identify BUNDLE` then fits the rate model.
name: fig1_identification
description: 3-2-1-1 excitation, amplitude 0.005, 0.2 s units, open loop on the paper-450 rig
labels: [paper, identification]
rig: paper-450
duration_s: 5
mode: identify
params: {ident_amplitude: 0.005, ident_unit_s: 0.2, ident_sequence: 0}
arm_at_s: 1.5
criteria:
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
  deadline.missed_periods: {max: 0}
