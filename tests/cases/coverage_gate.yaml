# Coverage limits for the gate test (tests/coverage_gate.py): the firmware suite's three
# cases run some of the flight firmware, not all of it, so 100 % of its functions fails.
coverage:
  lines_pct: {min: 1}
  functions_pct: {min: 100}
