// SPDX-License-Identifier: MIT
//
// gc_tb: the RTL board under Icarus, driven through its pins only
// (docs/rtl.md, "The Icarus testbench"). NB boards at BASE, BASE + 0x10,
// ... share one ISA bus, each with its own sram_model. The host side is
// the ISA cycle of docs/rtl.md, at BCLK.
//
//   +vec=FILE    run the vectors of FILE (docs/rtl.md, "Vectors"): every
//                access on the bus, every read compared; a driver's credit
//                rule kept (QFREE before posted writes, BUSY before DATA
//                reads: those reads are not vectors). Then, per board i,
//                video memory compared with +vmem<i>=FILE and the palette
//                (read back through PALDATA) with +pal<i>=FILE.
//   +frame       then one frame of board 0 scanned out with a pattern as
//                live video, every output pixel compared with
//                (in * pal + 127) / 255 of the golden files.
//   +timing      instead of vectors: the measured bus cycles and wait
//                states of each kind of access (docs/rtl.md, "Timing").
//   +quiet       fewer lines.
// The last line is "gc_tb: PASS ..." or "gc_tb: FAIL ...".
`timescale 1ns / 100ps
`default_nettype none

module gc_tb;
    parameter W      = 1024;
    parameter H      = 1024;
    parameter NB     = 2;
    parameter BASE   = 16'h0300;
    parameter QDEPTH = 16;
    parameter TCLK   = 20.0;    // board clock period, ns
    parameter TPCLK  = 20.0;    // pixel clock period, ns
    parameter TBCLK  = 125.0;   // the AT's bus clock, ns
    localparam AW   = W * H > 1 ? $clog2(W * H) : 1;
    localparam NPIX = W * H;

    // ---- clocks: clk, pclk and BCLK never share an edge -------------------
    reg clk = 1'b0, pclk = 1'b0, bclk = 1'b0;
    initial begin
        #3;
        forever #(TCLK / 2.0) clk = !clk;
    end
    initial begin
        #11;
        forever #(TPCLK / 2.0) pclk = !pclk;
    end
    always #(TBCLK / 2.0) bclk = !bclk;

    // ---- the bus and the boards ----------------------------------------------
    reg         reset_drv = 1'b1;
    reg  [15:0] sa = 16'h0000;
    reg  [7:0]  sd = 8'h00;
    reg         ior_n = 1'b1, iow_n = 1'b1, aen = 1'b1;
    reg  [7:0]  vin_r = 8'd0, vin_g = 8'd0, vin_b = 8'd0;
    reg         sram_check = 1'b0;

    wire [8*NB-1:0]  sd_out, vout_r, vout_g, vout_b;
    wire [NB-1:0]    sd_oe, rdy_low, vin_de, vin_sof, hsync, vsync, blank;
    wire [32*NB-1:0] sram_bad, sram_viol;

    genvar gi;
    generate
        for (gi = 0; gi < NB; gi = gi + 1) begin : board
            wire [AW-1:0] a;
            wire [7:0]    d_out, d_in;
            wire          d_oe, ce_n, oe_n, we_n;

            gc_board #(.W(W), .H(H), .BASE(BASE + 16 * gi), .QDEPTH(QDEPTH)) dut (
                .clk(clk), .reset_drv(reset_drv), .sa(sa), .sd_in(sd),
                .sd_out(sd_out[8*gi +: 8]), .sd_oe(sd_oe[gi]), .ior_n(ior_n), .iow_n(iow_n),
                .aen(aen), .iochrdy_low(rdy_low[gi]), .sram_a(a), .sram_d_in(d_in),
                .sram_d_out(d_out), .sram_d_oe(d_oe), .sram_ce_n(ce_n), .sram_oe_n(oe_n),
                .sram_we_n(we_n), .pclk(pclk), .vin_r(vin_r), .vin_g(vin_g), .vin_b(vin_b),
                .vin_de(vin_de[gi]), .vin_sof(vin_sof[gi]), .vout_r(vout_r[8*gi +: 8]),
                .vout_g(vout_g[8*gi +: 8]), .vout_b(vout_b[8*gi +: 8]), .hsync(hsync[gi]),
                .vsync(vsync[gi]), .blank(blank[gi])
            );
            sram_model #(.AW(AW), .NPIX(NPIX),
                         .GOLDEN(gi == 0 ? "vmem0=%s" : gi == 1 ? "vmem1=%s" : "vmem2=%s"))
                sram (
                .a(a), .d(d_out), .d_oe(d_oe), .q(d_in), .ce_n(ce_n), .oe_n(oe_n),
                .we_n(we_n), .check(sram_check), .mismatches(sram_bad[32*gi +: 32]),
                .violations(sram_viol[32*gi +: 32])
            );
        end
    endgenerate

    // The data bus: the board that drives it, else floating (0xFF).
    reg [7:0] bus_sd;
    integer   k;
    always @(*) begin
        bus_sd = 8'hFF;
        for (k = 0; k < NB; k = k + 1)
            if (sd_oe[k])
                bus_sd = sd_out[8*k +: 8];
    end
    wire rdy = !(|rdy_low);

    // ---- the ISA cycle (docs/rtl.md) -------------------------------------------
    integer cyc_waits;      // wait states of the last cycle
    integer max_hold;       // the longest IOCHRDY low seen, BCLK
    integer bus_ticks;      // BCLK of every cycle
    integer errors;
    reg [7:0] rd_val;

    task isa_cycle;
        input        wr;
        input [15:0] port;
        input [7:0]  value;
        begin
            @(posedge bclk);                    // tick 0
            sa  = port;
            aen = 1'b0;
            if (wr)
                sd = value;
            @(posedge bclk);                    // tick 1: the strobe
            if (wr)
                iow_n = 1'b0;
            else
                ior_n = 1'b0;
            repeat (4) @(posedge bclk);         // tick 5: the first sample
            cyc_waits = 0;
            while (!rdy) begin
                @(posedge bclk);
                cyc_waits = cyc_waits + 1;
                if (cyc_waits > 40) begin
                    $display("gc_tb: FAIL IOCHRDY held past 5 us at port %04x", port);
                    $finish;
                end
            end
            rd_val = bus_sd;
            iow_n  = 1'b1;
            ior_n  = 1'b1;
            if (cyc_waits > max_hold)
                max_hold = cyc_waits;
            bus_ticks = bus_ticks + 6 + cyc_waits;
        end
    endtask

    // Which board a port is on (-1: none) and its offset.
    function integer board_of;
        input [15:0] port;
        begin
            board_of = -1;
            if (port >= BASE && port < BASE + 16 * NB)
                board_of = (port - BASE) / 16;
        end
    endfunction

    // ---- statistics per access kind: offset (16: unmapped) x direction ------
    integer st_n [0:33];
    integer st_wait [0:33];
    integer st_max [0:33];
    integer s;
    task stat;
        input integer kind;
        begin
            st_n[kind]    = st_n[kind] + 1;
            st_wait[kind] = st_wait[kind] + cyc_waits;
            if (cyc_waits > st_max[kind])
                st_max[kind] = cyc_waits;
        end
    endtask

    // ---- the credit rule of docs/registers.md, "Posted writes" ------------
    integer credit [0:NB-1];
    integer polls;
    integer extra;          // accesses of the rule, not vectors
    task need_credit;
        input integer b;
        begin
            polls = 0;
            while (credit[b] == 0) begin
                isa_cycle(1'b0, BASE + 16 * b + 16'h000F, 8'h00);
                extra = extra + 1;
                credit[b] = rd_val;
                polls = polls + 1;
                if (polls > 2000000) begin
                    $display("gc_tb: FAIL QFREE stayed 0");
                    $finish;
                end
            end
            credit[b] = credit[b] - 1;
        end
    endtask
    task wait_idle;
        input integer b;
        begin
            polls = 0;
            rd_val = 8'h80;
            while (rd_val[7]) begin
                isa_cycle(1'b0, BASE + 16 * b + 16'h000B, 8'h00);
                extra = extra + 1;
                polls = polls + 1;
                if (polls > 2000000) begin
                    $display("gc_tb: FAIL BUSY stayed 1");
                    $finish;
                end
            end
            credit[b] = 0;      // read QFREE again before the next posted write
        end
    endtask

    // ---- vectors ------------------------------------------------------------
    // In file order, or with +interleave (docs/rtl.md, "The Icarus
    // testbench"): each board's vectors (and the unmapped ports') are a
    // stream kept in file order, and the bus serves the stream whose next
    // vector comes first in the file among those that can go at once
    // (anything but a posted write to a board with no credit); when none
    // can, it reads QFREE of each board waiting for a credit.
    parameter VMAX = 1 << 20;   // vectors +interleave holds
    integer fd, rc, nvec, nread, bad, b;
    reg [8*256:1] line;
    reg [8*512:1] path;
    reg [27:0] vec;
    reg [15:0] port;
    reg [7:0]  val, exp_v;
    reg [3:0]  off;
    reg        ok;
    reg        quiet;
    reg        got_vec;

    // The next vector of fd into vec; got_vec = 0 at the end marker or the
    // file's end.
    task read_vector;
        begin
            got_vec = 1'b0;
            while (!got_vec && vec != 28'hFFFFFFF && !$feof(fd)) begin
                line = 0;
                rc = $fgets(line, fd);
                if (rc > 0 && line[8*256 -: 16] != "//" && $sscanf(line, "%h", vec) == 1
                    && vec != 28'hFFFFFFF)
                    got_vec = 1'b1;
            end
        end
    endtask

    // One vector on the bus: the credit rule, the cycle, the comparison.
    task do_vector;
        input [27:0] v;
        begin
            port = v[23:8];
            val  = v[7:0];
            b    = board_of(port);
            off  = port[3:0] - BASE[3:0];
            if (b >= 0 && v[24] == 1'b0 && (off == 4'h4 || off == 4'h7))
                need_credit(b);
            if (b >= 0 && v[24] == 1'b1 && off == 4'h4)
                wait_idle(b);
            isa_cycle(!v[24], port, val);
            stat((b >= 0 ? off : 16) + (v[24] ? 17 : 0));
            nvec = nvec + 1;
            if (v[24]) begin
                nread = nread + 1;
                exp_v = val;
                if (b >= 0 && off == 4'hB)
                    ok = (rd_val & 8'h7F) == (exp_v & 8'h7F);
                else if (b >= 0 && off == 4'hF && exp_v == 8'hFF)
                    ok = rd_val <= QDEPTH;
                else
                    ok = rd_val == exp_v;
                if (!ok) begin
                    if (bad < 10)
                        $display("gc_tb: vector %0d: r %04x returned %02x, expected %02x",
                                 nvec, port, rd_val, exp_v);
                    bad = bad + 1;
                end
            end
            if (!quiet && nvec % 10000 == 0)
                $display("gc_tb: %0d vectors at %t ns", nvec, $time);
        end
    endtask

    // +interleave: the vectors, each one's successor in its stream, the
    // head of each stream (NB: the unmapped ports).
    reg [27:0] vv [0:VMAX-1];
    integer    vnext [0:VMAX-1];
    integer    head [0:NB];
    integer    starve [0:NB-1];
    integer    nv, iv, si, pick;
    function integer stream_of;
        input [27:0] v;
        begin
            stream_of = board_of(v[23:8]);
            if (stream_of < 0)
                stream_of = NB;
        end
    endfunction
    function needs_credit;      // a posted write
        input [27:0] v;
        reg [3:0] o;
        begin
            o = v[11:8] - BASE[3:0];
            needs_credit = board_of(v[23:8]) >= 0 && v[24] == 1'b0 && (o == 4'h4 || o == 4'h7);
        end
    endfunction

    task run_interleaved;
        begin
            nv = 0;
            read_vector;
            while (got_vec) begin
                if (nv == VMAX) begin
                    $display("gc_tb: FAIL %0s has more than VMAX=%0d vectors", path, VMAX);
                    $finish;
                end
                vv[nv] = vec;
                nv = nv + 1;
                read_vector;
            end
            for (si = 0; si <= NB; si = si + 1)
                head[si] = nv;
            for (iv = nv - 1; iv >= 0; iv = iv - 1) begin
                si = stream_of(vv[iv]);
                vnext[iv] = head[si];
                head[si] = iv;
            end
            for (si = 0; si < NB; si = si + 1)
                starve[si] = 0;
            iv = 0;                 // vectors done
            while (iv < nv) begin
                pick = -1;
                for (si = 0; si <= NB; si = si + 1)
                    if (head[si] < nv && (pick < 0 || head[si] < head[pick])
                        && (si == NB || !needs_credit(vv[head[si]]) || credit[si] != 0))
                        pick = si;
                if (pick >= 0) begin
                    do_vector(vv[head[pick]]);
                    head[pick] = vnext[head[pick]];
                    iv = iv + 1;
                end else
                    for (si = 0; si < NB; si = si + 1)
                        if (head[si] < nv) begin    // waits for a credit
                            isa_cycle(1'b0, BASE + 16 * si + 16'h000F, 8'h00);
                            extra = extra + 1;
                            credit[si] = rd_val;
                            starve[si] = credit[si] == 0 ? starve[si] + 1 : 0;
                            if (starve[si] > 2000000) begin
                                $display("gc_tb: FAIL QFREE stayed 0");
                                $finish;
                            end
                        end
            end
        end
    endtask

    task run_vectors;
        begin
            fd = $fopen(path, "r");
            if (fd == 0) begin
                $display("gc_tb: FAIL cannot read %0s", path);
                $finish;
            end
            nvec = 0;
            nread = 0;
            bad = 0;
            vec = 28'h0;
            if ($test$plusargs("interleave"))
                run_interleaved;
            else begin
                read_vector;
                while (got_vec) begin
                    do_vector(vec);
                    read_vector;
                end
            end
            $fclose(fd);
            if (vec != 28'hFFFFFFF) begin
                $display("gc_tb: FAIL %0s has no end marker FFFFFFF", path);
                errors = errors + 1;
            end
            $display("gc_tb: vectors=%0d reads=%0d read_mismatches=%0d rule_accesses=%0d",
                     nvec, nread, bad, extra);
            errors = errors + bad;
        end
    endtask

    // ---- the golden palette, read back through the bus -----------------------
    reg [23:0] gpal [0:255];
    integer e, pbad;
    reg [23:0] got;
    task check_palette;
        input integer b;
        begin
            isa_cycle(1'b1, BASE + 16 * b + 16'h000A, 8'h00);
            pbad = 0;
            for (e = 0; e < 256; e = e + 1) begin
                isa_cycle(1'b0, BASE + 16 * b + 16'h0009, 8'h00);
                got[23:16] = rd_val;
                isa_cycle(1'b0, BASE + 16 * b + 16'h0009, 8'h00);
                got[15:8] = rd_val;
                isa_cycle(1'b0, BASE + 16 * b + 16'h0009, 8'h00);
                got[7:0] = rd_val;
                if (got !== gpal[e]) begin
                    if (pbad < 5)
                        $display("gc_tb: board %0d palette %0d is %06x, golden %06x",
                                 b, e, got, gpal[e]);
                    pbad = pbad + 1;
                end
            end
            $display("gc_tb: board %0d palette_mismatches=%0d", b, pbad);
            errors = errors + pbad;
        end
    endtask

    // ---- one frame of board 0 with a pattern as live video --------------------
    reg [7:0] gmem [0:NPIX-1];
    integer n_in, n_out, fbad, px, armed, frames;
    reg [7:0] ix, iy;
    reg [23:0] pin, pexp, pgain;
    function [7:0] vmb;
        input [7:0] v, g;
        begin
            vmb = (v * g + 127) / 255;
        end
    endfunction
    function [23:0] pattern;       // the live video at pixel p
        input integer p;
        begin
            pattern = {p[7:0] ^ p[17:10], p[15:8], p[7:0] + p[17:10]};
        end
    endfunction
    reg checking;
    initial checking = 1'b0;
    // Asleep until the frame check starts: a process woken on every pclk
    // edge for nothing costs Icarus time.
    always begin
        wait (checking);
        @(negedge pclk);
        if (vin_de[0]) begin
            n_in = vin_sof[0] ? 0 : n_in + 1;
            {vin_r, vin_g, vin_b} = pattern(n_in % NPIX);
        end
        if (vsync[0]) begin
            if (armed == 1 && n_out > 0)
                armed = 2;      // a frame seen whole
            else if (armed == 0)
                armed = 1;
            if (armed == 1)
                n_out = 0;
        end else if (!blank[0] && armed == 1) begin
            pin   = pattern(n_out);
            pgain = gpal[gmem[n_out]];
            pexp  = {vmb(pin[23:16], pgain[23:16]), vmb(pin[15:8], pgain[15:8]),
                     vmb(pin[7:0], pgain[7:0])};
            if ({vout_r[7:0], vout_g[7:0], vout_b[7:0]} !== pexp) begin
                if (fbad < 5)
                    $display("gc_tb: frame pixel %0d is %06x, expected %06x", n_out,
                             {vout_r[7:0], vout_g[7:0], vout_b[7:0]}, pexp);
                fbad = fbad + 1;
            end
            n_out = n_out + 1;
        end
    end

    // ---- the multiplier's rounding on all 65536 pairs ------------------------
    // (checked here on the function gc_vmb implements: see gc_vmb.v)
    integer vi, gi2, t, dbad;
    task check_division;
        begin
            dbad = 0;
            for (vi = 0; vi < 256; vi = vi + 1)
                for (gi2 = 0; gi2 < 256; gi2 = gi2 + 1) begin
                    t = vi * gi2 + 127;
                    if (((t + 1 + (t >> 8)) >> 8) != t / 255)
                        dbad = dbad + 1;
                end
            if (dbad != 0)
                $display("gc_tb: FAIL division by 255 wrong on %0d pairs", dbad);
            errors = errors + dbad;
        end
    endtask

    `include "gc_tb_timing.vh"

    // ---- the run --------------------------------------------------------------
    integer i0;
    reg [8*64:1] plus;
    initial begin
        errors = 0;
        max_hold = 0;
        bus_ticks = 0;
        extra = 0;
        n_in = 0;
        n_out = 0;
        fbad = 0;
        armed = 0;
        for (s = 0; s < 34; s = s + 1) begin
            st_n[s] = 0;
            st_wait[s] = 0;
            st_max[s] = 0;
        end
        for (s = 0; s < NB; s = s + 1)
            credit[s] = 0;
        quiet = $test$plusargs("quiet");
        $timeformat(-9, 0, "", 1);
        check_division;
        repeat (10) @(posedge clk);
        reset_drv = 1'b0;
        repeat (10) @(posedge bclk);
        if ($test$plusargs("timing"))
            run_timing;
        else if ($value$plusargs("vec=%s", path)) begin
            run_vectors;
            for (b = 0; b < NB; b = b + 1)
                wait_idle(b);
            #100;
            sram_check = 1'b1;
            #1;
            for (b = 0; b < NB; b = b + 1) begin
                $display("gc_tb: board %0d vmem_mismatches=%0d sram_violations=%0d", b,
                         $signed(sram_bad[32*b +: 32]), sram_viol[32*b +: 32]);
                if (sram_bad[32*b +: 32] != 0)
                    errors = errors + 1;
                errors = errors + sram_viol[32*b +: 32];
                plus = b == 0 ? "pal0=%s" : b == 1 ? "pal1=%s" : "pal2=%s";
                if ($value$plusargs(plus, path)) begin
                    $readmemh(path, gpal);
                    check_palette(b);
                end
            end
            if ($test$plusargs("frame")) begin
                if ($value$plusargs("pal0=%s", path))
                    $readmemh(path, gpal);
                if ($value$plusargs("vmem0=%s", path))
                    $readmemh(path, gmem);
                checking = 1'b1;
                i0 = 0;
                while (armed != 2 && i0 < 4) begin
                    @(posedge vsync[0]);
                    i0 = i0 + 1;
                end
                $display("gc_tb: frame pixels=%0d mismatches=%0d", n_out, fbad);
                if (armed != 2 || fbad != 0 || n_out != NPIX)
                    errors = errors + 1;
            end
        end else begin
            $display("gc_tb: FAIL neither +vec=FILE nor +timing");
            $finish;
        end
        if (!quiet)
            for (s = 0; s < 34; s = s + 1)
                if (st_n[s] != 0)
                    $display("gc_tb: kind %s 0x%1x accesses=%0d waits=%0d max_waits=%0d",
                             s >= 17 ? "r" : "w", s % 17, st_n[s], st_wait[s], st_max[s]);
        $display("gc_tb: bus_bclk=%0d max_wait_states=%0d sim_ns=%t", bus_ticks, max_hold,
                 $time);
        if (errors == 0)
            $display("gc_tb: PASS");
        else
            $display("gc_tb: FAIL errors=%0d", errors);
        $finish;
    end
endmodule

`default_nettype wire
