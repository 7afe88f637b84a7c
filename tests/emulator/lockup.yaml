# A firmware that faults inside its HardFault handler locks the core up: a harness
# error (exit 2) naming the lockup, within bounded time.
name: lockup
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 1.0
