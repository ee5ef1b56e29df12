# expwave -- build, test and report.
#
#   make report   the main job: figures and summary for the default scene
#   make test     the C tests of the core and the Python test suite
#                 (both install what is missing: GSL, the Python packages)
#   make ctest    the C tests alone (needs only GSL and a C compiler)
#   make notebook JupyterLab in notebooks/, expwave installed into the
#                 environment in editable mode (a kernel started anywhere
#                 imports this checkout)
#   make docs     the API reference and the pages of docs/ with the notebooks
#                 executed, into build/docs/html (Sphinx, warnings are errors)
#   make bench    benchmarks (speed against error), not part of make test
#   make tables   rebuild expwave/data/terminal.npz from solver runs (about 2 hours with 2 processes;
#                 resumes an interrupted build)
#   make verify   the long verification (tests marked verify) and the long
#                 particle study (benchmarks/results/particles_verify.md)
#   make fuzz     libFuzzer on each C fuzz target for FUZZ_TIME (60) seconds
#   make check-memory
#                 the C tests under AddressSanitizer + UndefinedBehaviorSanitizer
#                 and under valgrind, every allocation failure of every C entry
#                 point, the same through Python (a fault-injection build of
#                 the extension), then the Python suite against an ASan/UBSan
#                 build of the extension (check-memory-c: the C part,
#                 check-memory-py: the Python part)
#
CC     ?= cc
include csrc/flags.mk
BUILD  := build

