# SPDX-License-Identifier: MIT
# domeblend — the only build entry point.
#   make            build/domeblend, build/libdomeblend.a (the installed blend
#                   stack: base, hw, driver, blend) and build/libdomesim.a (the
#                   simulator's parts, internal: the command and the tests)
#   make deps       install the Debian build dependencies (as root) or say which
#   make check      deps, then build and run every test (SAN=1: ASan + UBSan;
#                   VALGRIND=1: the end-to-end tests under valgrind)
#   make demo       deps, then render fixtures/dome-2e6.scene into out/
#   make bench      benchmark figures;  make report: error against run time
#   make mutate     plant the bugs of mk/mutations.txt one at a time; each
#                   must be caught (MUTATE_ALL=1: every test per mutant)
#                   (REPORT_RASTERS=N,N,... : the rasters, default 1024,2048,4096)
#   make install PREFIX=/usr/local DESTDIR=
# A user's CFLAGS are added to the build's flags, never replace them.
VERSION := 0.1.0
PREFIX  ?= /usr/local
DESTDIR ?=
SAN     ?= 0
VALGRIND ?= 0
# Warnings are errors in a git checkout (developers, CI); a build from an
# unpacked tarball, where a newer compiler may warn anew, needs WERROR=1 for
# that. Either way both compilers build it clean (.ci/run: gcc and clang).
WERROR  ?= $(if $(wildcard .git),1,0)
WARN    := -Wall -Wextra $(if $(filter 1,$(WERROR)),-Werror)

ifeq ($(SAN),1)
BUILD   ?= build/san
OPT     := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
else
BUILD   ?= build
OPT     := -O2 -g -DNDEBUG
endif
# assert() states invariants (the plan's: blend_plan_assert); it is on in
# the sanitized build, the debug build, and off in the optimised one, where
# it would cost about 1 % of a 4096 render's instructions.

CC      ?= cc
CFLAGS  ?=
# Recursive on purpose: pkg-config runs when a recipe needs the flags (after
# `make deps`), never while make reads this file.
PNG_CFLAGS    = $(shell pkg-config --cflags libpng 2>/dev/null)
PNG_LIBS      = $(shell pkg-config --libs libpng 2>/dev/null || echo -lpng)
NETTLE_CFLAGS = $(shell pkg-config --cflags nettle 2>/dev/null)
NETTLE_LIBS   = $(shell pkg-config --libs nettle 2>/dev/null || echo -lnettle)
ZIP_CFLAGS    = $(shell pkg-config --cflags libzip 2>/dev/null)
ZIP_LIBS      = $(shell pkg-config --libs libzip 2>/dev/null || echo -lzip)
# What the simulator links beyond libc and libm: libpng, nettle (SHA-256),
# libzip (the MPCDI container of `export`).
SIM_LIBS      = $(PNG_LIBS) $(NETTLE_LIBS) $(ZIP_LIBS)
CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)
DB_CFLAGS := -std=c11 $(WARN) $(OPT) -I. -D_POSIX_C_SOURCE=200809L \
             -DDOMEBLEND_VERSION='"$(VERSION)"' -MMD -MP
LDLIBS  := -lm -pthread

