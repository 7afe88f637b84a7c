name: out_of_range
duration_s: 1
rig_overrides:
  inertia_kg_m2: -3