# Every csrc/<subsystem>/*.c is part of the core, except the binding and the
# C tests: a new subsystem folder needs no edit here (setup.py globs the same).
CORE_SRC := $(filter-out csrc/py/% csrc/tests/%,$(wildcard csrc/*/*.c))
CORE_HDR := $(wildcard csrc/*.h csrc/*/*.h) csrc/flags.mk
PY_SRC   := $(wildcard csrc/py/*.c csrc/py/*.h)
CTEST_SRC := $(wildcard csrc/tests/test_*.c)
CTEST_BIN := $(patsubst csrc/tests/%.c,$(BUILD)/ctest/%,$(CTEST_SRC))

export PIP_ROOT_USER_ACTION := ignore
export PIP_DISABLE_PIP_VERSION_CHECK := 1

# ---- the Python environment ---------------------------------------------
# Inside an active virtual environment make uses it. Otherwise it creates
# .venv in the checkout with the python3 on the PATH (BASE_PYTHON) and uses
# it for everything: a system Python may refuse pip installs (PEP 668).
# PYTHON=... on the command line uses that interpreter as it is.
BASE_PYTHON ?= python3
ifeq ($(origin PYTHON),undefined)
ifdef VIRTUAL_ENV
PYTHON := $(VIRTUAL_ENV)/bin/python
ENV_DEP :=
else
PYTHON := .venv/bin/python
ENV_DEP := .venv/bin/python
endif
endif
# stamps of the installed requirements, one set per environment
ENV_ID := $(shell printf '%s' "$(abspath $(PYTHON))" | cksum | cut -d' ' -f1)
# make runs Python from the checkout: the package is not installed
RUN_PY = PYTHONPATH="$(CURDIR)$${PYTHONPATH:+:$$PYTHONPATH}" $(PYTHON)
# the interpreter from another directory (a bare name stays as it is)
PYTHON_ABS = $(if $(findstring /,$(PYTHON)),$(abspath $(PYTHON)),$(PYTHON))

.PHONY: all gsl deps ext ctest test report bench soak tables verify clean distclean check-memory check-memory-c check-memory-py fuzz notebook docs

all: ext

gsl:
	@bash scripts/ensure_gsl.sh

GSL_CFLAGS = $(shell gsl-config --cflags 2>/dev/null || pkg-config --cflags gsl)
GSL_LIBS   = $(shell gsl-config --libs 2>/dev/null || pkg-config --libs gsl)

.venv/bin/python:
	@bash scripts/ensure_python.sh "$(BASE_PYTHON)"
	@echo "expwave: no virtual environment is active: creating .venv in this checkout with $$(command -v $(BASE_PYTHON)); make uses it from now on"
	@$(BASE_PYTHON) -m venv .venv || { rm -rf .venv; \
	  echo "expwave: '$(BASE_PYTHON) -m venv .venv' failed (see above)" >&2; exit 1; }

# Python requirements from pyproject.toml, once per change of it: what the
# report needs (build and runtime), and what the tests need on top.
$(BUILD)/.deps-report-$(ENV_ID): pyproject.toml scripts/requirements.py | $(ENV_DEP) gsl
	@mkdir -p $(BUILD)
	@$(PYTHON) scripts/requirements.py report > $(BUILD)/requirements-report.txt
	@echo "expwave: installing the runtime Python packages of pyproject.toml (numpy, scipy, matplotlib, xarray, ...) with pip"
	@$(PYTHON) -m pip install -q -r $(BUILD)/requirements-report.txt || { \
	  echo "expwave: pip install failed (see above)" >&2; exit 1; }
	@touch $@
$(BUILD)/.deps-test-$(ENV_ID): $(BUILD)/.deps-report-$(ENV_ID)
	@$(PYTHON) scripts/requirements.py test > $(BUILD)/requirements-test.txt
	@echo "expwave: installing the test suite's Python packages (pytest, mpmath, hypothesis, nbclient, dask, netCDF4, jupyterlab, ...) with pip"
	@$(PYTHON) -m pip install -q -r $(BUILD)/requirements-test.txt || { \
	  echo "expwave: pip install failed (see above)" >&2; exit 1; }
	@touch $@
deps: $(BUILD)/.deps-test-$(ENV_ID)
# the extras of make notebook and make docs, on top of the report's
$(BUILD)/.deps-notebook-$(ENV_ID) $(BUILD)/.deps-docs-$(ENV_ID): $(BUILD)/.deps-%-$(ENV_ID): \
		$(BUILD)/.deps-report-$(ENV_ID)
	@$(PYTHON) scripts/requirements.py $* > $(BUILD)/requirements-$*.txt
	@echo "expwave: installing the Python packages of the $* extra with pip"
	@$(PYTHON) -m pip install -q -r $(BUILD)/requirements-$*.txt || { \
	  echo "expwave: pip install failed (see above)" >&2; exit 1; }
	@touch $@

# The extension, built once in place and again whenever a C source changes.
$(BUILD)/.ext-$(ENV_ID): $(BUILD)/.deps-report-$(ENV_ID) $(CORE_SRC) $(CORE_HDR) $(PY_SRC) | gsl
	@echo "expwave: building the extension expwave._core"
	@$(PYTHON) setup.py -q build_ext --inplace >/dev/null || { \
	  echo "expwave: building the extension failed (see above)" >&2; exit 1; }
	@touch $@
ext: $(BUILD)/.ext-$(ENV_ID)

# ---- Jupyter and the documentation --------------------------------------
# make notebook installs the notebook extra and expwave itself, editable:
# the environment then imports this checkout from any directory, with the
# extension that make ext builds in place (the editable build writes the
# same expwave/_core*.so, from the same sources and flags). pip builds it in
# an isolated environment from the build requirements of pyproject.toml, so
# the environment gets no wheel package (beside an older setuptools it warns
# on every make ext). It registers the kernel "expwave" (KERNEL_ARGS:
# --sys-prefix, the environment's Jupyter; --user, every Jupyter of this
# user) and starts JupyterLab in notebooks/ with JUPYTER_ARGS, unless
# NOTEBOOK_START=0.
JUPYTER_ARGS   ?=
KERNEL_ARGS    ?= --sys-prefix
NOTEBOOK_START ?= 1
$(BUILD)/.editable-$(ENV_ID): $(BUILD)/.deps-notebook-$(ENV_ID) $(BUILD)/.ext-$(ENV_ID) \
		pyproject.toml setup.py
	@echo "expwave: installing expwave into $$($(PYTHON) -c 'import sys; print(sys.prefix)') in editable mode"
	@$(PYTHON) -m pip install -q --no-deps -e . >/dev/null || { \
	  echo "expwave: pip install -e . failed (see above)" >&2; exit 1; }
	@touch $@

notebook: $(BUILD)/.editable-$(ENV_ID)
	@$(PYTHON) -m ipykernel install $(KERNEL_ARGS) --name expwave \
	  --display-name "Python (expwave)" >/dev/null
	@if [ "$(NOTEBOOK_START)" = 1 ]; then \
	  cd notebooks && exec "$(PYTHON_ABS)" -m jupyter lab $(JUPYTER_ARGS); fi

# make docs builds from a copy of docs/ with notebooks/ beside the pages
# (Sphinx reads sources below its source directory only); the notebooks are
# executed during the build (docs/conf.py: the timeout per cell).
SPHINX_ARGS ?= -W --keep-going -q
docs: ext $(BUILD)/.deps-docs-$(ENV_ID)
	@rm -rf $(BUILD)/docs/src && mkdir -p $(BUILD)/docs/src
	@cp -r docs/. $(BUILD)/docs/src/ && cp -r notebooks $(BUILD)/docs/src/notebooks
	@echo "expwave: building the documentation into $(BUILD)/docs/html (the notebooks run: minutes)"
	@$(RUN_PY) -m sphinx $(SPHINX_ARGS) -b html -d $(BUILD)/docs/doctrees \
	  $(BUILD)/docs/src $(BUILD)/docs/html
	@echo "expwave: open $(BUILD)/docs/html/index.html"

# ---- C tests of the core (no Python involved) ---------------------------
$(BUILD)/ctest/libew.a: $(CORE_SRC) $(CORE_HDR) | gsl
	@mkdir -p $(BUILD)/ctest/obj
	@rm -f $(BUILD)/ctest/obj/*.o
	@for f in $(CORE_SRC); do \
	  $(CC) $(CSTD) $(COPT) $(CWARN) $(GSL_CFLAGS) $(EW_EXTRA_CFLAGS) -Icsrc -c $$f \
	    -o $(BUILD)/ctest/obj/$$(echo $${f#csrc/} | tr / _ | sed 's/\.c$$//').o || exit 1; done
	@rm -f $@ && ar rcs $@ $(BUILD)/ctest/obj/*.o

$(BUILD)/ctest/%: csrc/tests/%.c csrc/tests/ew_test.h $(BUILD)/ctest/libew.a
	@$(CC) $(CSTD) $(COPT) $(CWARN) $(GSL_CFLAGS) $(EW_EXTRA_CFLAGS) -Icsrc $< \
	  $(BUILD)/ctest/libew.a $(GSL_LIBS) $(EW_EXTRA_LDFLAGS) -lm -o $@

# The fuzz targets (csrc/tests/fuzz/fuzz_<name>.c) replay their corpus
# (csrc/tests/fuzz/corpus/<name>/) through a plain main(), fuzz_main.c.
FUZZ_TARGETS := $(patsubst csrc/tests/fuzz/fuzz_%.c,%,$(filter-out \
                  csrc/tests/fuzz/fuzz_main.c,$(wildcard csrc/tests/fuzz/fuzz_*.c)))
FUZZ_REG_BIN := $(patsubst %,$(BUILD)/ctest/fuzz_%,$(FUZZ_TARGETS))

$(BUILD)/ctest/fuzz_%: csrc/tests/fuzz/fuzz_%.c csrc/tests/fuzz/fuzz_main.c \
                       csrc/tests/fuzz/fuzz.h $(BUILD)/ctest/libew.a
	@$(CC) $(CSTD) $(COPT) $(CWARN) $(GSL_CFLAGS) $(EW_EXTRA_CFLAGS) -Icsrc $< \
	  csrc/tests/fuzz/fuzz_main.c $(BUILD)/ctest/libew.a $(GSL_LIBS) \
	  $(EW_EXTRA_LDFLAGS) -lm -o $@

ctest: $(CTEST_BIN) $(FUZZ_REG_BIN)
	@status=0; for t in $(CTEST_BIN); do $(CTEST_RUNNER) $$t || status=1; done; \
	for f in $(FUZZ_TARGETS); do \
	  $(CTEST_RUNNER) $(BUILD)/ctest/fuzz_$$f csrc/tests/fuzz/corpus/$$f || status=1; done; \
	exit $$status

# ---- fuzzing (libFuzzer; not part of make test) ---------------------------
# Each target runs FUZZ_TIME seconds under ASan and UBSan, starting from the
# corpus of the repository; new inputs go to $(BUILD)/fuzz/corpus/<name>,
# a crash to $(BUILD)/fuzz/<name>-crash-* (docs/hardening.md says what to
# do with them).
FUZZ_TIME ?= 60
FUZZ_CC   ?= clang
FUZZ_FLAGS := -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all

fuzz: gsl
	@command -v $(FUZZ_CC) >/dev/null 2>&1 || { echo "expwave: make fuzz needs clang with libFuzzer (apt-get install clang)" >&2; exit 1; }
	@mkdir -p $(BUILD)/fuzz
	@for f in $(FUZZ_TARGETS); do \
	  $(FUZZ_CC) $(CSTD) $(FUZZ_FLAGS) $(GSL_CFLAGS) -Icsrc $(CORE_SRC) \
	    csrc/tests/fuzz/fuzz_$$f.c $(GSL_LIBS) -lm -o $(BUILD)/fuzz/fuzz_$$f || exit 1; done
	@for f in $(FUZZ_TARGETS); do mkdir -p $(BUILD)/fuzz/corpus/$$f; \
	  echo "expwave: fuzzing $$f for $(FUZZ_TIME) s"; \
	  $(BUILD)/fuzz/fuzz_$$f -max_total_time=$(FUZZ_TIME) -timeout=10 -rss_limit_mb=2048 \
	    -print_final_stats=1 -artifact_prefix=$(BUILD)/fuzz/$$f- \
	    $(BUILD)/fuzz/corpus/$$f csrc/tests/fuzz/corpus/$$f 2>$(BUILD)/fuzz/$$f.log \
	    || { tail -40 $(BUILD)/fuzz/$$f.log; exit 1; }; \
	  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|#[0-9]+ +DONE)" $(BUILD)/fuzz/$$f.log; \
	done

# ---- Python -------------------------------------------------------------
test: ext ctest $(BUILD)/.deps-test-$(ENV_ID)
	@$(RUN_PY) -m pytest -q -ra

report: ext
	@$(RUN_PY) -m expwave report

bench: ext
	@$(RUN_PY) benchmarks/run.py

# random valid scenes against the invariants (benchmarks/results/soak.md)
soak: ext
	@$(RUN_PY) benchmarks/soak.py

tables: ext
	@$(RUN_PY) scripts/build_tables.py

verify: ext $(BUILD)/.deps-test-$(ENV_ID)
	@$(RUN_PY) -m pytest -q -m verify tests
	@$(RUN_PY) -m expwave.report.particles --budget verify --out benchmarks/results/particles_verify

# ---- memory safety ------------------------------------------------------
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
export UBSAN_OPTIONS := print_stacktrace=1:halt_on_error=1
VALGRIND := valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect

check-memory-c: gsl
	@echo "expwave: C tests under AddressSanitizer and UndefinedBehaviorSanitizer"
	@$(MAKE) --no-print-directory ctest BUILD=$(BUILD)/asan COPT="-O1" \
	  EW_EXTRA_CFLAGS="$(SAN_FLAGS)" EW_EXTRA_LDFLAGS="$(SAN_FLAGS)" \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
	@echo "expwave: every allocation failure of every C entry point (ASan, LeakSanitizer)"
	@$(MAKE) --no-print-directory $(BUILD)/fault/test_alloc_fail
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 $(BUILD)/fault/test_alloc_fail
	@command -v valgrind >/dev/null 2>&1 || { echo "expwave: valgrind not found; install it (apt-get install valgrind)" >&2; exit 1; }
	@echo "expwave: C tests under valgrind"
	@$(MAKE) --no-print-directory ctest BUILD=$(BUILD)/valgrind COPT="-O1 -g" CTEST_RUNNER="$(VALGRIND)"

# Allocation-failure injection (csrc/tests/fault/ew_fault.h): the core and
# GSL, linked statically, call malloc, calloc, realloc and free through the
# wrappers of ew_fault.c, which fail the n-th call on request.
FAULT_WRAP := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free
FAULT_SRC  := $(wildcard csrc/tests/fault/*.c csrc/tests/fault/*.h)
$(BUILD)/fault/test_alloc_fail: $(CORE_SRC) $(CORE_HDR) $(FAULT_SRC) csrc/tests/ew_test.h | gsl
	@mkdir -p $(@D)
	@$(CC) $(CSTD) -O1 $(CWARN) $(SAN_FLAGS) $(GSL_CFLAGS) -Icsrc $(CORE_SRC) \
	  $(filter %.c,$(FAULT_SRC)) -Wl,-Bstatic $(filter-out -lm,$(GSL_LIBS)) \
	  -Wl,-Bdynamic $(FAULT_WRAP) -lm -o $@

# libstdc++ is preloaded with the ASan runtime: without it ASan cannot
# intercept __cxa_throw of C++ extensions loaded later (pyzmq in the notebook
# kernels) and aborts with "CHECK failed ... real___cxa_throw". Huge
# allocations must fail with MemoryError (allocator_may_return_null), as
# they do without the sanitizer; no reports are suppressed.
# The suite runs in a copy of the checkout whose package holds the
# sanitized extension, so that every path a test or a worker process derives
# from its own location (the repository root, tests/, benchmarks/) leads to
# the sanitized build and never to the checkout's own.
ASAN_TREE := expwave tests notebooks benchmarks scripts docs pyproject.toml README.md
ASAN_LIB = $(shell $(CC) -print-file-name=libasan.so) $(shell $(CC) -print-file-name=libstdc++.so.6)
check-memory: check-memory-c check-memory-py

check-memory-py: $(BUILD)/.deps-test-$(ENV_ID)
	@echo "expwave: every allocation failure through Python (EW_FAULT_INJECTION build)"
	@$(RUN_PY) -m pytest -q -p no:cacheprovider tests/test_fault_injection.py
	@echo "expwave: Python test suite against an ASan/UBSan build of the extension"
	@rm -rf $(BUILD)/asan-py && mkdir -p $(BUILD)/asan-py
	@cp -r $(ASAN_TREE) $(BUILD)/asan-py/ && rm -f $(BUILD)/asan-py/expwave/_core*.so
	@EW_EXTRA_CFLAGS="$(SAN_FLAGS) -O1" EW_EXTRA_LDFLAGS="$(SAN_FLAGS)" \
	  $(PYTHON) setup.py -q build_ext --build-lib $(BUILD)/asan-py \
	  --build-temp $(BUILD)/asan-py/tmp >/dev/null
	@cd $(BUILD)/asan-py && PYTHONPATH="$(CURDIR)/$(BUILD)/asan-py" LD_PRELOAD="$(ASAN_LIB)" \
	  ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:allocator_may_return_null=1 \
	  EXPWAVE_SANITIZED=1 \
	  $(PYTHON) -m pytest -q -x -p no:cacheprovider tests

clean:
	rm -rf $(BUILD) expwave/_core*.so *.egg-info

# the environment make created (not an active one)
distclean: clean
	rm -rf .venv
