# domeblend — the only build entry point.
#   make            build/domeblend and build/libdomeblend.a
#   make check      build and run every test (SAN=1: ASan + UBSan; VALGRIND=1)
#   make demo       render fixtures/dome-2e6.scene into out/
#   make bench      benchmark figures;  make report: error against run time
#   make mutate     plant the bugs of mk/mutations.txt one at a time; each
#                   must be caught (MUTATE_ALL=1: every test per mutant)
#   make install PREFIX=/usr/local DESTDIR=
VERSION := 0.1.0
PREFIX  ?= /usr/local
DESTDIR ?=
SAN     ?= 0
VALGRIND ?= 0

ifeq ($(SAN),1)
BUILD   ?= build/san
OPT     := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
else
BUILD   ?= build
OPT     := -O2 -g
endif

CC      ?= cc
# Every goal but clean needs the Debian dependencies (installed as root).
ifneq ($(MAKECMDGOALS),clean)
DEPS_OK := $(shell sh mk/deps.sh >&2 && echo yes)
ifneq ($(DEPS_OK),yes)
$(error build dependencies missing (see above))
endif
endif
PNG_CFLAGS := $(shell pkg-config --cflags libpng)
PNG_LIBS   := $(shell pkg-config --libs libpng)
CMOCKA_CFLAGS := $(shell pkg-config --cflags cmocka)
CMOCKA_LIBS   := $(shell pkg-config --libs cmocka)

CFLAGS  ?=
CFLAGS  += -std=c11 -Wall -Wextra -Werror $(OPT) -I. -D_POSIX_C_SOURCE=200809L \
           -DDOMEBLEND_VERSION='"$(VERSION)"' -MMD -MP
LDLIBS  := -lm

LIB_SRC := $(wildcard base/*.c blend/*.c hw/*.c driver/*.c) $(filter-out sim/main.c,$(wildcard sim/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_HELPER_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(wildcard tests/support/*.c))

.PHONY: all check demo bench report mutate install clean
all: $(BUILD)/domeblend $(BUILD)/libdomeblend.a

$(BUILD)/obj/sim/%.o: CFLAGS += $(PNG_CFLAGS)
$(BUILD)/obj/tests/%.o: CFLAGS += $(CMOCKA_CFLAGS) $(PNG_CFLAGS)

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libdomeblend.a: $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/domeblend: $(BUILD)/obj/sim/main.o $(BUILD)/libdomeblend.a
	$(CC) $(CFLAGS) -o $@ $^ $(PNG_LIBS) $(LDLIBS)

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TEST_HELPER_OBJ) $(BUILD)/libdomeblend.a
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(TEST_LDFLAGS) -o $@ $^ $(CMOCKA_LIBS) $(PNG_LIBS) $(LDLIBS)

# Test objects are kept (as intermediates make would delete them and
# compile them again whenever a test is relinked).
.SECONDARY: $(TEST_SRC:tests/%.c=$(BUILD)/obj/tests/%.o) $(TEST_HELPER_OBJ)

# The atomic writer's failures, injected by wrapping the calls at link time
# in this one test binary (tests/test_atomic_faults.c): no hook in sim/.
$(BUILD)/tests/test_atomic_faults: TEST_LDFLAGS = -Wl,--wrap=fsync,--wrap=fclose,--wrap=rename

# Every test binary runs from the top folder; the CLI tests find the binary
# through DOMEBLEND. One line per binary, then a closing count.
# VALGRIND=1 runs the end-to-end tests (E2E_TESTS) with every domeblend
# process they start under valgrind memcheck (errors and definite leaks fail).
E2E_TESTS := $(filter $(BUILD)/tests/test_cli $(BUILD)/tests/test_render $(BUILD)/tests/test_limits,$(TEST_BIN))
CHECK_BIN := $(if $(filter 1,$(VALGRIND)),$(E2E_TESTS),$(TEST_BIN))
check: $(TEST_BIN) $(BUILD)/domeblend
	@if [ "$(VALGRIND)" = 1 ]; then sh mk/deps.sh valgrind || exit 1; fi; \
	pass=0; fail=0; skipped=0; \
	for t in $(CHECK_BIN); do \
	    if DOMEBLEND=$(BUILD)/domeblend DOMEBLEND_VALGRIND="$(VALGRIND)" $$t > $$t.log 2>&1; then \
	        pass=$$((pass+1)); \
	        sk=$$(sed -n 's/^\[  SKIPPED \] \([A-Za-z0-9_]*\)$$/\1/p' $$t.log | sort -u); \
	        if [ -n "$$sk" ]; then \
	            skipped=$$((skipped+$$(echo "$$sk" | wc -l))); \
	            echo "PASS $$t (skipped: $$(echo $$sk))"; \
	        else echo "PASS $$t"; fi; \
	    else fail=$$((fail+1)); echo "FAIL $$t"; cat $$t.log; fi; \
	done; \
	echo "$$pass passed, $$fail failed, $$skipped tests skipped"; [ $$fail = 0 ]

# The thesis' method as the scene asks, then the normal method beside it.
demo: $(BUILD)/domeblend
	@mkdir -p out/normal
	$(BUILD)/domeblend render fixtures/dome-2e6.scene -o out --input pattern
	$(BUILD)/domeblend render fixtures/dome-2e6.scene -o out/normal --method normal --input pattern

bench: $(BUILD)/domeblend
	$(BUILD)/domeblend bench --raster 4096

report: $(BUILD)/domeblend
	@sh mk/deps.sh gnuplot
	$(BUILD)/domeblend report -o out/report

# Not part of check: a scratch copy per run, one rebuild per mutant.
MUTATIONS ?= mk/mutations.txt
mutate:
	sh mk/mutate.sh $(MUTATIONS)

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	    $(DESTDIR)$(PREFIX)/include/domeblend/blend $(DESTDIR)$(PREFIX)/include/domeblend/hw \
	    $(DESTDIR)$(PREFIX)/include/domeblend/driver
	install -m 755 $(BUILD)/domeblend $(DESTDIR)$(PREFIX)/bin/
	install -m 644 $(BUILD)/libdomeblend.a $(DESTDIR)$(PREFIX)/lib/
	install -m 644 blend/blend.h blend/scene.h $(DESTDIR)$(PREFIX)/include/domeblend/blend/
	install -m 644 hw/isa.h hw/gc.h hw/vmb.h hw/trace.h $(DESTDIR)$(PREFIX)/include/domeblend/hw/
	install -m 644 driver/driver.h $(DESTDIR)$(PREFIX)/include/domeblend/driver/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' mk/domeblend.pc.in \
	    > $(DESTDIR)$(PREFIX)/lib/pkgconfig/domeblend.pc

clean:
	rm -rf build out

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
include mk/fuzz.mk
