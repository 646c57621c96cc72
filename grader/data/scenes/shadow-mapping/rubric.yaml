# Rubric of the shadow-mapping exercise (see normal-mapping/rubric.yaml for the fields).
exercise: shadow-mapping
pass_mark: 80
checks:
  compiles:            {weight: 10, pass: 1.0, zero: 0.0, required: true}
  finite_output:       {weight: 5, pass: 0.0, zero: 0.01, required: true}
  spotlight:           {weight: 10, pass: 0.007, zero: 0.3, required: true}
  shadows_present:     {weight: 15, pass: 0.6, zero: 0.2, required: true}
  shadow_placement:    {weight: 25, pass: 0.95, zero: 0.5, required: true}
  shadow_ambient_only: {weight: 15, pass: 0.02, zero: 0.3, required: true}
  no_acne:             {weight: 10, pass: 0.01, zero: 0.1, required: true}
  # between the corpus's least similar correct shader (SSIM 0.9924) and its most similar
  # must-fail one (Sanglard's tutorial, 0.9656: lighter shadows, striped ambient), at the
  # geometric middle of their distances from 1 (the corpus margins test asks 2x each way)
  image_match:         {weight: 10, pass: 0.984, zero: 0.8}
