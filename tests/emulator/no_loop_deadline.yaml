# An image without a control loop (uart_timing's) whose case asks for the deadline anyway:
# deadline.* is judged, every 5 ms period of it missed (issue 17 item 5). Without the
# criterion the summary says the deadline is not judged (emulator.no_loop_deadline_not_judged).
name: no_loop_deadline
description: the deadline of an image without a control loop, judged because the case asks
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.05
criteria:
  deadline.missed_periods: {min: 10, max: 10}
