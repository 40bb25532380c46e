# SPDX-License-Identifier: MIT
#
# The RTL board's own targets (docs/rtl.md): lint, the Icarus vector
# testbench, synthesis for the iCE40 HX8K.
#   make rtl-lint      verilator --lint-only -Wall over hw/rtl/, and Icarus
#                      compiling the RTL with its testbench
#   make rtl-tb-unit   the testbench on the unit trace (two 64x48 boards,
#                      every invalid access, 4000 random ones), one frame
#   make rtl-tb-demo   the testbench on the demo's trace (two 1024x1024
#                      boards, the designed clocks, the vectors in file
#                      order; minutes)
#   make rtl-tb-demo-check  the same trace as make check runs it: pclk
#                      12.5 MHz, +interleave (under 2 min of CPU)
#   make rtl-tb        both
#   make rtl-timing    the measured bus timing of docs/rtl.md, "Timing"
#   make synth         yosys synth_ice40 + nextpnr-ice40 (HX8K, CT256)
RTL_SRC     := $(wildcard hw/rtl/gc_*.v)
RTL_TB_SRC  := hw/rtl/tb/sram_model.v hw/rtl/tb/gc_tb.v
RTL_TB_DIR  := $(BUILD)/rtl-tb
IVERILOG    := iverilog -g2005 -Wall -Wno-timescale -Ihw/rtl/tb
T2V         := $(RTL_TB_DIR)/trace2vec
# The testbench's pixel clock period in ns (20: the designed 50 MHz; 40
# runs the demo's trace in about half the time, the line rule still kept).
RTL_TB_TPCLK ?= 20
# make check's run of the demo's trace (docs/rtl.md, "The Icarus testbench").
RTL_TB_CHECK := RTL_TB_TPCLK=80 RTL_TB_PLUS=+interleave

.PHONY: rtl-lint rtl-tb rtl-tb-unit rtl-tb-demo rtl-tb-demo-check rtl-timing synth

rtl-lint:
	verilator --lint-only -Wall --top-module gc_board $(RTL_SRC)
	@mkdir -p $(RTL_TB_DIR)
	$(IVERILOG) -o $(RTL_TB_DIR)/lint.vvp $(RTL_SRC) $(RTL_TB_SRC)
	@echo "rtl-lint: verilator -Wall clean, iverilog -g2005 builds"

$(T2V): hw/rtl/tb/trace2vec.c $(CORE_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(DB_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $< $(CORE_LIB) $(LDLIBS)

# One testbench run: $(1) the folder of the vectors, $(2) W, $(3) H,
# $(4) extra plusargs. Prints the testbench's lines and the wall time;
# fails unless its last line is PASS.
define rtl_tb_run
	$(IVERILOG) -P gc_tb.W=$(2) -P gc_tb.H=$(3) -P gc_tb.TPCLK=$(RTL_TB_TPCLK) \
	    -o $(1)/tb.vvp $(RTL_SRC) $(RTL_TB_SRC)
	@start=$$(date +%s); \
	vvp -n $(1)/tb.vvp +vec=$(1)/bus.vec.hex +vmem0=$(1)/A.vmem.hex +pal0=$(1)/A.pal.hex \
	    +vmem1=$(1)/B.vmem.hex +pal1=$(1)/B.pal.hex $(4) > $(1)/tb.log 2>&1; \
	end=$$(date +%s); grep -v '^gc_tb: kind\|vectors at' $(1)/tb.log | tail -12; \
	echo "rtl-tb: $(1): $$((end - start)) s wall"; tail -1 $(1)/tb.log | grep -q '^gc_tb: PASS'
endef

rtl-tb-unit: $(T2V)
	@mkdir -p $(RTL_TB_DIR)/unit
	sh hw/rtl/tb/unit-trace.sh > $(RTL_TB_DIR)/unit/unit.trace
	$(T2V) $(RTL_TB_DIR)/unit/unit.trace $(RTL_TB_DIR)/unit
	$(call rtl_tb_run,$(RTL_TB_DIR)/unit,64,48,+frame)

rtl-tb-demo: $(T2V) $(BUILD)/domeblend
	@mkdir -p $(RTL_TB_DIR)/demo
	$(BUILD)/domeblend render fixtures/dome-2e6.scene -o $(RTL_TB_DIR)/demo \
	    --trace $(RTL_TB_DIR)/demo/demo.trace --quiet > /dev/null
	$(T2V) $(RTL_TB_DIR)/demo/demo.trace $(RTL_TB_DIR)/demo
	$(call rtl_tb_run,$(RTL_TB_DIR)/demo,1024,1024,$(RTL_TB_PLUS))

rtl-tb-demo-check:
	@$(MAKE) --no-print-directory BUILD=$(BUILD) rtl-tb-demo $(RTL_TB_CHECK)

rtl-tb: rtl-tb-unit rtl-tb-demo

rtl-timing:
	@mkdir -p $(RTL_TB_DIR)/timing
	$(IVERILOG) -o $(RTL_TB_DIR)/timing/tb.vvp $(RTL_SRC) $(RTL_TB_SRC)
	vvp -n $(RTL_TB_DIR)/timing/tb.vvp +timing > $(RTL_TB_DIR)/timing/tb.log 2>&1; \
	grep -v '^gc_tb: kind' $(RTL_TB_DIR)/timing/tb.log; tail -1 $(RTL_TB_DIR)/timing/tb.log | grep -q '^gc_tb: PASS'

include mk/synth.mk
