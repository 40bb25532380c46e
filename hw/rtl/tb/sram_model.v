// SPDX-License-Identifier: MIT
//
// sram_model: a behavioural asynchronous SRAM, 2**AW x 8, for the Icarus
// testbench (docs/rtl.md, "SRAM timing"). Reads: the byte at the address
// TAA ns after the address or the enables change, X while not enabled.
// Writes: the byte on d is latched at the rising edge of we_n (or of ce_n
// while we_n is low). It reports what a real part would not forgive: the
// address moving while we_n is low, we_n low while the board does not drive
// the data, oe_n and we_n low together.
//
// check (a rising edge) compares the whole memory with the $readmemh file
// named by the plusarg GOLDEN ("vmem0=%s"): mismatches says how many of the
// first NPIX bytes differ (-1: no such plusarg), and the first few are
// printed.
`timescale 1ns / 100ps
`default_nettype none

module sram_model #(
    parameter AW     = 20,
    parameter NPIX   = 1 << 20,
    parameter TAA    = 10,
    parameter GOLDEN = "vmem0=%s"
) (
    input  wire [AW-1:0] a,
    input  wire [7:0]    d,        // the board's data, when it drives them
    input  wire          d_oe,
    output wire [7:0]    q,        // the SRAM's data, when it drives them
    input  wire          ce_n,
    input  wire          oe_n,
    input  wire          we_n,
    input  wire          check,
    output reg  [31:0]   mismatches,
    output reg  [31:0]   violations
);
    reg [7:0] mem [0:(1 << AW) - 1];
    reg [7:0] gold [0:NPIX - 1];
    reg [8*512:1] path;
    integer i;

    wire reading = !ce_n && !oe_n && we_n;
    assign #(TAA) q = reading ? mem[a] : 8'hxx;

    initial begin
        mismatches = 0;
        violations = 0;
        // Power-on contents are arbitrary: the board must clear them.
        for (i = 0; i < (1 << AW); i = i + 1)
            mem[i] = 8'hA5 ^ i[7:0];
    end

    // One process per edge (each wakes once a write: the testbench's time
    // is spent in such wakes).
    always @(posedge we_n)
        if (!ce_n) begin
            mem[a] <= d;
            if (!d_oe) begin
                violations = violations + 1;
                $display("sram_model: %m: write without data driven at %0t", $time);
            end
        end
    always @(posedge ce_n)
        if (!we_n)
            mem[a] <= d;

    wire #1 we_n_late = we_n;   // we_n as it was 1 ns ago
    always @(a)
        if (!we_n && !we_n_late && !ce_n) begin
            violations = violations + 1;
            $display("sram_model: %m: address moved while we_n low at %0t", $time);
        end
    always @(negedge we_n)
        if (!ce_n && !oe_n) begin
            violations = violations + 1;
            $display("sram_model: %m: oe_n and we_n low together at %0t", $time);
        end

    always @(posedge check) begin
        if (!$value$plusargs(GOLDEN, path))
            mismatches = 32'hFFFFFFFF;
        else begin
            $readmemh(path, gold);
            mismatches = 0;
            for (i = 0; i < NPIX; i = i + 1)
                if (mem[i] !== gold[i]) begin
                    if (mismatches < 5)
                        $display("sram_model: %m: byte %0d (x %0d) is %02x, golden %02x",
                                 i, i, mem[i], gold[i]);
                    mismatches = mismatches + 1;
                end
        end
    end
endmodule

`default_nettype wire
