# Quick start: `make demo`, then `make test`. Both set everything up first.
# As root on Debian/Ubuntu the missing system packages are installed with apt.

PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
# EGL + Mesa's software rasterizer (llvmpipe) for headless rendering; glslang, SPIRV-Tools and
# SPIRV-Cross translate HLSL submissions.
APT_PACKAGES := libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri glslang-tools spirv-tools spirv-cross

.PHONY: setup system-packages demo test lint bench assets clean

# Byte-compiled once here, so a cold `check` does not compile the package's modules again each
# time where PYTHONDONTWRITEBYTECODE is set (CI images often set it); cheap when up to date.
setup: system-packages $(STAMP)
	@$(BIN)/python -m compileall -q grader

system-packages:
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "installing system packages:$$missing"; \
	    DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing >/dev/null; \
	  else \
	    echo "warning: missing system packages:$$missing (run 'sudo apt-get install$$missing')"; \
	  fi; \
	fi

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[test,plot]'
	touch $(STAMP)

demo: setup
	@echo "== pictures of the reference solutions (demo-out/pictures)"
	$(BIN)/shader-grader render grader/data/reference_shaders/normal_mapping_blinn.frag --exercise normal-mapping --out demo-out/pictures/normal-mapping
	$(BIN)/shader-grader render grader/data/reference_shaders/shadow_mapping.frag --exercise shadow-mapping --out demo-out/pictures/shadow-mapping
	@echo "== a student's check: a shader with a typical mistake (exit status 1: not passed)"
	$(BIN)/shader-grader check examples/normal-mapping/no_tbn.frag --html demo-out/no_tbn.html || echo "(exit status $$?: not passed, as expected)"
	@echo "== a TA's batch: a Moodle download of seven students (demo-out/batch)"
	$(BIN)/shader-grader batch examples/moodle-shadow-mapping --exercise shadow-mapping --out demo-out/batch --no-progress
	@echo "== done: open demo-out/no_tbn.html and demo-out/batch/summary.html"

test: setup
	$(BIN)/ruff check grader tests scripts benchmarks
	$(BIN)/ruff format --check grader tests scripts benchmarks
	$(BIN)/mypy
	$(BIN)/pytest -q -n auto --dist loadgroup  # one test process per core (pytest-xdist): 5.7 min instead of 9 here; groups (the wheel build) stay in one

bench: setup
	$(BIN)/python benchmarks/bench_render.py

assets: setup
	$(BIN)/python scripts/make_assets.py

clean:
	rm -rf $(VENV) demo-out .pytest_cache .mypy_cache .ruff_cache