CORE_SRC := $(wildcard base/*.c hw/model/*.c hw/link/*.c hw/conform/*.c driver/*.c blend/*.c)
SIM_SRC  := $(filter-out sim/cli/main.c,$(wildcard sim/util/*.c sim/io/*.c sim/optics/*.c sim/rig/*.c sim/cli/*.c))
LIB_SRC  := $(CORE_SRC) $(SIM_SRC)
CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/obj/%.o)
SIM_OBJ  := $(SIM_SRC:%.c=$(BUILD)/obj/%.o)
CORE_LIB := $(BUILD)/libdomeblend.a
SIM_LIB  := $(BUILD)/libdomesim.a
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_HELPER_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(wildcard tests/support/*.c))
ALL_OBJ  := $(CORE_OBJ) $(SIM_OBJ) $(BUILD)/obj/sim/cli/main.o $(TEST_HELPER_OBJ) \
            $(TEST_SRC:%.c=$(BUILD)/obj/%.o)
# The test objects are kept (a second `make check` compiles nothing). Only
# those: .SECONDARY also lets make skip a missing object whose archive is
# newer than its source, so a new file in a library would never be built.
.SECONDARY: $(TEST_SRC:%.c=$(BUILD)/obj/%.o) $(TEST_HELPER_OBJ)
# build/domeblend-rtl (make rtl): the RTL board under Verilator.
include mk/rtl-harness.mk

.PHONY: all deps check check-run demo demo-run bench report mutate install clean
all: $(BUILD)/domeblend $(CORE_LIB)

deps:
	@sh mk/deps.sh

$(BUILD)/obj/sim/%.o: XCFLAGS = $(PNG_CFLAGS) $(NETTLE_CFLAGS) $(ZIP_CFLAGS)
$(BUILD)/obj/tests/%.o: XCFLAGS = $(CMOCKA_CFLAGS) $(PNG_CFLAGS)

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(DB_CFLAGS) $(XCFLAGS) $(CFLAGS) -c $< -o $@

$(CORE_LIB): $(CORE_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(SIM_LIB): $(SIM_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/domeblend: $(BUILD)/obj/sim/cli/main.o $(SIM_LIB) $(CORE_LIB)
	$(CC) $(DB_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(SIM_LIBS) $(LDLIBS)

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TEST_HELPER_OBJ) $(SIM_LIB) $(CORE_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(DB_CFLAGS) $(CFLAGS) $(LDFLAGS) $(TEST_LDFLAGS) -o $@ $^ $(CMOCKA_LIBS) $(SIM_LIBS) $(LDLIBS)

# Tests that build PNG files byte by byte use zlib directly.
$(BUILD)/tests/test_outputs: LDLIBS += -lz

# The atomic writer's failures, injected by wrapping the calls at link time
# in this one test binary (tests/test_atomic_faults.c): no hook in sim/.
$(BUILD)/tests/test_atomic_faults: TEST_LDFLAGS = -Wl,--wrap=fsync,--wrap=fclose,--wrap=rename

# Every test binary runs from the top folder; the CLI tests find the binary
# through DOMEBLEND. One line per binary, then a closing count.
# VALGRIND=1 runs the end-to-end tests (E2E_TESTS) with every domeblend
# process they start under valgrind memcheck (errors and definite leaks fail),
# each announced by a RUN line before it starts (they take minutes).
E2E_TESTS := $(filter $(BUILD)/tests/test_cli $(BUILD)/tests/test_render $(BUILD)/tests/test_limits,$(TEST_BIN))
CHECK_BIN := $(if $(filter 1,$(VALGRIND)),$(E2E_TESTS),$(TEST_BIN))
# Shell tests (the installed library): not under valgrind, which has nothing
# of its own to check there.
CHECK_SH  := $(if $(filter 1,$(VALGRIND)),,$(wildcard tests/test_*.sh))
# gnuplot is optional: the report's plot tests skip without it; so are
# unzip and xmllint, the readers tests/test_export.c checks export's files with.
check: deps
	@sh mk/deps.sh gnuplot >/dev/null 2>&1 || \
	    echo "domeblend: gnuplot not installed (as root: sh mk/deps.sh gnuplot); its tests skip"
	@sh mk/deps.sh $(RTL_TOOLS) >/dev/null 2>&1 || \
	    echo "domeblend: the RTL tools are not installed (as root: sh mk/deps.sh $(RTL_TOOLS));" \
	         "the RTL tests skip"
	@sh mk/deps.sh unzip xmllint >/dev/null 2>&1 || \
	    echo "domeblend: unzip or xmllint not installed (as root: sh mk/deps.sh unzip xmllint);" \
	         "the export tests skip"
	@$(MAKE) --no-print-directory check-run
# Each test binary (and shell test) is one job: `make check` runs them
# CHECK_JOBS at a time, each writing BUILD/tests/NAME.log and a one-line
# verdict NAME.res; the summary then prints the verdicts in a fixed order
# and the log of every failure. CHECK_JOBS=1 runs them one after another.
CHECK_JOBS ?= 4
# The longest first, so that the jobs end together.
CHECK_SLOW := test_rtl_tb test_rtl test_prove test_limits test_remote_cli test_render
CHECK_ALL  := $(CHECK_BIN:%=%.res) $(CHECK_SH:tests/%.sh=$(BUILD)/tests/%.res)
CHECK_RES  := $(filter $(CHECK_SLOW:%=$(BUILD)/tests/%.res),$(CHECK_ALL)) \
              $(filter-out $(CHECK_SLOW:%=$(BUILD)/tests/%.res),$(CHECK_ALL))
check-run: $(TEST_BIN) $(BUILD)/domeblend $(RTL_CHECK_DEPS)
	@if [ "$(VALGRIND)" = 1 ]; then sh mk/deps.sh valgrind || exit 1; fi
	@rm -f $(CHECK_RES)
	@$(MAKE) --no-print-directory -j$(CHECK_JOBS) $(CHECK_RES)
	@sh mk/check-summary.sh $(CHECK_ALL)

# One binary's verdict: PASS (with the cmocka tests it skipped) or FAIL.
$(BUILD)/tests/%.res: FORCE
	@if [ -x $(BUILD)/tests/$* ] && [ ! -f tests/$*.sh ]; then \
	    if [ "$(VALGRIND)" = 1 ]; then echo "RUN  $(BUILD)/tests/$* under valgrind (minutes)"; fi; \
	    if DOMEBLEND=$(BUILD)/domeblend DOMEBLEND_VALGRIND="$(VALGRIND)" \
	        $(BUILD)/tests/$* > $(BUILD)/tests/$*.log 2>&1; then v=PASS; else v=FAIL; fi; \
	    name=$(BUILD)/tests/$*; \
	else \
	    if PROG_FLAGS="$(OPT)" sh tests/$*.sh $(BUILD) > $(BUILD)/tests/$*.log 2>&1; \
	    then v=PASS; else v=FAIL; fi; \
	    name=tests/$*.sh; \
	fi; \
	echo "$$v $$name" > $@

.PHONY: FORCE
FORCE:

# The thesis' method as the scene asks, then the normal method beside it.
demo: deps
	@sh mk/deps.sh $(RTL_TOOLS) >/dev/null 2>&1 || echo "domeblend: the RTL tools are not installed"
	@$(MAKE) --no-print-directory demo-run
demo-run: $(BUILD)/domeblend
	@mkdir -p out/normal out/inset
	$(BUILD)/domeblend render fixtures/dome-2e6.scene -o out --input pattern
	$(BUILD)/domeblend render fixtures/dome-2e6.scene -o out/normal --method normal --input pattern
	$(BUILD)/domeblend render fixtures/dome-2e6-inset.scene -o out/inset --method normal --input pattern

bench: $(BUILD)/domeblend
	$(BUILD)/domeblend bench --raster 4096

# report's default folder, out/report, is made with its parents (a fresh
# clone has no out/); REPORT_RASTERS=N,N,... chooses the rasters.
REPORT_RASTERS ?= 1024,2048,4096
report: $(BUILD)/domeblend
	@sh mk/deps.sh gnuplot
	$(BUILD)/domeblend report --rasters $(REPORT_RASTERS)

# Not part of check: a scratch copy per run, one rebuild per mutant.
MUTATIONS ?= mk/mutations.txt
mutate:
	sh mk/mutate.sh $(MUTATIONS)

# The installed library is the blend stack alone: no libpng, no simulator.
CORE_HDR := base/status.h base/names.h blend/blend.h blend/scene.h hw/model/isa.h hw/model/gc.h hw/model/flow.h hw/model/readmemh.h hw/model/vmb.h hw/model/trace.h hw/model/tracetext.h \
            hw/link/wire.h hw/link/remote.h hw/link/server.h hw/link/devport.h hw/conform/conform.h \
            driver/driver.h
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig
	for h in $(CORE_HDR); do install -D -m 644 $$h $(DESTDIR)$(PREFIX)/include/domeblend/$$h; done
	install -m 755 $(BUILD)/domeblend $(DESTDIR)$(PREFIX)/bin/
	install -m 644 $(CORE_LIB) $(DESTDIR)$(PREFIX)/lib/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' mk/domeblend.pc.in \
	    > $(DESTDIR)$(PREFIX)/lib/pkgconfig/domeblend.pc

clean:
	rm -rf build out

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
include mk/fuzz.mk

# The RTL board: lint, the Icarus testbench, synthesis (docs/rtl.md).
include mk/rtl.mk
include mk/prove.mk
