#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/test_rtl_tb.sh — the RTL board under a second simulator (docs/rtl.md,
# "The Icarus testbench"): verilator --lint-only -Wall is clean, Icarus
# compiles the RTL with its testbench, the unit trace (two 64x48 boards,
# every invalid access, random accesses, one scanned frame) passes, a
# planted rounding bug in the multiplier makes it fail, and the demo's trace
# (two 1024x1024 boards) passes as make rtl-tb-demo-check runs it (pclk
# 12.5 MHz, +interleave: under 2 min of CPU; docs/rtl.md, "The Icarus
# testbench"). Skipped, with the reason, and counted as skipped by make
# check, where iverilog or verilator is missing; the demo's trace is
# skipped (and counted) in a sanitized build (PROG_FLAGS with -fsanitize),
# as tests/test_rtl.c is: the plain make check of the same CI run has it,
# and the sanitizers have nothing of the project's to find in Icarus.
# Usage: tests/test_rtl_tb.sh BUILD_DIR   (run from the top folder)
set -u
build=${1:-build}
for tool in iverilog vvp verilator; do
    command -v "$tool" >/dev/null 2>&1 ||
        { echo "skip: $tool not installed (as root: sh mk/deps.sh $tool)"
          echo "[  SKIPPED ] test_rtl_tb"; exit 0; }
done
make=${MAKE:-make}
# The demo's trace first, beside the rest (setsid: in a process group of
# its own, stopped whole on a failure): it is the longest job of make
# check. trace2vec and domeblend are built before, not by two makes at once.
$make -s --no-print-directory BUILD="$build" "$build"/rtl-tb/trace2vec "$build"/domeblend ||
    { echo "FAIL: trace2vec does not build"; exit 1; }
demo_log=$build/rtl-tb/demo-check.log
sid=$(command -v setsid)
demo=
case "${PROG_FLAGS:-}" in
*-fsanitize*) ;;
*)  $sid $make -s --no-print-directory BUILD="$build" rtl-tb-demo-check > "$demo_log" 2>&1 &
    demo=$! ;;
esac
fail() {
    if [ -n "$demo" ]; then
        if [ -n "$sid" ]; then kill -- -"$demo"; else kill "$demo"; fi 2>/dev/null
        wait "$demo" 2>/dev/null
    fi
    echo "FAIL: $*"; exit 1
}
$make -s --no-print-directory BUILD="$build" rtl-lint ||
    fail "the RTL does not lint clean or does not compile"
$make -s --no-print-directory BUILD="$build" rtl-tb-unit ||
    fail "the unit trace fails on the RTL"
# The testbench must see a wrong rounding: +128 for +127 in gc_vmb.
unit=$build/rtl-tb/unit
mut=$build/rtl-tb/mutant
rm -rf "$mut" && mkdir -p "$mut" && cp hw/rtl/gc_*.v "$mut"/ || fail "cannot copy the RTL"
sed -i "s/16'd127;/16'd128;/" "$mut"/gc_vmb.v
grep -q "16'd128;" "$mut"/gc_vmb.v || fail "the planted bug's line is gone"
iverilog -g2005 -Wno-timescale -Ihw/rtl/tb -P gc_tb.W=64 -P gc_tb.H=48 -o "$mut"/tb.vvp \
    "$mut"/gc_*.v hw/rtl/tb/sram_model.v hw/rtl/tb/gc_tb.v || fail "the mutant does not compile"
vvp -n "$mut"/tb.vvp +quiet +vec="$unit"/bus.vec.hex +vmem0="$unit"/A.vmem.hex \
    +pal0="$unit"/A.pal.hex +vmem1="$unit"/B.vmem.hex +pal1="$unit"/B.pal.hex +frame \
    > "$mut"/tb.log 2>&1
tail -1 "$mut"/tb.log | grep -q '^gc_tb: FAIL' ||
    fail "the testbench passes a multiplier that rounds wrong"
if [ -z "$demo" ]; then
    echo "skip: the demo's trace in a sanitized build (the plain make check runs it)"
    echo "[  SKIPPED ] test_rtl_tb_demo"
    echo "PASS: lint clean, the unit trace passes, the planted rounding bug is caught"
    exit 0
fi
wait "$demo"; rc=$?
cat "$demo_log"
[ "$rc" = 0 ] || { echo "FAIL: the demo's trace fails on the RTL"; exit 1; }
echo "PASS: lint clean, the unit trace passes, the planted rounding bug is caught," \
    "the demo's trace passes"
