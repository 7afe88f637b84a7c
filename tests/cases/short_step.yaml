# A short CNF step for the bad-input tests: any valid image may be run on it.
name: short_step
labels: [harness]
duration_s: 0.5
mode: cnf
arm_at_s: null
