# A firmware that hangs with interrupts off still ends on the case's virtual time.
name: spin_irq_off
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 1.0
criteria:
  console: {match: "spinning with PRIMASK set"}
