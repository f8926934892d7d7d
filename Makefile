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
ALL_CFLAGS := $(WARN) $(REALDEF) -Iinclude -Itables $(CFLAGS)
TOOL_CFLAGS := -std=c99 -Wall -Wextra -Wpedantic -Werror -Wvla $(REALDEF) -Iinclude -Iport/cli $(CFLAGS)
LDLIBS := -lm

B ?= build/$(REAL)
LIB := $(B)/libpst-$(REAL).a
LIB_SRC := $(wildcard src/*.c)
TABLE_SRC := tables/shape_modes.c tables/regression.c
LIB_OBJ := $(patsubst src/%.c,$(B)/obj/%.o,$(LIB_SRC)) $(patsubst tables/%.c,$(B)/obj/tables/%.o,$(TABLE_SRC))
CLI_SRC := $(wildcard port/cli/*.c)
CLI_OBJ := $(patsubst port/cli/%.c,$(B)/cli/%.o,$(CLI_SRC))
ifeq ($(REAL),double)
CLI ?= build/pst
else
CLI ?= build/pst-$(REAL)
endif
TOOL_OBJ := $(B)/cli/population.o $(B)/cli/cli_util.o $(B)/cli/stepwise.o $(B)/cli/regress.o
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(patsubst tests/%.c,$(B)/tests/%,$(TEST_SRC))
BENCH_BIN := $(B)/bench/bench_capsule $(B)/bench/bench_predict

.PHONY: all lib cli test bench cortex-m4 clean demo tune sanitize tables
all: lib cli
lib: $(LIB)
cli: $(CLI)

$(B)/obj/%.o: src/%.c $(wildcard include/*.h) src/pst_internal.h
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(ALL_CFLAGS) -c $< -o $@

$(B)/obj/tables/%.o: tables/%.c $(wildcard include/*.h) tables/pst_tables.h
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(ALL_CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(B)/cli/%.o: port/cli/%.c $(wildcard include/*.h) $(wildcard port/cli/*.h)
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L -c $< -o $@

$(CLI): $(CLI_OBJ) $(LIB)
	$(CC) $(CFLAGS) $(CLI_OBJ) $(LIB) $(LDLIBS) -o $@

# tests may use the CLI's offline modules (population sampler, stepwise, regress; no main)
$(B)/tests/%: tests/%.c tests/check.h $(LIB) $(TOOL_OBJ)
	@mkdir -p $(dir $@)
	@echo "  CC      $<"; $(CC) $(TOOL_CFLAGS) -Itests $< $(TOOL_OBJ) $(LIB) $(LDLIBS) -o $@

# Every test binary prints "N passed, N failed"; the script sums them.
test: $(TEST_BIN) $(CLI)
	@sh tests/run_tests.sh "$(REAL)" "$(CLI)" $(TEST_BIN)

HAVE_CALLGRIND := $(shell test -f /usr/include/valgrind/callgrind.h && echo -DPST_HAVE_CALLGRIND)
$(B)/bench/%: benchmarks/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) $(HAVE_CALLGRIND) -D_POSIX_C_SOURCE=200809L $< $(LIB) $(LDLIBS) -o $@

# calibration targets (issue 5): held-out specimens, coverage study, ms per fit
CALIB_BENCH := $(B)/bench/bench_calibrate
$(CALIB_BENCH): benchmarks/bench_calibrate.c $(LIB) $(B)/cli/population.o
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L $< $(B)/cli/population.o $(LIB) $(LDLIBS) -o $@

# hidden-effect study of pst diagnose (issue 6): confusion matrix, FDR, held-out gain, ms
DIAG_BENCH := $(B)/bench/bench_diagnose
$(DIAG_BENCH): benchmarks/bench_diagnose.c benchmarks/diag_cases.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) -Ibenchmarks -D_POSIX_C_SOURCE=200809L $< $(LIB) $(LDLIBS) -o $@

# Wall-clock figures, then instruction counts under callgrind when valgrind is installed.
bench: $(BENCH_BIN) $(CALIB_BENCH) $(DIAG_BENCH)
	@for b in $(BENCH_BIN); do $$b || exit 1; \
	if command -v valgrind >/dev/null 2>&1; then sh benchmarks/instructions.sh $$b; \
	else echo "valgrind not installed: no instruction counts"; fi; done
	$(CALIB_BENCH)
	$(DIAG_BENCH) 100

# Offline geometry search behind the nominal specimen (README "Nominal specimen"):
#   build/double/tools/tune_nominal offset 20 5     (about 2 minutes; ratio for the other reading)
tune: $(B)/tools/tune_nominal
$(B)/tools/%: tools/%.c $(LIB) $(TOOL_OBJ)
	@mkdir -p $(dir $@)
	$(CC) $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L $< $(TOOL_OBJ) $(LIB) $(LDLIBS) -o $@

# Regenerate the const tables (README "Tables"): shape model, then the
# regression trained on the library that contains it. Double build; CI checks
# the result is byte-identical to the committed files.
tables:
	$(MAKE) REAL=double B=build/double build/double/tools/gen_shape
	build/double/tools/gen_shape --synthetic --out tables/shape_modes.c
	$(MAKE) REAL=double B=build/double build/double/tools/gen_regression
	build/double/tools/gen_regression --out tables/regression.c

demo: $(CLI)
	./$(CLI) demo

# Cortex-M4F: hard float, single precision, the library only.
ARM_CC ?= arm-none-eabi-gcc
ARM_FLAGS := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os \
             -ffunction-sections -fdata-sections -DPST_REAL_FLOAT
M4 := build/cortex-m4
M4_OBJ := $(patsubst src/%.c,$(M4)/obj/%.o,$(LIB_SRC)) $(patsubst tables/%.c,$(M4)/obj/tables/%.o,$(TABLE_SRC))
$(M4)/obj/%.o: src/%.c $(wildcard include/*.h) src/pst_internal.h
	@mkdir -p $(dir $@)
	@echo "  ARM-CC  $<"; $(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Itables $(ARM_FLAGS) -c $< -o $@
$(M4)/obj/tables/%.o: tables/%.c $(wildcard include/*.h) tables/pst_tables.h
	@mkdir -p $(dir $@)
	@echo "  ARM-CC  $<"; $(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Itables $(ARM_FLAGS) -c $< -o $@
$(M4)/libpst-float.a: $(M4_OBJ)
	@rm -f $@
	arm-none-eabi-ar rcs $@ $^
cortex-m4: $(M4)/libpst-float.a
	arm-none-eabi-size -t $(M4)/libpst-float.a

# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer, no recovery.
SAN := -fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer
sanitize:
	$(MAKE) B=build/san-$(REAL) CFLAGS="-O1 -g $(SAN)" LDLIBS="-lm $(SAN)" CLI=build/san-$(REAL)/pst test

clean:
	rm -rf build
