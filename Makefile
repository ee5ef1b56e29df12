# expwave -- build, test and report.
#
#   make test     install what is missing (GSL, Python deps), build, run the
#                 C tests of the core and the Python test suite
#   make report   the main job: figures and summary for the default scene
#   make ctest    the C tests alone (needs only GSL and a C compiler)
#   make bench    benchmarks (speed against error), not part of make test
#   make verify   the long verification (tests marked verify) and the long
#                 particle study (benchmarks/results/particles_verify.md)
#   make check-memory
#                 the C tests under AddressSanitizer + UndefinedBehaviorSanitizer
#                 and under valgrind, then the Python suite against an
#                 ASan/UBSan build of the extension (check-memory-c: C part only)
#
PYTHON ?= python3
CC     ?= cc
CSTD   := -std=c11
CWARN  := -Wall -Wextra -Wno-unused-parameter
COPT   ?= -O2 -fno-math-errno
BUILD  := build

CORE_SRC := $(wildcard csrc/*.c csrc/dsmc/*.c)
CORE_HDR := $(wildcard csrc/*.h csrc/dsmc/*.h)
PY_SRC   := $(wildcard csrc/py/*.c csrc/py/*.h)
CTEST_SRC := $(wildcard csrc/tests/test_*.c)
CTEST_BIN := $(patsubst csrc/tests/%.c,$(BUILD)/ctest/%,$(CTEST_SRC))

export PIP_ROOT_USER_ACTION := ignore
export PIP_DISABLE_PIP_VERSION_CHECK := 1

.PHONY: all gsl deps ext ctest test report bench verify clean check-memory check-memory-c

all: ext

gsl:
	@bash scripts/ensure_gsl.sh

GSL_CFLAGS = $(shell gsl-config --cflags 2>/dev/null || pkg-config --cflags gsl)
GSL_LIBS   = $(shell gsl-config --libs 2>/dev/null || pkg-config --libs gsl)

# Python dependencies (and the package itself, editable): once per change
# of the project metadata.
$(BUILD)/.deps: pyproject.toml setup.py | gsl
	@mkdir -p $(BUILD)
	@echo "expwave: installing the package and its test dependencies with pip"
	@$(PYTHON) -m pip install -q -e '.[test]' || { \
	  echo "expwave: 'pip install -e .[test]' failed (see above)" >&2; exit 1; }
	@touch $@
deps: $(BUILD)/.deps

# The extension, rebuilt in place whenever a C source changes.
$(BUILD)/.ext: $(BUILD)/.deps $(CORE_SRC) $(CORE_HDR) $(PY_SRC) | gsl
	@$(PYTHON) setup.py -q build_ext --inplace >/dev/null || { \
	  echo "expwave: building the extension failed (see above)" >&2; exit 1; }
	@touch $@
ext: $(BUILD)/.ext

# ---- C tests of the core (no Python involved) ---------------------------
$(BUILD)/ctest/libew.a: $(CORE_SRC) $(CORE_HDR) | gsl
	@mkdir -p $(BUILD)/ctest/obj
	@for f in $(CORE_SRC); do \
	  $(CC) $(CSTD) $(COPT) $(CWARN) $(GSL_CFLAGS) $(EW_EXTRA_CFLAGS) -Icsrc -c $$f \
	    -o $(BUILD)/ctest/obj/$$(basename $$f .c).o || exit 1; done
	@rm -f $@ && ar rcs $@ $(BUILD)/ctest/obj/*.o

$(BUILD)/ctest/%: csrc/tests/%.c csrc/tests/ew_test.h $(BUILD)/ctest/libew.a
	@$(CC) $(CSTD) $(COPT) $(CWARN) $(GSL_CFLAGS) $(EW_EXTRA_CFLAGS) -Icsrc $< \
	  $(BUILD)/ctest/libew.a $(GSL_LIBS) $(EW_EXTRA_LDFLAGS) -lm -o $@

ctest: $(CTEST_BIN)
	@status=0; for t in $(CTEST_BIN); do $(CTEST_RUNNER) $$t || status=1; done; exit $$status

# ---- Python -------------------------------------------------------------
test: ext ctest
	$(PYTHON) -m pytest -q -ra

report: ext
	$(PYTHON) -m expwave report

bench: ext
	$(PYTHON) benchmarks/run.py

verify: ext
	$(PYTHON) -m pytest -q -m verify tests
	$(PYTHON) -m expwave.report_particles --budget verify --out benchmarks/results/particles_verify

# ---- memory safety ------------------------------------------------------
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
export UBSAN_OPTIONS := print_stacktrace=1:halt_on_error=1
VALGRIND := valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect

check-memory-c: gsl
	@echo "expwave: C tests under AddressSanitizer and UndefinedBehaviorSanitizer"
	@$(MAKE) --no-print-directory ctest BUILD=$(BUILD)/asan COPT="-O1" \
	  EW_EXTRA_CFLAGS="$(SAN_FLAGS)" EW_EXTRA_LDFLAGS="$(SAN_FLAGS)" \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
	@command -v valgrind >/dev/null 2>&1 || { echo "expwave: valgrind not found; install it (apt-get install valgrind)" >&2; exit 1; }
	@echo "expwave: C tests under valgrind"
	@$(MAKE) --no-print-directory ctest BUILD=$(BUILD)/valgrind COPT="-O1 -g" CTEST_RUNNER="$(VALGRIND)"

# libstdc++ is preloaded with the ASan runtime: without it ASan cannot
# intercept __cxa_throw of C++ extensions loaded later (pyzmq in the notebook
# kernels) and aborts with "CHECK failed ... real___cxa_throw". Huge
# allocations must fail with MemoryError (allocator_may_return_null), as
# they do without the sanitizer; no reports are suppressed.
ASAN_LIB = $(shell $(CC) -print-file-name=libasan.so) $(shell $(CC) -print-file-name=libstdc++.so.6)
check-memory: check-memory-c $(BUILD)/.deps
	@echo "expwave: Python test suite against an ASan/UBSan build of the extension"
	@rm -rf $(BUILD)/asan-py && mkdir -p $(BUILD)/asan-py/expwave
	@EW_EXTRA_CFLAGS="$(SAN_FLAGS) -O1" EW_EXTRA_LDFLAGS="$(SAN_FLAGS)" \
	  $(PYTHON) setup.py -q build_ext --build-lib $(BUILD)/asan-py \
	  --build-temp $(BUILD)/asan-py/tmp >/dev/null
	@cp expwave/*.py $(BUILD)/asan-py/expwave/
	@cd $(BUILD)/asan-py && LD_PRELOAD="$(ASAN_LIB)" \
	  ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:allocator_may_return_null=1 \
	  EXPWAVE_SANITIZED=1 \
	  $(PYTHON) -m pytest -q -x -p no:cacheprovider $(CURDIR)/tests

clean:
	rm -rf $(BUILD) expwave/_core*.so *.egg-info
