name: unknown_path
duration_s: 1
matrix:
  draws: 3
  vary:
    rig.mass_kg: {uniform: [1, 2]}
    faults[0].start_s: {uniform: [0.1, 0.5]}
