# Coverage criteria on an image with a function it never calls and a branch it takes one
# way only: both limits fail and the verdict names them (ctest
# emulator.coverage_probe_names_the_uncovered). Image: build/test-images/coverage_probe.elf.
name: coverage_probe
description: a failsafe that never fires is uncovered code, and the gate says which
labels: [emulator, coverage]
link: false
mode: off
arm_at_s: null
duration_s: 0.02
criteria:
  console: {match: "PASS coverage_probe_ran", never: "FAIL"}
  guest_errors: {max: 0}
  coverage:
    functions:
      main: {branches_pct: {min: 100}}
      never_called: {lines_pct: {min: 100}}
      counted: {lines_pct: {min: 100}}
