# A firmware that polls an unmodelled register (USB_ISTR; USB stays unmodelled) for 5 s of
# virtual time (tests/firmware/poll_unmodelled.c): every poll is counted as the bench's gap,
# none is the firmware's mistake, the block is logged once, and the recording stays whole
# (a capped events.tsv would fail the run on recording_complete).
name: poll_unmodelled
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 5.3
criteria:
  console: {match: "polls [0-9]+\nPASS poll_unmodelled_5s", never: "FAIL"}
  unmodelled_accesses: {min: 1000000}
  guest_errors: {max: 0}
  events: {match: "unmodelled addr 0x40005C44 pc 0x080[0-9A-F]+: USB not modelled \\(read, size 4\\) \\(reported once for the block"}
