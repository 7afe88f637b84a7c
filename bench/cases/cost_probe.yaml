# The speed benchmark's cost probes (tests/firmware/cost_probe.c), run with
# --image build/test-images/cost_probeN.elf --null-plant --no-record: 2 s of virtual
# time, no link, no criteria beyond a clean run.
name: cost_probe
labels: [bench]
link: false
mode: off
arm_at_s: null
duration_s: 2.0
criteria:
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
