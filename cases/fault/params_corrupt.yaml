# Parameter store: a saved page loses one bit (flash_corrupt) before NRST is pulled.
# The firmware must refuse the page (CRC), boot on the defaults (param_source 2, the
# FaultParamsDefault flag, bit 9 = 512) and read back the default kp, never the saved one.
name: params_corrupt
labels: [fault, firmware]
rig: paper-450
duration_s: 2.5
mode: pd
params: {kp: 0.15}
arm_at_s: null
save_params_at_s: 0.2
read_params_at_s: 2.0
faults:
  - {type: flash_corrupt, target: params, start_s: 0.8}
  - {type: mcu_reset, target: pin, start_s: 1.0}
criteria:
  firmware.last_save_result: {max: 0}
  firmware.boots: {min: 2, max: 2}
  firmware.boot_param_source: {min: 2, max: 2}   # Corrupt
  firmware.boot_faults: {min: 512, max: 512}     # FaultParamsDefault only
  firmware.param.kp: {min: 0.0999, max: 0.1001}  # the default (f32)
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
