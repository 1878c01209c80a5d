# One entry point for people and CI. Every target sets up what it needs.
PYTHON ?= python3.11
VENV   := .venv
VENV42 := .venv42
PY     := $(VENV)/bin/python
PY42   := $(VENV42)/bin/python
PIP_FLAGS := --disable-pip-version-check -q

.PHONY: setup setup42 demo test test-core test-blender test-blender42 bench quality \
        lint format wheels extension docs clean

# Blender 5.0.1 (main) environment: bpy, the core's dependencies, test and CLI tools.
$(VENV)/.stamp: requirements/core.txt requirements/dev.txt requirements/blender50.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install $(PIP_FLAGS) -r requirements/dev.txt -r requirements/blender50.txt
	touch $@

# Blender 4.2 LTS environment, for the compatibility run of the Blender tests.
$(VENV42)/.stamp: requirements/core.txt requirements/dev.txt requirements/blender42.txt
	$(PYTHON) -m venv $(VENV42)
	$(PY42) -m pip install $(PIP_FLAGS) -r requirements/dev.txt -r requirements/blender42.txt
	touch $@

setup: $(VENV)/.stamp
setup42: $(VENV42)/.stamp

# The main job: a real title transition, baked headless and rendered to out/.
demo: extension
	$(PY) scripts/demo.py --out out

# The README's pictures: the core's from the library, docs/blender-transition.png from the
# demo baked twice (Correspondence Letters and Whole).
docs: extension
	$(PY) scripts/demo.py --out out --whole
	$(PY) scripts/docs_images.py --demo out/demo

# The whole test suite: core and Blender 5.0, then the Blender tests again on 4.2 LTS.
test: setup setup42 lint
	$(PY) -m pytest -q
	$(PY42) -m pytest -q -m blender

test-core: setup
	$(PY) -m pytest -q -m "not blender"

test-blender: setup
	$(PY) -m pytest -q -m blender

test-blender42: setup42
	$(PY42) -m pytest -q -m blender

# Every case of the streaming issue (256² x 24 .. 3840 x 2160 x 120): stage times, peak
# memory, ratios; fails if a target is missed.
bench: setup
	$(PY) -m tools.bench

# Every title-grade metric, EMM next to sdf_morph, at 256 px (with sheets) and 1024 px;
# fails if a bound breaks beyond the known miss (tools.quality.KNOWN_MISSES).
quality: setup
	$(PY) -m tools.quality --out out/quality
	$(PY) -m tools.quality --size 1024 --no-sheets --out out/quality-1024

lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

format: setup
	$(VENV)/bin/ruff format .
	$(VENV)/bin/ruff check --fix .

# Third-party wheels for every platform the extension ships on (never committed).
wheels: setup
	$(PY) scripts/fetch_wheels.py --dest wheels

# One extension zip per platform, built and validated by Blender's own tool.
extension: wheels
	$(PY) scripts/build_extension.py --wheels wheels --out dist

clean:
	rm -rf out dist build wheels .pytest_cache .ruff_cache
