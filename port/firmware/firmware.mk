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
