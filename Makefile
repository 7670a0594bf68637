# Everything runs in a project-local virtual environment (.venv), created on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: demo test test-slow study urdf bench docs clean

# pip retries a broken connection and resumes a cut download (example-robot-data's wheel is
# 133 MB; CI once failed on a download cut at 40 of 133 MB): then the whole install is tried
# again, up to three times, before it fails.
PIP := $(BIN)/python -m pip install -q --retries 10 --timeout 60
$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PIP) --upgrade pip
	@for attempt in 1 2 3; do \
	  $(PIP) --resume-retries 20 -e ".[all,test,notebooks,docs]" && exit 0; \
	  echo "pip install failed (attempt $$attempt of 3)"; sleep 10; \
	done; exit 1
	touch $@

demo: $(BIN)/.installed        ## install, then run the main job: the report in report/index.html
	$(BIN)/pinleg report --out report --force
	$(BIN)/pinleg demo

# the tests on every core (pytest-xdist; a module's fixtures stay in one worker), the type
# check beside them (its output printed once the tests end; it fails the target). The
# notebooks are executed once, by the docs build (myst-nb, errors fail it), not again by
# pytest; the docs build runs beside the tests (it is one process: alone it leaves the other
# cores idle), its output in docs/_build/make-docs.log, shown when it fails; the test of the
# built site (tests/test_docs_math.py) runs once it is built. Quick study
# results are computed once per change of the code (the results cache in
# .pytest_cache/pinleg, keyed by a hash of pinleg's source, written atomically, so the docs
# build and the tests share it). It prints its own wall time.
CACHE := PINLEG_CACHE_DIR=$(CURDIR)/.pytest_cache/pinleg
test: $(BIN)/.installed        ## install, then lint, type-check, test, and build the docs (what CI runs)
	@start=$$(date +%s); \
	$(BIN)/ruff check pinleg tests benchmarks docs/conf.py docs/figures && \
	$(BIN)/ruff format --check pinleg tests benchmarks docs/conf.py docs/figures || exit 1; \
	mkdir -p docs/_build; \
	( $(BIN)/mypy > docs/_build/mypy.log 2>&1 ) & types=$$!; \
	( $(CACHE) $(MAKE) --no-print-directory docs > docs/_build/make-docs.log 2>&1 ) & docs=$$!; \
	$(CACHE) $(BIN)/python -m pytest -q -m "not slow" -n auto --dist loadfile --durations=15 \
	  --ignore tests/test_docs_math.py tests; \
	rc=$$?; wait $$types; trc=$$?; cat docs/_build/mypy.log; [ $$rc -eq 0 ] && rc=$$trc; \
	wait $$docs; drc=$$?; \
	if [ $$drc -ne 0 ]; then cat docs/_build/make-docs.log; echo "make docs failed (exit $$drc)"; \
	else echo "make docs: built (its output in docs/_build/make-docs.log)"; \
	$(BIN)/python -m pytest -q tests/test_docs_math.py || drc=1; fi; \
	[ $$rc -eq 0 ] && rc=$$drc; \
	echo "make test: $$(( $$(date +%s) - start )) s wall, exit $$rc"; exit $$rc

docs: $(BIN)/.installed        ## the documentation site in docs/_build/html (warnings are errors)
	rm -rf docs/_api
	$(BIN)/sphinx-build -W --keep-going -q -b html docs docs/_build/html

test-slow: $(BIN)/.installed   ## the long studies
	$(BIN)/python -m pytest -q -m slow -n auto --dist loadfile

study: $(BIN)/.installed       ## the seed 000 study (figures, data, findings) into out/seed000
	$(BIN)/pinleg study seed000 --out out/seed000 --force

urdf: $(BIN)/.installed        ## regenerate urdf/ from robots/
	$(BIN)/pinleg urdf

bench: $(BIN)/.installed       ## the benchmarks: issue 17's targets (bench_targets.py runs bench_dynamics' and bench_simulation's sections), then the report fresh and cached and the test suite (bench_report.py)
	cd benchmarks && ../$(BIN)/python bench_kinematics.py && ../$(BIN)/python bench_gait.py && ../$(BIN)/python bench_optimize.py && ../$(BIN)/python bench_hzd_slsqp.py && ../$(BIN)/python bench_derivatives.py && ../$(BIN)/python bench_design.py && ../$(BIN)/python bench_targets.py && ../$(BIN)/python bench_report.py

clean:
	rm -rf $(VENV) build *.egg-info docs/_build docs/_api docs/tutorials
