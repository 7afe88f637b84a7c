# Parameter store: kp and kd are set and saved to flash while disarmed; NRST is pulled
# at 1 s. After the reset the firmware must boot from the stored page (param_source 0)
# and read back the saved values, with no fault flag.
name: params_persist
labels: [fault, firmware]
rig: paper-450
duration_s: 2.5
mode: pd
params: {kp: 0.15, kd: 0.05}
arm_at_s: null
save_params_at_s: 0.2
read_params_at_s: 2.0
faults:
  - {type: mcu_reset, target: pin, start_s: 1.0}
criteria:
  firmware.last_save_result: {max: 0}     # SaveResult::Saved
  firmware.boots: {min: 2, max: 2}
  firmware.boot_param_source: {max: 0}    # the last boot: Stored
  firmware.boot_faults: {max: 0}
  firmware.param.kp: {min: 0.1499, max: 0.1501}   # read back as f32
  firmware.param.kd: {min: 0.0499, max: 0.0501}
  resets: {min: 1, max: 1}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
