# Fig. 1, validation run: a different excitation (PRBS, 0.05 s units) and a different
# sensor-noise seed than fig1_identification. `hil identify FIG1_BUNDLE --validate
# THIS_BUNDLE` scores the model identified there on this run (ctest
# paper.identification_validates).
name: fig1_validation
description: PRBS excitation, amplitude 0.005, 0.05 s units, open loop, seed 2
labels: [paper, identification]
rig: paper-450
duration_s: 9
seed: 2
mode: identify
params: {ident_amplitude: 0.005, ident_unit_s: 0.05, ident_sequence: 2}
arm_at_s: 1.5
criteria:
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
  deadline.missed_periods: {max: 0}
