# SPDX-License-Identifier: BSD-3-Clause
# port/firmware/firmware.mk - the Cortex-M4F firmware example (included by the Makefile).
#   make firmware        build/firmware/pst_fw.elf (+ .map), its size
#   make firmware-run    run it under qemu-system-arm -M mps2-an386 -semihosting
#   make firmware-test   run it and compare with the host float build (port/firmware/test_firmware.sh)
FW := build/firmware
FW_SRC := $(wildcard port/firmware/*.c)
FW_OBJ := $(patsubst port/firmware/%.c,$(FW)/%.o,$(FW_SRC))
FW_LD := port/firmware/mps2_an386.ld
QEMU_ARM ?= qemu-system-arm
.PHONY: firmware firmware-run firmware-test

$(FW)/%.o: port/firmware/%.c port/firmware/fw.h $(wildcard include/*.h)
	@mkdir -p $(dir $@)
	@echo "  ARM-CC  $<"; $(ARM_CC) $(WARN) -Wdouble-promotion -Iinclude -Iport/firmware $(ARM_FLAGS) -g -c $< -o $@

$(FW)/pst_fw.elf: $(FW_OBJ) $(M4)/libpst-float.a $(FW_LD)
	$(ARM_CC) $(ARM_FLAGS) -nostartfiles --specs=nano.specs --specs=nosys.specs -T $(FW_LD) \
	    -Wl,--gc-sections -Wl,-Map,$(FW)/pst_fw.map $(FW_OBJ) $(M4)/libpst-float.a -lm -o $@

firmware: $(FW)/pst_fw.elf
	arm-none-eabi-size $<

# qemu has no DWT: the run prints no cycle figures (see port/firmware/README.md)
firmware-run: $(FW)/pst_fw.elf
	timeout 60 $(QEMU_ARM) -M mps2-an386 -nographic -semihosting -kernel $< -monitor none -serial none

firmware-test: $(FW)/pst_fw.elf
	@$(MAKE) --no-print-directory REAL=float build/float/integration/probe >/dev/null
	@sh port/firmware/test_firmware.sh $< build/float/integration/probe

# Cortex-M4F cycle estimate per entry point (no DWT under qemu): the firmware
# and tests/qemu/cycles_m4.c (calibration) run under qemu with an instruction
# trace (-d in_asm,exec,nochain), streamed through a FIFO into
# tools/m4_cycles.py, which costs every executed block with Cortex-M4 timings
# (its docstring: the table and the assumptions) and sums them per call from
# main. Method and figures: port/firmware/README.md.
CYC := build/cycles
CYC_QEMU := $(QEMU_ARM) -M mps2-an386 -nographic -monitor none -serial none -d in_asm,exec,nochain
.PHONY: cycles
$(CYC)/cycles_m4.elf: tests/qemu/cycles_m4.c tests/qemu/startup.c tests/qemu/mps2.ld $(M4)/libpst-float.a
	@mkdir -p $(CYC)
	$(ARM_CC) $(ARM_FLAGS) -std=c99 -Iinclude --specs=rdimon.specs -T tests/qemu/mps2.ld \
	    tests/qemu/startup.c $< $(M4)/libpst-float.a -lm -o $@
cycles: $(FW)/pst_fw.elf $(CYC)/cycles_m4.elf
	@mkdir -p $(CYC); rm -f $(CYC)/trace; mkfifo $(CYC)/trace
	@python3 tools/m4_cycles.py $(CYC)/trace --exclude pst_fw_ > $(CYC)/firmware.txt & \
	timeout 600 $(CYC_QEMU) -semihosting -kernel $(FW)/pst_fw.elf -D $(CYC)/trace > /dev/null 2>&1; wait
	@python3 tools/m4_cycles.py $(CYC)/trace > $(CYC)/calibrate.txt & \
	timeout 1800 $(CYC_QEMU) -semihosting-config enable=on,target=native -kernel $(CYC)/cycles_m4.elf -D $(CYC)/trace; wait
	@rm -f $(CYC)/trace
	@echo "Cortex-M4F cycle estimate (qemu trace x Cortex-M4 timings, zero wait states; tools/m4_cycles.py):"
	@sed -n 1p $(CYC)/firmware.txt; cat $(CYC)/firmware.txt $(CYC)/calibrate.txt | grep -E \
	    '^pst_(capsule_init|capsule_load_at|laxity_metrics_eval|predict|implant_capsule|manoeuvre_eval|calibrate|envelope_map_eval|whatif_eval) '
