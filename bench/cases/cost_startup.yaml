# The speed benchmark's fixed cost: the ALU probe for 10 ms of virtual time (process
# start, QEMU start-up, evaluation), run like cost_probe.yaml.
name: cost_startup
labels: [bench]
link: false
mode: off
arm_at_s: null
duration_s: 0.01
criteria:
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
