# hil tune's harness-error test: every run of this case fails (a truncated ELF), so every
# evaluation is infeasible and tune ends with exit 2, its table written, never a crash.
name: tune_bad_image
labels: [harness]
image: cases/truncated.elf
duration_s: 0.5
mode: cnf
arm_at_s: null
