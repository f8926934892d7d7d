# SPDX-License-Identifier: BSD-3-Clause
# pst - patient-specific soft tissue. GNU make.
#   make                 library + CLI (build/pst), double precision
#   make test            build and run all tests
#   make REAL=float test the same in single precision
#   make bench           benchmarks (reported figures)
#   make cortex-m4       cross-build the float library for Cortex-M4F, print its size
REAL ?= double
CC ?= cc
ifeq ($(CC),cc)
CC := gcc
endif
OPT ?= -O2
WARN := -std=c99 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wstrict-prototypes \
        -Wmissing-prototypes -Wcast-qual -Wvla -Wconversion -Wno-sign-conversion
ifeq ($(REAL),float)
REALDEF := -DPST_REAL_FLOAT
WARN += -Wdouble-promotion
else ifeq ($(REAL),double)
REALDEF :=
else
$(error REAL must be double or float)
endif
CFLAGS ?= $(OPT) -g
# Pinned floating point: no fused multiply-add contraction in any build (host,
# targets, tools, tests), so an FMA-capable -march gives the same bits
# (make determinism checks it). Last, so a CFLAGS override cannot drop it.
FP_FLAGS := -ffp-contract=off
ALL_CFLAGS := $(WARN) $(REALDEF) -Iinclude -Isrc -Itables $(CFLAGS) $(FP_FLAGS)
TOOL_CFLAGS := -std=c99 -Wall -Wextra -Wpedantic -Werror -Wvla $(REALDEF) -Iinclude -Istudy $(CFLAGS) $(FP_FLAGS)
LDLIBS := -lm

