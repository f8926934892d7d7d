# SPDX-License-Identifier: BSD-3-Clause
# mk/trust.mk - firmware trust (docs/findings.md "Firmware trust"): fuzzing, memcheck, cppcheck,
# coverage, stack and size bounds, extra targets, determinism. Included at the
# end of the Makefile; everything here picks up src/*.c, tests/fuzz/fuzz_*.c
# and the public headers by wildcard, so new modules and parsers need no edit.
#   make fuzz FUZZ_SECONDS=N   each libFuzzer harness for N s (clang)
#   make fuzz-coverage         src/ lines each harness reaches on replay (gcov)
#   make memcheck              test binaries under valgrind memcheck
#   make cppcheck              cppcheck (warning/style/portability) + MISRA addon report
#   make coverage              line + branch coverage of src/ per module (gcov), uncovered branches listed
#   make stack                 worst call-path stack per public function, host and Cortex-M4F
#   make size                  flash / RAM per module, Cortex-M4F
#   make cortex-m0plus         soft-float Cortex-M0+ cross-build
#   make qemu-test             core tests on an emulated Cortex-M4F (qemu mps2-an386)
#   make determinism           -O0, -O2, FMA -march, gcc, clang: bit-identical; float against double
#   make faultinject           every allocation / stdio failure point of the CLI commands

.PHONY: fuzz fuzz-build memcheck memcheck-run cppcheck coverage stack size cortex-m0plus qemu-test \
        determinism callgraph-check faultinject fuzz-coverage

# ---- fuzzing -----------------------------------------------------------------
# tests/fuzz/fuzz_NAME.c defines LLVMFuzzerTestOneInput; its seeds are in
# tests/fuzz/corpus/NAME/. It may use any CLI module (all of port/cli but main)
# and the study library (study/) they build on.
FUZZ_SRC := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_NAMES := $(patsubst tests/fuzz/fuzz_%.c,%,$(FUZZ_SRC))
CLI_LIB_SRC := $(filter-out port/cli/pst_main.c,$(CLI_SRC))
CLI_LIB_OBJ := $(patsubst port/cli/%.c,$(B)/cli/%.o,$(CLI_LIB_SRC))
FUZZ_REPLAY_BIN := $(patsubst %,$(B)/fuzz/replay_%,$(FUZZ_NAMES))

# make test replays every corpus with a plain driver (any compiler)
TEST_BIN += $(FUZZ_REPLAY_BIN)
test: $(FUZZ_REPLAY_BIN)

