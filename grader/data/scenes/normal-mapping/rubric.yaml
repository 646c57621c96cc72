# Rubric of the normal-mapping exercise. Weights sum to 100. Per check: `pass` is the threshold
# for full points, `zero` the one for no points, linear in between (partial credit); the
# direction (lower or higher is better) belongs to the check. `required` checks must pass for
# the submission to pass. Thresholds were set from the test corpus: see docs/calibration.md.
exercise: normal-mapping
pass_mark: 80
checks:
  compiles:                {weight: 10, pass: 1.0, zero: 0.0, required: true}
  finite_output:           {weight: 10, pass: 0.0, zero: 0.01, required: true}
  base_lighting:           {weight: 15, pass: 0.05, zero: 0.5, required: true}
  normal_map:              {weight: 20, pass: 0.3, zero: 0.8, required: true}
  specular:                {weight: 20, pass: 0.06, zero: 0.8, required: true}
  specular_view_dependent: {weight: 15, pass: 0.2, zero: 0.6, required: true}
  image_match:             {weight: 10, pass: 0.98, zero: 0.8}
