# A TA's private poses for shadow mapping (shader-grader check/batch --extra-poses): the same
# YAML as the scene's own poses section. Never published, never in a student kit.
poses:
  cameras:
    low-left: {eye: [-2.5, 1.8, 5.0], target: [0.3, 0.8, -3.5]}
  lights:
    left-high: {pos: [-1.5, 4.0, 1.5], target: [0.5, 0.3, -4.0]}
  canonical:
    - [low-left, left-high]
