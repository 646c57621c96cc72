# A GitHub Classroom (or any GitHub Actions) check of a student's repository: grades the
# fragment shader on every push and writes the report into the job summary. Copy it to
# .github/workflows/shader-grader.yml of the assignment's template repository and set FILE,
# EXERCISE and the grader's repository (a private copy of shader-grader the course controls).
name: shader-grader
on: [push, workflow_dispatch]
env:
  FILE: normal_mapping.frag        # the student's shader, relative to their repository
  EXERCISE: normal-mapping         # or shadow-mapping
jobs:
  grade:
    runs-on: ubuntu-24.04
    steps:
      - uses: actions/checkout@v4
      - uses: actions/checkout@v4
        with:
          repository: your-course/shader-grader   # the course's copy of this repository
          path: .grader
      - name: Set up (Mesa llvmpipe, EGL, the .venv)
        run: sudo make -C .grader setup
      - name: Grade
        run: |
          set +e
          .grader/.venv/bin/shader-grader check "$FILE" --exercise "$EXERCISE" --html report.html > report.txt
          status=$?
          { echo '## shader-grader'; echo; echo '```'; cat report.txt; echo '```'; } >> "$GITHUB_STEP_SUMMARY"
          cat report.txt
          # 0 passed, 1 not passed (the job fails, as a red mark for the student), 2 our error
          exit $status
      - if: always()
        uses: actions/upload-artifact@v4
        with:
          name: shader-grader-report
          path: report.html
