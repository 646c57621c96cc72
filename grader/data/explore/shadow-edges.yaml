# `shader-grader explore shadow-edges`: one shadow edge, close up, at several shadow-map sizes.
# The handout asks why shadow edges look jagged; this picture shows it.
camera: {eye: [0.2, 1.8, -3.3], target: [-0.2, 0.0, -4.7]}  # down at the floor behind the E
light: {pos: [0.5, 4.6, 0.8], target: [-0.2, 0.2, -4.0]}    # the "high" light of the scene
sizes: [128, 256, 512, 1024, 2048]
picture: 200