# A harness may include fuzz_util.h, another harness (fuzz_diagnose.c) or
# pst_main.c (fuzz_cli.c, main renamed).
FUZZ_DEPS := $(wildcard tests/fuzz/*.h tests/fuzz/fuzz_*.c) port/cli/pst_main.c $(wildcard port/cli/*.h)
$(B)/fuzz/replay_%: tests/fuzz/fuzz_%.c tests/fuzz/replay_main.c $(FUZZ_DEPS) $(TEST_LIB) $(CLI_LIB_OBJ) $(STUDY_LIB)
	@mkdir -p $(dir $@)
	@echo "  CC      $< (replay)"; $(CC) $(TOOL_CFLAGS) -Iport/cli -D_POSIX_C_SOURCE=200809L \
	    -DFUZZ_NAME='"$*"' -DFUZZ_CORPUS='"tests/fuzz/corpus/$*"' $< tests/fuzz/replay_main.c \
	    $(CLI_LIB_OBJ) $(STUDY_LIB) $(TEST_LIB) $(LDLIBS) -o $@

FUZZ_SECONDS ?= 60
# Harnesses that call the library only (fuzz_util.h): linked without the CLI
# and the study library, so that libFuzzer's PC count is the library's.
FUZZ_LIB_ONLY := numeric metrics predict envelope calibrate diagnose knee
FUZZ_CC ?= clang
# A fast mode without the sanitizers (the harnesses' own contract checks
# still abort): make fuzz FZ=build/fuzz-fast FUZZ_SAN=-fsanitize=fuzzer FUZZ_OPT=-O2
FUZZ_OPT ?= -O1
FUZZ_SAN ?= -fsanitize=fuzzer,address,undefined,float-divide-by-zero,float-cast-overflow \
            -fno-sanitize-recover=all
# the library as single-command builds see it: src/ plus the generated tables
LIB_ALL_SRC := $(LIB_SRC) $(TABLE_SRC)
FZ ?= build/fuzz-$(REAL)
FUZZ_BIN := $(patsubst %,$(FZ)/fuzz_%,$(FUZZ_NAMES))
$(FZ)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_DEPS) $(LIB_ALL_SRC) $(CLI_LIB_SRC) $(STUDY_SRC) $(wildcard include/*.h) \
              $(wildcard port/cli/*.h) $(wildcard study/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) -std=c99 -g $(FUZZ_OPT) $(FP_FLAGS) -DPST_ASSERT_ENABLE=1 $(REALDEF) -D_POSIX_C_SOURCE=200809L -Iinclude -Isrc -Itables -Iport/cli -Istudy \
	    $(FUZZ_SAN) $< $(LIB_ALL_SRC) $(if $(filter $*,$(FUZZ_LIB_ONLY)),,$(CLI_LIB_SRC) $(STUDY_SRC)) -lm -o $@
fuzz-build: $(FUZZ_BIN)
# New inputs go to build/fuzz-REAL/corpus-NAME; the committed seeds are read only.
fuzz: $(FUZZ_BIN)
	@for n in $(FUZZ_NAMES); do \
	    mkdir -p $(FZ)/corpus-$$n; \
	    echo "== fuzz $$n ($(REAL)) for $(FUZZ_SECONDS) s"; \
	    $(FZ)/fuzz_$$n -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -print_final_stats=1 -artifact_prefix=$(FZ)/ \
	        -close_fd_mask=2 $(FZ)/corpus-$$n tests/fuzz/corpus/$$n > $(FZ)/$$n.log 2>&1 \
	        || { tail -n 60 $(FZ)/$$n.log; exit 1; }; \
	    grep -E 'stat::(number_of_executed_units|average_exec_per_sec)' $(FZ)/$$n.log \
	        | sed "s/^/  $$n /"; \
	done

# Lines of src/ each harness reaches on replay (gcov), over the committed
# seeds and what make fuzz added in build/fuzz-REAL/corpus-NAME.
FCOV := build/fuzzcov-$(REAL)
fuzz-coverage:
	@$(MAKE) --no-print-directory B=$(FCOV) CC=gcc OPT=-O0 CFLAGS="-O0 -g --coverage" \
	    LDLIBS="-lm --coverage" CLI=$(FCOV)/pst $(patsubst %,$(FCOV)/fuzz/replay_%,$(FUZZ_NAMES)) > $(FCOV).log 2>&1 \
	    || { tail -n 30 $(FCOV).log; exit 1; }
	python3 tests/fuzz/coverage.py $(FCOV) $(FUZZ_NAMES) --extra $(FZ)

# ---- fault injection ------------------------------------------------------------
# tests/faultinject/fi_shim.c (LD_PRELOAD, glibc) fails the Nth allocation or
# stdio call; tests/faultinject/run.sh runs each CLI command once per failure
# point: exit 0 with identical output, or a clean failure (message, no partial
# output). make test runs the quick set (test_faultinject), make faultinject all.
# The shim is built without the build's CFLAGS (no sanitizer, no coverage).
FI := $(B)/faultinject
$(FI)/fi_shim.so: tests/faultinject/fi_shim.c
	@mkdir -p $(dir $@)
	@echo "  CC      $< (LD_PRELOAD shim)"; $(CC) -std=gnu99 -Wall -Wextra -Werror -O2 -fPIC -shared $< -o $@ -ldl
$(FI)/test_faultinject: tests/faultinject/run.sh $(FI)/fi_shim.so $(CLI)
	@printf '#!/bin/sh\nexec sh tests/faultinject/run.sh %s %s %s quick\n' $(CLI) $(FI)/fi_shim.so $(FI)/quick > $@
	@chmod +x $@
TEST_BIN += $(FI)/test_faultinject
test: $(FI)/test_faultinject
# the two halves of the command list side by side (lane b: diagnose and the
# slower calibrate, gen_knee), each in its own directory; both must pass
faultinject: $(FI)/fi_shim.so $(CLI) $(B)/tools/gen_knee
	@FI_GEN_KNEE=$(B)/tools/gen_knee sh tests/faultinject/run.sh $(CLI) $(FI)/fi_shim.so $(FI)/full-a full a \
	    > $(FI)/full-a.log 2>&1 & a=$$!; \
	FI_GEN_KNEE=$(B)/tools/gen_knee sh tests/faultinject/run.sh $(CLI) $(FI)/fi_shim.so $(FI)/full-b full b \
	    > $(FI)/full-b.log 2>&1; rb=$$?; wait $$a; ra=$$?; cat $(FI)/full-a.log $(FI)/full-b.log; \
	[ $$ra -eq 0 ] && [ $$rb -eq 0 ]

# ---- valgrind memcheck ---------------------------------------------------------
# Every test binary but test_diagnose (incl. the corpus replays) and a few CLI runs; any error or leak fails.
# Built with gcc in its own tree: valgrind 3.19 cannot read clang 14's DWARF 5.
# the test binaries run side by side, one valgrind per core (xargs stops at the first failure)
MEMCHECK_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
VALGRIND := valgrind --quiet --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=all
memcheck:
	@$(MAKE) --no-print-directory B=build/mc-$(REAL) CC=gcc CLI=build/mc-$(REAL)/pst memcheck-run
# test_diagnose and test_knee_diagnose (hundreds of calibrations, minutes under valgrind) are left to
# make sanitize (ASan + UBSan, both precisions) to keep CI short.
memcheck-run: $(TEST_BIN) $(CLI)
	@printf '%s\n' $(filter-out %/test_diagnose %/test_knee_diagnose %/test_faultinject,$(TEST_BIN)) | \
	    xargs -P $(MEMCHECK_JOBS) -I{} sh -c '$(VALGRIND) {} > {}.memcheck.log 2>&1 \
	        || { echo "  memcheck {} FAIL"; cat {}.memcheck.log; exit 255; }; \
	        printf "  memcheck %-62s%s\n" {} "$$(tail -n 1 {}.memcheck.log)"'
	@set -e; for args in "params" "laxity --params tests/fuzz/corpus/params/bom_crlf.csv" \
	            "curve --dof er --flexion 30 --torques 1:5:1" \
	            "recruit --dof ir --flexion 90 --torque 5" "population --trials 8"; do \
	    printf '  memcheck %-62s' "pst $$args"; $(VALGRIND) ./$(CLI) $$args > /dev/null 2> $(B)/memcheck.log \
	        || { echo FAIL; cat $(B)/memcheck.log; exit 1; }; echo clean; \
	done; echo "memcheck: clean"

# ---- cppcheck ------------------------------------------------------------------
# The library with every check but the information class; --error-exitcode makes
# any finding fail. Then the MISRA C:2012 addon over src/: its findings are
# counted per rule and compared with the deviation list docs/misra-deviations.md
# (a rule not listed there, or one whose count exceeds its recorded Count,
# fails the target).
CPPCHECK := cppcheck --quiet --std=c99 --enable=warning,style,performance,portability \
            --inline-suppr --error-exitcode=1 -Iinclude -Isrc -Itables -UPST_USER_CONFIG_FILE \
            -DINT_MAX=2147483647 # cppcheck reads no system header: the #error checks need INT_MAX
# Style findings in the CLI and the study library that are judgement calls
# (variable scope in C89-style declarations; a sizeof comparison that is
# constant per configuration).
CPPCHECK_CLI_SUPPRESS := --suppress=variableScope:port/cli/* --suppress=variableScope:study/* \
                         --suppress=duplicateExpression:study/population.c
cppcheck:
	$(CPPCHECK) -UPST_REAL_FLOAT src/
	$(CPPCHECK) -DPST_REAL_FLOAT src/
	$(CPPCHECK) -UPST_REAL_FLOAT -Iport/cli -Istudy $(CPPCHECK_CLI_SUPPRESS) port/cli/ study/ tests/fuzz/
	python3 tools/misra_check.py docs/misra-deviations.md $(LIB_SRC)
	@echo "cppcheck: clean"

# ---- coverage ------------------------------------------------------------------
# gcc --coverage build of the test suite; gcov alone (no lcov) reports lines and
# branches of src/ per module and file (tools/coverage_report.py), and fails
# on a branch the tests do not take that tests/coverage/uncovered-branches.txt
# does not list with its reason. After adding tests, or to record a reason:
#   make coverage COVERAGE_WRITE=--write   (rewrites the list, keeping reasons)
# genhtml, when installed, is not used: the report is text.
COV := build/cov-$(REAL)
COV_LIST := tests/coverage/uncovered-branches-$(REAL).txt
COVERAGE_WRITE ?=
coverage:
	rm -rf $(COV)
	$(MAKE) --no-print-directory B=$(COV) CC=gcc OPT=-O0 CFLAGS="-O0 -g --coverage" \
	    LDLIBS="-lm --coverage" CLI=$(COV)/pst test > $(COV).log 2>&1 || { tail -n 30 $(COV).log; exit 1; }
	@tail -n 1 $(COV).log
	@python3 tools/coverage_report.py $(COV_LIST) $(COV)/obj $(COV)/obj-assert $(COVERAGE_WRITE) > $(COV)/coverage.txt; \
	    rc=$$?; cat $(COV)/coverage.txt; exit $$rc

# ---- static bounds: no recursion, stack per public function, size ---------------
# gcc writes NAME.su (own frame) and NAME.ci (call graph with frames) beside
# each object; tools/callgraph.py merges them. Host: the build's precision at
# -O2; target: the Cortex-M4F float build (-Os), with newlib's libm frames
# estimated from its disassembly.
SU_FLAGS := -fstack-usage -fcallgraph-info=su
# Gate on the firmware target (Cortex-M4F, float): 3.5 KiB with at least
# 512 B of it to spare (make stack fails above 3072 B). The aim is 2 KiB;
# pst_diagnose (a calibration inside a diagnosis, a console-side call),
# pst_knee_laxity_eval and pst_calibrate exceed it, each including ~330 B
# estimated for newlib sinf's large-argument reduction path (docs/findings.md
# "Firmware trust"). The host build is gated at twice the limit (double reals,
# x86-64 frames).
STACK_LIMIT ?= 3584
STACK_MARGIN ?= 512
STACK_LIMIT_HOST ?= 7168
SH := build/stack-host-$(REAL)
SH_OBJ := $(patsubst src/%.c,$(SH)/%.o,$(LIB_SRC))
$(SH)/%.o: src/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@$(CC) $(WARN) $(REALDEF) -Iinclude -Isrc -Itables -O2 $(FP_FLAGS) $(SU_FLAGS) -c $< -o $@
SM4 := build/stack-m4
SM4_OBJ := $(patsubst src/%.c,$(SM4)/%.o,$(LIB_SRC))
$(SM4)/%.o: src/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@$(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Isrc -Itables $(ARM_FLAGS) $(SU_FLAGS) -c $< -o $@
M4_LIBM := $(shell $(ARM_CC) $(filter -m%,$(ARM_FLAGS)) -print-file-name=libm.a 2>/dev/null)
M4_LIBC := $(shell $(ARM_CC) $(filter -m%,$(ARM_FLAGS)) -print-file-name=libc.a 2>/dev/null)

# CI gate: fails on recursion, dynamic frames or indirect calls, host and target.
callgraph-check: $(SH_OBJ) $(SM4_OBJ)
	python3 tools/callgraph.py --no-recursion --title "host $(REAL)" $(SH_OBJ:.o=.ci)
	python3 tools/callgraph.py --no-recursion --title "cortex-m4f float" $(SM4_OBJ:.o=.ci)

stack: $(SH_OBJ) $(SM4_OBJ)
	python3 tools/callgraph.py --limit $(STACK_LIMIT_HOST) --title "host x86-64 $(REAL) -O2" $(SH_OBJ:.o=.ci)
	python3 tools/callgraph.py --limit $(STACK_LIMIT) --margin $(STACK_MARGIN) --title "Cortex-M4F float -Os" \
	    --objdump arm-none-eabi-objdump --archive $(M4_LIBM) --archive $(M4_LIBC) $(SM4_OBJ:.o=.ci)

# Flash = text + data, RAM = data + bss, per module of the Cortex-M4F library.
# Flash budgets per firmware build, as a linker keeps only what is called: a
# hip navigation console (core, hip, prediction, ABI, shape and regression
# tables) in 96 KiB; a knee console (core, knee, its table) in 32 KiB, and with
# the instant ligament calibration (its model, prediction and regression table)
# in 56 KiB; the whole archive (both joints, with calibration, diagnosis and the
# knee's balancing plan, console-side) in 192 KiB (176 KiB until the hip
# diagnosis's geometry candidate and the knee calibration's attachment offsets:
# the whole archive is a console-side build; the firmware sets keep theirs).
# The hip console calls no least-squares solver: the core's LM, LU and
# least-squares linear algebra objects (the calibrations' and the advice's;
# the shape fit's Jacobi is eigen.c) are left out of its set, and the size
# target checks that nothing in the set references them.
SIZE_HIP_UNCALLED := $(M4)/obj/core/lm.o $(M4)/obj/core/lu.o $(M4)/obj/core/linalg.o
SIZE_HIP := $(filter-out $(SIZE_HIP_UNCALLED),$(filter $(M4)/obj/core/% $(M4)/obj/hip/% $(M4)/obj/infer/predict.o \
              $(M4)/obj/abi.o $(M4)/obj/tables/shape_modes.o $(M4)/obj/tables/regression.o,$(M4_OBJ)))
SIZE_KNEE := $(filter $(M4)/obj/core/% $(M4)/obj/knee/% $(M4)/obj/tables/knee_anchor.o,$(M4_OBJ))
SIZE_KNEE_PREDICT := $(SIZE_KNEE) $(filter $(M4)/obj/infer/knee_model.o $(M4)/obj/infer/knee_predict.o \
                       $(M4)/obj/tables/knee_regression.o,$(M4_OBJ))
size: $(M4)/libpst-float.a
	@arm-none-eabi-size -t $(M4)/libpst-float.a | awk 'NR == 1 { printf "%-14s %8s %8s %8s %8s\n", "module (M4F)", "text", "data", "bss", "flash"; next } \
	    { name = ($$6 == "(TOTALS)") ? "total" : $$6; sub(/.*\//, "", name); \
	      printf "%-14s %8d %8d %8d %8d   RAM %d\n", name, $$1, $$2, $$3, $$1 + $$2, $$2 + $$3 }'
	@defs=$$(arm-none-eabi-nm --defined-only -g $(SIZE_HIP_UNCALLED) | awk 'NF == 3 { print $$3 }'); \
	for s in $$defs; do if arm-none-eabi-nm -u $(SIZE_HIP) | grep -qw "$$s"; then \
	    echo "FAIL: the hip console set references $$s, left out of its size"; exit 1; fi; done
	@arm-none-eabi-size -t $(SIZE_HIP) | awk '/TOTALS/ { f = $$1 + $$2; printf "hip console set: flash %d bytes (%.1f KiB) of its 96 KiB budget\n", f, f / 1024; if (f > 98304) exit 1 }'
	@arm-none-eabi-size -t $(SIZE_KNEE) | awk '/TOTALS/ { f = $$1 + $$2; printf "knee console set: flash %d bytes (%.1f KiB) of its 32 KiB budget\n", f, f / 1024; if (f > 32768) exit 1 }'
	@arm-none-eabi-size -t $(SIZE_KNEE_PREDICT) | awk '/TOTALS/ { f = $$1 + $$2; printf "knee console set with instant calibration: flash %d bytes (%.1f KiB) of its 56 KiB budget\n", f, f / 1024; if (f > 57344) exit 1 }'
	@arm-none-eabi-size -t $(M4)/libpst-float.a | awk '/TOTALS/ { f = $$1 + $$2; printf "flash %d bytes (%.1f KiB) of the 192 KiB budget of the whole library, static RAM %d bytes; libm not included (see make qemu-test for a linked image)\n", f, f / 1024, $$2 + $$3; if (f > 196608) exit 1 }'

# ---- soft-float core -------------------------------------------------------------
# Cortex-M0+ (ARMv6-M, no FPU): float and double library, size printed.
M0_FLAGS := -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft -Os -ffunction-sections -fdata-sections $(FP_FLAGS)
M0 := build/cortex-m0plus
$(M0)/float/%.o: src/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  M0+-CC  $< (float)"; $(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Isrc -Itables $(M0_FLAGS) -DPST_REAL_FLOAT -c $< -o $@
$(M0)/double/%.o: src/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  M0+-CC  $< (double)"; $(ARM_CC) $(WARN) -Iinclude -Isrc -Itables $(M0_FLAGS) -c $< -o $@
$(M0)/float/tables/%.o: tables/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  M0+-CC  $< (float)"; $(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Isrc -Itables $(M0_FLAGS) -DPST_REAL_FLOAT -c $< -o $@
$(M0)/double/tables/%.o: tables/%.c $(wildcard include/*.h) $(LIB_HDR)
	@mkdir -p $(dir $@)
	@echo "  M0+-CC  $< (double)"; $(ARM_CC) $(WARN) -Iinclude -Isrc -Itables $(M0_FLAGS) -c $< -o $@
$(M0)/libpst-float.a: $(patsubst src/%.c,$(M0)/float/%.o,$(LIB_SRC)) $(patsubst tables/%.c,$(M0)/float/tables/%.o,$(TABLE_SRC))
	@rm -f $@; arm-none-eabi-ar rcs $@ $^
$(M0)/libpst-double.a: $(patsubst src/%.c,$(M0)/double/%.o,$(LIB_SRC)) $(patsubst tables/%.c,$(M0)/double/tables/%.o,$(TABLE_SRC))
	@rm -f $@; arm-none-eabi-ar rcs $@ $^
cortex-m0plus: $(M0)/libpst-float.a $(M0)/libpst-double.a
	arm-none-eabi-size -t $(M0)/libpst-float.a | tail -n 1
	arm-none-eabi-size -t $(M0)/libpst-double.a | tail -n 1

# ---- determinism -------------------------------------------------------------------
# tests/determinism/metrics_dump.c prints metrics, loads, predictions, shape,
# manoeuvres, envelope map, a calibration and the knee protocol at full
# precision. Built with gcc and clang (when present), in both precisions, at
# -O0, at -O2 (the default build) and at -O2 -std=gnu99 with an FMA-capable
# -march (native when the CPU has FMA; gnu99 is where gcc contracts by
# default), all with $(FP_FLAGS): every build must print the same digits as
# gcc's default -O2 build of its precision (tolerance 0: bit-identical). A
# control build of the FMA variant without $(FP_FLAGS) shows how many values
# the flag keeps (reported, not gated). Float against double is reported with
# a bound: 0.05 deg on the laxity angles, 1e-3 relative on the other values.
DET := build/determinism
DET_SRC := tests/determinism/metrics_dump.c $(LIB_ALL_SRC)
DET_CCS := gcc $(shell command -v clang >/dev/null 2>&1 && echo clang)
DET_MARCH ?= $(shell grep -qw fma /proc/cpuinfo 2>/dev/null && echo -march=native)
DET_FLAGS_O0 := -std=c99 -O0 $(FP_FLAGS)
DET_FLAGS_O2 := -std=c99 -O2 $(FP_FLAGS)
DET_FLAGS_FMA := -std=gnu99 -O2 $(DET_MARCH) $(FP_FLAGS)
DET_VARIANTS := O2 O0 $(if $(DET_MARCH),FMA)
determinism:
	@mkdir -p $(DET)
	@set -e; [ -n "$(DET_MARCH)" ] || echo "determinism: this CPU has no FMA: the FMA builds are skipped"; \
	for r in double float; do case $$r in float) d=-DPST_REAL_FLOAT;; *) d=;; esac; \
	for cc in $(DET_CCS); do for v in $(DET_VARIANTS); do \
	    case $$v in O0) f="$(DET_FLAGS_O0)";; O2) f="$(DET_FLAGS_O2)";; *) f="$(DET_FLAGS_FMA)";; esac; \
	    $$cc $$f $$d -Iinclude -Isrc -Itables $(DET_SRC) -lm -o $(DET)/dump-$$cc-$$r-$$v; \
	    ./$(DET)/dump-$$cc-$$r-$$v > $(DET)/$$cc-$$r-$$v.txt; \
	    [ $$cc-$$v = gcc-O2 ] || python3 tools/compare_dump.py --label "$$r: $$cc $$f against gcc $(DET_FLAGS_O2)" \
	        $(DET)/gcc-$$r-O2.txt $(DET)/$$cc-$$r-$$v.txt; \
	done; done; done; \
	if [ -n "$(DET_MARCH)" ]; then for cc in $(DET_CCS); do \
	    $$cc $(filter-out $(FP_FLAGS),$(DET_FLAGS_FMA)) -Iinclude -Isrc -Itables $(DET_SRC) -lm -o $(DET)/dump-$$cc-double-contract; \
	    ./$(DET)/dump-$$cc-double-contract > $(DET)/$$cc-double-contract.txt; \
	    python3 tools/compare_dump.py --label "control (reported): double, $$cc $(filter-out $(FP_FLAGS),$(DET_FLAGS_FMA)) without $(FP_FLAGS)" \
	        --abs-angle 1 --rel 1 $(DET)/gcc-double-O2.txt $(DET)/$$cc-double-contract.txt; \
	done; fi; \
	python3 tools/compare_dump.py --label "gcc float vs double (-O2, metrics and loads, with a bound)" --abs-angle 0.05 --rel 1e-3 \
	    --only status,angle_deg,flexion_Nm,adduction_Nm,internal_rotation_Nm,energy_J \
	    $(DET)/gcc-double-O2.txt $(DET)/gcc-float-O2.txt

# ---- core tests on an emulated Cortex-M4F ------------------------------------------
# qemu-system-arm -M mps2-an386 (Cortex-M4 with FPU), newlib semihosting
# (--specs=rdimon.specs), tests/qemu/mps2.ld + startup.c. Every tests/test_*.c
# that includes no header of the host-only study library (directly, or through
# benchmarks/knee_diag_cases.h, which uses its random numbers) is built for the target (float,
# -O2) and run; the summary lines are summed. Then instruction counts per call
# under -icount shift=0 (tests/qemu/icount_m4.c).
QEMU := qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native
QEMU_TIMEOUT ?= 600
QB := build/qemu
# test_diagnose is a host-side study (hundreds of calibrations): minutes under
# qemu's emulation, so it runs on the host only
QEMU_TEST_SRC := $(filter-out tests/test_diagnose.c,$(shell grep -L -F $(foreach h,$(notdir $(wildcard study/*.h)) measured.h knee_diag_cases.h,-e '$(h)"') tests/test_*.c))
QEMU_TEST_ELF := $(patsubst tests/%.c,$(QB)/%.elf,$(QEMU_TEST_SRC))
QEMU_CFLAGS := $(filter -m% -fno-math-errno,$(ARM_FLAGS)) $(FP_FLAGS) -DPST_ASSERT_ENABLE=1 -std=c99 -O2 -g -DPST_REAL_FLOAT -Iinclude -Isrc -Itables -Itests \
               --specs=rdimon.specs -T tests/qemu/mps2.ld
$(QB)/%.elf: tests/%.c tests/check.h tests/qemu/startup.c tests/qemu/mps2.ld $(LIB_ALL_SRC) $(wildcard include/*.h)
	@mkdir -p $(dir $@)
	@echo "  ARM-LD  $@"; $(ARM_CC) $(QEMU_CFLAGS) tests/qemu/startup.c $< $(LIB_ALL_SRC) -lm -o $@
$(QB)/icount_m4.elf: tests/qemu/icount_m4.c tests/qemu/startup.c tests/qemu/mps2.ld $(LIB_ALL_SRC) $(wildcard include/*.h)
	@mkdir -p $(dir $@)
	@echo "  ARM-LD  $@"; $(ARM_CC) $(QEMU_CFLAGS) tests/qemu/startup.c $< $(LIB_ALL_SRC) -lm -o $@
qemu-test: $(QEMU_TEST_ELF) $(QB)/icount_m4.elf
	@p=0; f=0; for e in $(QEMU_TEST_ELF); do \
	    line=$$(timeout $(QEMU_TIMEOUT) $(QEMU) -kernel $$e 2>&1 | grep -E '[0-9]+ passed, [0-9]+ failed' | tail -n 1); \
	    [ -n "$$line" ] || line="$$(basename $$e .elf): 0 passed, 1 failed (no summary: crash or timeout)"; \
	    echo "  qemu $$line"; \
	    p=$$((p + $$(echo "$$line" | sed -E 's/.* ([0-9]+) passed.*/\1/'))); \
	    f=$$((f + $$(echo "$$line" | sed -E 's/.* ([0-9]+) failed.*/\1/'))); \
	done; echo "qemu mps2-an386 (Cortex-M4F, float):"; echo "$$p passed, $$f failed"; [ $$f -eq 0 ]
	@timeout $(QEMU_TIMEOUT) $(QEMU) -icount shift=0 -kernel $(QB)/icount_m4.elf 2>&1 | grep -E '^(calibration|m4f)'
	@arm-none-eabi-size $(QB)/icount_m4.elf | awk 'NR == 2 { printf "linked image (library + newlib libm/libc + semihosting stdio): text %d, data %d, bss %d bytes\n", $$1, $$2, $$3 }'
