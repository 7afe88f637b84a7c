# Flash fault: the parameter page's erase does not end (BSY stays set, RM0091 3.2.2, 3.5.4).
# The firmware, asked to save its parameters at 0.2 s while disarmed, must give up within
# its bounded wait (>= 50 ms, past the 40 ms an erase takes at most), answer EraseFailed and
# carry FaultParamsSave (bit 10 = 1024) in every telemetry frame; it goes on flying the case.
# Its give-up path then sets FLASH_CR.LOCK while BSY is still set, which the flash model
# refuses as a guest error (RM0091 3.2.2: BSY is checked before FLASH_CR is written): the
# case allows exactly that one.
name: flash_erase_stuck
labels: [fault, firmware]
rig: paper-450
duration_s: 6
mode: cnf
arm_at_s: 1.5
save_params_at_s: 0.2
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: flash_erase_stuck, target: flash, start_s: 0}
criteria:
  firmware.saves: {min: 1, max: 1}
  firmware.last_save_result: {min: 2, max: 2}   # SaveResult::EraseFailed
  firmware.last_faults: {min: 1024, max: 1024}  # FaultParamsSave, and nothing else
  steady_state_error_rad: {max: 0.02}
  resets: {max: 0}
  guest_errors: {max: 1}
  events: {match: "guest_error .*FLASH_CR/FLASH_AR written while BSY; ignored \\(write 0x00000080", from_s: 0.2, to_s: 0.4}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