B ?= build/$(REAL)
# The compiler and flags the objects in $(B) were built with, rewritten only
# when they change: every object depends on it, so `make CC=clang test` after
# `make test` rebuilds with clang instead of linking gcc's objects.
BUILD_STAMP := $(B)/.build-flags
BUILD_FLAGS := $(CC) $(ALL_CFLAGS) / $(TOOL_CFLAGS)
$(shell mkdir -p $(B) && { [ "$$(cat $(BUILD_STAMP) 2>/dev/null)" = '$(BUILD_FLAGS)' ] || printf '%s\n' '$(BUILD_FLAGS)' >$(BUILD_STAMP); })
LIB := $(B)/libpst-$(REAL).a
LIB_SRC := $(wildcard src/*.c src/*/*.c)
LIB_HDR := $(wildcard src/*/*.h) $(wildcard tables/*.h)
TABLE_SRC := tables/shape_modes.c tables/regression.c tables/knee_anchor.c tables/knee_regression.c
LIB_OBJ := $(patsubst src/%.c,$(B)/obj/%.o,$(LIB_SRC)) $(patsubst tables/%.c,$(B)/obj/tables/%.o,$(TABLE_SRC))
CLI_SRC := $(wildcard port/cli/*.c)
CLI_OBJ := $(patsubst port/cli/%.c,$(B)/cli/%.o,$(CLI_SRC))
# the study library (study/): host-side offline statistics behind the tables,
# linked by the CLI, the tools, the tests and the benchmarks
STUDY_SRC := $(wildcard study/*.c)
STUDY_OBJ := $(patsubst study/%.c,$(B)/study/%.o,$(STUDY_SRC))
STUDY_LIB := $(B)/libpst-study-$(REAL).a
# the CLI sits at the top of build/ for the default build directory; a build
# in another directory (make B=...) keeps its CLI inside it
ifneq ($(B),build/$(REAL))
CLI ?= $(B)/pst
else ifeq ($(REAL),double)
CLI ?= build/pst
else
CLI ?= build/pst-$(REAL)
endif
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(patsubst tests/%.c,$(B)/tests/%,$(TEST_SRC))
BENCH_BIN := $(B)/bench/bench_capsule $(B)/bench/bench_predict $(B)/bench/bench_knee $(B)/bench/bench_knee_predict $(B)/bench/bench_knee_plan $(B)/bench/bench_knee_calibrate
BENCH_ENV_BIN := $(B)/bench/bench_envelope

.PHONY: all lib cli test bench cortex-m4 clean demo tune sanitize tables
all: lib cli
lib: $(LIB)
cli: $(CLI)

$(B)/obj/%.o: src/%.c $(BUILD_STAMP) $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(ALL_CFLAGS) -c $< -o $@

$(B)/obj/tables/%.o: tables/%.c $(BUILD_STAMP) $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(ALL_CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(B)/study/%.o: study/%.c $(BUILD_STAMP) $(wildcard include/*.h) $(wildcard study/*.h)
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L -c $< -o $@

$(STUDY_LIB): $(STUDY_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(B)/cli/%.o: port/cli/%.c $(BUILD_STAMP) $(wildcard include/*.h) $(wildcard port/cli/*.h) $(wildcard study/*.h)
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L -c $< -o $@

$(CLI): $(CLI_OBJ) $(STUDY_LIB) $(LIB)
	$(CC) $(CFLAGS) $(CLI_OBJ) $(STUDY_LIB) $(LIB) $(LDLIBS) -o $@

# The tests link a second build of the library with the internal invariants
# on (PST_ASSERT_ENABLE=1, pst_config.h): a violated one traps the test.
TEST_LIB := $(B)/libpst-$(REAL)-assert.a
TEST_LIB_OBJ := $(patsubst $(B)/obj/%,$(B)/obj-assert/%,$(LIB_OBJ))
$(B)/obj-assert/%.o: src/%.c $(BUILD_STAMP) $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  CC      $< (asserts)"; $(CC) $(ALL_CFLAGS) -DPST_ASSERT_ENABLE=1 -c $< -o $@
$(B)/obj-assert/tables/%.o: tables/%.c $(BUILD_STAMP) $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  CC      $< (asserts)"; $(CC) $(ALL_CFLAGS) -DPST_ASSERT_ENABLE=1 -c $< -o $@
$(TEST_LIB): $(TEST_LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

# tests may use the study library (population sampler, stepwise, regress)
$(B)/tests/%: tests/%.c tests/check.h $(TEST_LIB) $(STUDY_LIB)
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(TOOL_CFLAGS) -DPST_ASSERT_ENABLE=1 -Itests -Isrc $< $(STUDY_LIB) $(TEST_LIB) $(LDLIBS) -o $@

# Every test binary prints "N passed, N failed"; the script sums them.
# tests/config/test_config.sh builds with the same compiler and flags.
test: $(TEST_BIN) $(CLI)
	@CC="$(CC)" REAL="$(REAL)" PST_LIB="$(LIB)" PST_CFLAGS="$(CFLAGS) $(FP_FLAGS)" PST_LDLIBS="$(LDLIBS)" \
	    sh tests/run_tests.sh "$(REAL)" "$(CLI)" $(TEST_BIN)

HAVE_CALLGRIND := $(shell test -f /usr/include/valgrind/callgrind.h && echo -DPST_HAVE_CALLGRIND)
$(B)/bench/%: benchmarks/%.c benchmarks/bench_util.h $(LIB) $(STUDY_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) $(HAVE_CALLGRIND) -D_POSIX_C_SOURCE=200809L $< $(STUDY_LIB) $(LIB) $(LDLIBS) -o $@

# calibration benchmark: held-out specimens, coverage study, ms per fit
CALIB_BENCH := $(B)/bench/bench_calibrate
$(CALIB_BENCH): benchmarks/bench_calibrate.c $(LIB) $(STUDY_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L $< $(STUDY_LIB) $(LIB) $(LDLIBS) -o $@

# hidden-effect study of pst diagnose: confusion matrix, FDR, held-out gain, ms
DIAG_BENCH := $(B)/bench/bench_diagnose
$(B)/bench/bench_knee_diagnose: benchmarks/knee_diag_cases.h
$(B)/bench/bench_knee_calibrate $(B)/tools/knee_coverage_study $(B)/tests/test_knee_calibrate: benchmarks/knee_rows.h
$(DIAG_BENCH): benchmarks/bench_diagnose.c benchmarks/diag_cases.h $(LIB) $(STUDY_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) -Ibenchmarks -D_POSIX_C_SOURCE=200809L $< $(STUDY_LIB) $(LIB) $(LDLIBS) -o $@

# Wall-clock figures, then instruction counts under callgrind when valgrind is installed.
bench: $(BENCH_BIN) $(CALIB_BENCH) $(BENCH_ENV_BIN) $(DIAG_BENCH)
	@for b in $(BENCH_BIN); do $$b || exit 1; \
	if command -v valgrind >/dev/null 2>&1; then sh benchmarks/instructions.sh $$b; \
	else echo "valgrind not installed: no instruction counts"; fi; done
	$(CALIB_BENCH)
	$(BENCH_ENV_BIN)
	@if command -v valgrind >/dev/null 2>&1; then sh benchmarks/instructions.sh $(BENCH_ENV_BIN); fi
	$(DIAG_BENCH) 100

# Instruction counts over the whole allowed parameter box, corners included
# (benchmarks/bench_box.c; docs/findings.md "Benchmarks"); a few minutes under callgrind.
#   make bench-box [BOX_ARGS="CORNERS UNIFORM EXPENSIVE"]
BOX_ARGS ?= 64 64 8
.PHONY: bench-box
bench-box: $(B)/bench/bench_box
	@if command -v valgrind >/dev/null 2>&1; then sh benchmarks/instructions.sh $(B)/bench/bench_box $(BOX_ARGS); \
	else $(B)/bench/bench_box $(BOX_ARGS); echo "valgrind not installed: no instruction counts"; fi

# Offline geometry search behind the nominal specimen (docs/findings.md "Nominal specimen"):
#   build/double/tools/tune_nominal offset 20 5     (about 2 minutes; ratio for the other reading)
tune: $(B)/tools/tune_nominal
$(B)/tools/%: tools/%.c $(LIB) $(STUDY_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L $< $(STUDY_LIB) $(LIB) $(LDLIBS) -o $@

# Regenerate the const tables (docs/findings.md "Shape model and regression"): shape model, then the
# regression trained on the library that contains it. Double build; CI checks
# the result is byte-identical to the committed files.
tables:
	$(MAKE) REAL=double B=build/double build/double/tools/gen_shape
	build/double/tools/gen_shape --synthetic --out tables/shape_modes.c
	$(MAKE) REAL=double B=build/double build/double/tools/gen_regression
	build/double/tools/gen_regression --out tables/regression.c
	$(MAKE) REAL=double B=build/double build/double/tools/gen_knee
	build/double/tools/gen_knee tables/knee_anchor/ligaments.csv tables/knee_anchor/implant.csv tables/knee_designs.csv \
	    tables/knee_adl/gait.csv tables/knee_adl/stair_descent.csv tables/knee_adl/sit_to_stand.csv >tables/knee_anchor.c
	$(MAKE) REAL=double B=build/double build/double/tools/gen_knee_regression
	build/double/tools/gen_knee_regression --out tables/knee_regression.c

# The knee's instant-calibration study (docs/knee-calibration.md "Instant calibration"): which
# protocol subsets keep accuracy on held-out knees, with equivalence margins (about 10 s).
.PHONY: knee-predict-study
knee-predict-study:
	$(MAKE) REAL=double B=build/double build/double/tools/knee_predict_study
	build/double/tools/knee_predict_study

# Coverage of the knee calibration's 95 % intervals on hidden knees (docs/knee-calibration.md
# "Coverage"; about a minute): make knee-coverage-study [COVERAGE_ARGS="--offsets"]
.PHONY: knee-coverage-study
knee-coverage-study:
	$(MAKE) REAL=double B=build/double build/double/tools/knee_coverage_study
	build/double/tools/knee_coverage_study $(COVERAGE_ARGS)

demo: $(CLI)
	./$(CLI) demo

# Cortex-M4F: hard float, single precision, the library only.
ARM_CC ?= arm-none-eabi-gcc
ARM_FLAGS := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -fno-math-errno \
             -ffunction-sections -fdata-sections -DPST_REAL_FLOAT $(FP_FLAGS)
M4 := build/cortex-m4
M4_OBJ := $(patsubst src/%.c,$(M4)/obj/%.o,$(LIB_SRC)) $(patsubst tables/%.c,$(M4)/obj/tables/%.o,$(TABLE_SRC))
$(M4)/obj/%.o: src/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  ARM-CC  $<"; $(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Isrc -Itables $(ARM_FLAGS) -c $< -o $@
$(M4)/obj/tables/%.o: tables/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  ARM-CC  $<"; $(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Isrc -Itables $(ARM_FLAGS) -c $< -o $@
$(M4)/libpst-float.a: $(M4_OBJ)
	@rm -f $@
	arm-none-eabi-ar rcs $@ $^
cortex-m4: $(M4)/libpst-float.a
	arm-none-eabi-size -t $(M4)/libpst-float.a

# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer, no recovery.
SAN := -fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer
sanitize:
	$(MAKE) B=build/san-$(REAL) CFLAGS="-O1 -g $(SAN)" LDLIBS="-lm $(SAN)" CLI=build/san-$(REAL)/pst test

# ---- shared library, install, single-file build, integration checks ----
#   make shared                      build/$(REAL)/libpst-$(REAL).so.$(VERSION) (+ soname links)
#   make install PREFIX=/opt/pst     headers in include/pst/, static + shared library, pst-$(REAL).pc
#   make uninstall PREFIX=/opt/pst   removes what install put there (headers once no precision is left)
#   make single                      build/pst_single.c: all of src/ in one file (tools/amalgamate.py)
#   make integration                 install/pkg-config, single-file, ctypes, guide and docs checks
#   make check-docs                  docs/reference.md covers every name in include/*.h
.PHONY: shared install uninstall single integration check-docs
VERSION := $(shell sed -n 's/^\#define PST_VERSION_STRING "\(.*\)"/\1/p' include/pst_version.h)
SOVERSION := $(firstword $(subst ., ,$(VERSION)))
SONAME := libpst-$(REAL).so.$(SOVERSION)
SHLIB := $(B)/libpst-$(REAL).so.$(VERSION)
PIC_OBJ := $(patsubst src/%.c,$(B)/pic/%.o,$(LIB_SRC)) $(patsubst tables/%.c,$(B)/pic/tables/%.o,$(TABLE_SRC))
PUB_H := $(wildcard include/*.h)

$(B)/pic/%.o: src/%.c $(BUILD_STAMP) $(PUB_H) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  CC-PIC  $<"; $(CC) $(ALL_CFLAGS) -fPIC -c $< -o $@
$(B)/pic/tables/%.o: tables/%.c $(BUILD_STAMP) $(PUB_H) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  CC-PIC  $<"; $(CC) $(ALL_CFLAGS) -fPIC -c $< -o $@

$(SHLIB): $(PIC_OBJ)
	$(CC) $(CFLAGS) -shared -Wl,-soname,$(SONAME) $^ -lm -o $@
	ln -sf $(notdir $(SHLIB)) $(B)/$(SONAME)
	ln -sf $(SONAME) $(B)/libpst-$(REAL).so
shared: $(SHLIB)

PREFIX ?= /usr/local
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
I_LIB := $(DESTDIR)$(LIBDIR)
I_INC := $(DESTDIR)$(INCLUDEDIR)/pst
I_PC := $(DESTDIR)$(PKGCONFIGDIR)
OTHER_REAL := $(if $(filter float,$(REAL)),double,float)

install: $(LIB) $(SHLIB)
	install -d $(I_INC) $(I_LIB) $(I_PC)
	install -m 644 $(PUB_H) $(I_INC)/
	install -m 644 $(LIB) $(I_LIB)/
	install -m 755 $(SHLIB) $(I_LIB)/
	ln -sf $(notdir $(SHLIB)) $(I_LIB)/$(SONAME)
	ln -sf $(SONAME) $(I_LIB)/libpst-$(REAL).so
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' \
	    -e 's|@REAL@|$(REAL)|g' -e 's|@VERSION@|$(VERSION)|' -e 's|@REALDEF@|$(if $(REALDEF), $(REALDEF),)|' \
	    tools/pst.pc.in > $(I_PC)/pst-$(REAL).pc
	chmod 644 $(I_PC)/pst-$(REAL).pc

uninstall:
	rm -f $(I_LIB)/libpst-$(REAL).a $(I_LIB)/libpst-$(REAL).so $(I_LIB)/$(SONAME) \
	      $(I_LIB)/libpst-$(REAL).so.$(VERSION) $(I_PC)/pst-$(REAL).pc
	@if [ ! -f $(I_PC)/pst-$(OTHER_REAL).pc ]; then \
	    echo "removing the headers in $(I_INC)"; rm -f $(addprefix $(I_INC)/,$(notdir $(PUB_H))); rmdir $(I_INC) 2>/dev/null || true; \
	else echo "pst-$(OTHER_REAL) still installed: headers kept"; fi

# one .c with every module, for projects that drop sources in (needs python3)
single: build/pst_single.c
build/pst_single.c: $(LIB_SRC) $(LIB_HDR) tools/amalgamate.py
	python3 tools/amalgamate.py -o $@

# user-side checks: install + pkg-config, single-file, ctypes, guide, docs (README "Installing and linking")
$(B)/integration/probe: tests/integration/probe.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) $< $(LIB) $(LDLIBS) -o $@
integration: $(LIB) $(SHLIB) $(B)/integration/probe
	@CC="$(CC)" MAKE="$(MAKE)" sh tests/integration/run.sh "$(REAL)" "$(SHLIB)" "$(B)/integration/probe"

check-docs:
	python3 tools/check_docs.py

# the layering of docs/architecture.md and the size of every library function
.PHONY: check-layers
check-layers:
	python3 tools/check_layers.py
	python3 tools/check_functions.py $(LIB_SRC)

# Cortex-M4F firmware example: make firmware, make firmware-run (qemu)
include port/firmware/firmware.mk

# ---- end of shared library, install, single-file build, integration checks ----

clean:
	rm -rf build

# ---- firmware trust (fuzz, memcheck, cppcheck, coverage, stack, size,
# cortex-m0plus, qemu-test, determinism); kept in its own file.
include mk/trust.mk

# ---- examples, CLI install ----
#   make examples      build/$(REAL)/examples/firmware_decision and tablet_calibrate (examples/)
#   make examples-run  build and run both (the tablet one on its built-in points)
#   make install       also installs the CLI as $(PREFIX)/bin/pst (install-cli)
.PHONY: examples examples-run install-cli
EXAMPLE_BIN := $(patsubst examples/%.c,$(B)/examples/%,$(wildcard examples/*.c))
$(B)/examples/%: examples/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Wno-missing-prototypes $< $(LIB) $(LDLIBS) -o $@
examples: $(EXAMPLE_BIN)
examples-run: examples
	$(B)/examples/firmware_decision
	$(B)/examples/tablet_calibrate --builtin
BINDIR ?= $(PREFIX)/bin
install-cli: $(CLI)
	install -d $(DESTDIR)$(BINDIR)
	install -m 755 $(CLI) $(DESTDIR)$(BINDIR)/$(notdir $(CLI))
install: install-cli
# make test builds the examples; tests/run_tests.sh runs them
test: examples

# the stdlib-only Python binding (bindings/python), this precision's shared library
#   make binding-test          regenerate-check + the binding's checks (make REAL=float binding-test too)
.PHONY: binding-test
binding-test: $(SHLIB)
	PST_LIB=$(SHLIB) python3 bindings/python/test_binding.py
.PHONY: uninstall-cli
uninstall-cli:
	rm -f $(DESTDIR)$(BINDIR)/$(notdir $(CLI))
	@rmdir $(DESTDIR)$(BINDIR) 2>/dev/null || true
uninstall: uninstall-cli
