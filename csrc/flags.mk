# Compiler flags of the C core: the one place they are written.  Read by the
# Makefile (include) and by setup.py (lines NAME ?= value or NAME := value).
# The only include path is csrc/: sources include "common/ew_internal.h",
# "solver/solver_internal.h", ...; csrc/expwave.h is the public header.
CSTD  := -std=c11
CWARN := -Wall -Wextra -Wno-unused-parameter
COPT  ?= -O2 -fno-math-errno
