# Everything runs in a project-local virtual environment (.venv), created on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: demo test test-slow study urdf bench docs clean

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[all,test,notebooks,docs]"
	touch $@

demo: $(BIN)/.installed        ## install, then run the main job: the report in report/index.html
	$(BIN)/pinleg report --out report --force
	$(BIN)/pinleg demo

# the tests on every core (pytest-xdist; a module's fixtures stay in one worker). The
# notebooks are executed once, by the docs build (myst-nb, errors fail it), not again by
# pytest. Quick study results are computed once per change of the code (the results cache in
# .pytest_cache/pinleg, keyed by a hash of pinleg's source). It prints its own wall time.
test: $(BIN)/.installed        ## install, then lint, type-check, test, and build the docs (what CI runs)
	@start=$$(date +%s); \
	$(BIN)/ruff check pinleg tests benchmarks docs/conf.py docs/figures && \
	$(BIN)/ruff format --check pinleg tests benchmarks docs/conf.py docs/figures && \
	$(BIN)/mypy && \
	PINLEG_CACHE_DIR=$(CURDIR)/.pytest_cache/pinleg $(MAKE) --no-print-directory docs && \
	PINLEG_CACHE_DIR=$(CURDIR)/.pytest_cache/pinleg $(BIN)/python -m pytest -q -m "not slow" -n auto --dist loadfile --durations=15 tests; \
	rc=$$?; echo "make test: $$(( $$(date +%s) - start )) s wall, exit $$rc"; exit $$rc

docs: $(BIN)/.installed        ## the documentation site in docs/_build/html (warnings are errors)
	rm -rf docs/_api
	$(BIN)/sphinx-build -W --keep-going -q -b html docs docs/_build/html

test-slow: $(BIN)/.installed   ## the long studies
	$(BIN)/python -m pytest -q -m slow -n auto --dist loadfile

study: $(BIN)/.installed       ## the seed 000 study (figures, data, findings) into out/seed000
	$(BIN)/pinleg study seed000 --out out/seed000 --force

urdf: $(BIN)/.installed        ## regenerate urdf/ from robots/
	$(BIN)/pinleg urdf

bench: $(BIN)/.installed       ## the benchmarks, ending with issue 17's targets (bench_targets.py runs bench_dynamics' and bench_simulation's sections)
	cd benchmarks && ../$(BIN)/python bench_kinematics.py && ../$(BIN)/python bench_gait.py && ../$(BIN)/python bench_optimize.py && ../$(BIN)/python bench_hzd_slsqp.py && ../$(BIN)/python bench_derivatives.py && ../$(BIN)/python bench_design.py && ../$(BIN)/python bench_targets.py

clean:
	rm -rf $(VENV) build *.egg-info docs/_build docs/_api docs/tutorials
