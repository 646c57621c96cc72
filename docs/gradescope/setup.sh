#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder image. The autograder zip
# is this repository (zip it from its root: `git archive -o autograder.zip HEAD`), unpacked in
# /autograder/source; docs/gradescope/README.md says how to upload it.
set -euo pipefail
cd /autograder/source
cp docs/gradescope/run_autograder /autograder/run_autograder
chmod +x /autograder/run_autograder
make setup   # the .venv, and the Mesa/EGL packages via apt (root)
# render every reference once now, so that grading a student does not pay for it
for f in grader/data/reference_shaders/normal_mapping_phong.frag grader/data/reference_shaders/shadow_mapping.frag; do
  .venv/bin/shader-grader check "$f" > /dev/null || true
done
