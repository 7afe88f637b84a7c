# Call paths, the worst activation of a function and the deepest stack per call path, from
# an image whose counts are known from its source (ctest coverage.profile_call_paths, run
# with --profile-function work). Image: build/test-images/profile_probe.elf.
name: profile_probe
description: the profile's call paths, worst activation and measured stack depth on a probe image
labels: [emulator, coverage]
link: false
mode: off
arm_at_s: null
duration_s: 0.03
criteria:
  console: {match: "PASS profile_probe_ran", never: "FAIL"}
  guest_errors: {max: 0}
