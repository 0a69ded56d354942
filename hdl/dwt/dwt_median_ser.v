// Median of up to C_MAXN magnitudes for dwt_db5_pipeline, serial style (small): the
// values stay in the core's RAM and are read once per bit, MSB first, C_BITS passes of
// n reads (one per cycle, back to back). Two radix selections share the reads, for the
// order statistics k0 = (n-1)/2 and k1 = n/2: in the pass for bit b a value is a
// candidate of a selection when its bits above b equal that selection's answer so far;
// the candidates with a 0 at bit b are counted, and at the last value of the pass the
// selection decides bit b as dwt_median_par does. med2 = x(k0) + x(k1), exact, about
// C_BITS * (n + 1) cycles after start. Two stages: the tests of an arriving value are
// registered, then counted; so a pass's bit is known one cycle after its last value,
// and a cycle without a read separates the passes.
// Reads: rd_req asks for value rd_idx (0 .. n-1); the core answers in order, a fixed
// number of enabled cycles later, with rd_valid = 1 and the magnitude on rd_mag.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_median_ser #(
    // magnitude bits
    parameter integer C_BITS = 22,
    // most values in one median, >= 2
    parameter integer C_MAXN = 42,
    // index / count width: $clog2(C_MAXN + 1)
    parameter integer C_IW   = 6
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              en,

    // value reads
    output wire              rd_req,
    output wire [C_IW-1:0]   rd_idx,
    input  wire              rd_valid,
    input  wire [C_BITS-1:0] rd_mag,

    // start a median of values 0 .. count-1 (count >= 1)
    input  wire              start,
    input  wire [C_IW-1:0]   count,
    output wire              busy,
    output wire [C_BITS:0]   med2
);

    localparam integer SW = $clog2(C_BITS + 1);
    localparam [C_BITS-1:0] MSB = {1'b1, {(C_BITS-1){1'b0}}};

    initial begin
        if (C_MAXN < 2) begin
            $display("dwt_median_ser: C_MAXN = %0d, must be >= 2", C_MAXN);
            $finish;
        end
        if (C_IW != $clog2(C_MAXN + 1)) begin
            $display("dwt_median_ser: C_IW = %0d, must be $clog2(C_MAXN + 1)", C_IW);
            $finish;
        end
        if (C_BITS < 2) begin
            $display("dwt_median_ser: C_BITS = %0d, must be >= 2", C_BITS);
            $finish;
        end
    end

    reg              busy_q, busy_d;
    reg [C_IW-1:0]   n_q, n_d;           // values in this median
    reg [C_IW-1:0]   ri_q, ri_d;         // next value to request
    reg [SW-1:0]     rpass_q, rpass_d;   // passes still to request
    reg [C_IW-1:0]   ai_q, ai_d;         // position of the arriving value in its pass
    reg [C_BITS-1:0] bit_q, bit_d;       // one-hot: the bit the arriving pass decides
    reg [C_BITS-1:0] above_q, above_d;   // the bits above it
    reg [C_BITS-1:0] pref0_q, pref1_q, pref0_d, pref1_d;
    reg [C_IW-1:0]   k0_q, k1_q, k0_d, k1_d;
    // rank minus the zeros counted so far in this pass (negative: the answer has a 0)
    reg [C_IW:0]     dk0_q, dk1_q, dk0_d, dk1_d;

    reg              gap_q, gap_d;       // no read this cycle: a pass was just issued
    // stage 2: the arriving value's tests, registered
    reg              tv_q;               // a value was tested
    reg              tlast_q;            // ... the last of its pass
    reg              tz0_q, tz1_q;       // ... a candidate of selection 0 / 1 with a 0
    reg [C_BITS-1:0] tbit_q;             // ... the bit its pass decides

    wire             issue = busy_q && (rpass_q != {SW{1'b0}}) && !gap_q;

    // stage 1: the arriving value against the answers so far
    wire              zero  = (rd_mag & bit_q) == {C_BITS{1'b0}};
    wire              cand0 = ((rd_mag ^ pref0_q) & above_q) == {C_BITS{1'b0}};
    wire              cand1 = ((rd_mag ^ pref1_q) & above_q) == {C_BITS{1'b0}};
    wire              alast = (ai_q == n_q - 1'b1);
    // stage 2: the counts and, after the last value of a pass, its bit: k >= zeros
    wire [C_IW:0]     dk0n  = dk0_q - {{C_IW{1'b0}}, tz0_q};
    wire [C_IW:0]     dk1n  = dk1_q - {{C_IW{1'b0}}, tz1_q};

    always @* begin
        busy_d  = busy_q;
        n_d     = n_q;
        ri_d    = ri_q;
        rpass_d = rpass_q;
        ai_d    = ai_q;
        bit_d   = bit_q;
        above_d = above_q;
        pref0_d = pref0_q;
        pref1_d = pref1_q;
        k0_d    = k0_q;
        k1_d    = k1_q;
        dk0_d   = dk0_q;
        dk1_d   = dk1_q;
        gap_d   = 1'b0;
        if (!busy_q) begin
            if (start) begin
                busy_d  = 1'b1;
                n_d     = count;
                ri_d    = {C_IW{1'b0}};
                rpass_d = C_BITS[SW-1:0];
                ai_d    = {C_IW{1'b0}};
                bit_d   = MSB;
                above_d = {C_BITS{1'b0}};
                pref0_d = {C_BITS{1'b0}};
                pref1_d = {C_BITS{1'b0}};
                k0_d    = (count - 1'b1) >> 1;
                k1_d    = count >> 1;
                dk0_d   = {1'b0, (count - 1'b1) >> 1};
                dk1_d   = {1'b0, count >> 1};
            end
        end else begin
            if (issue) begin
                if (ri_q == n_q - 1'b1) begin
                    // a cycle without a read between passes, so that the first value
                    // of the next pass meets the bit this one decides (stage 2)
                    ri_d    = {C_IW{1'b0}};
                    rpass_d = rpass_q - 1'b1;
                    gap_d   = 1'b1;
                end else begin
                    ri_d = ri_q + 1'b1;
                end
            end
            if (rd_valid) begin
                if (alast) begin
                    ai_d    = {C_IW{1'b0}};
                    bit_d   = bit_q >> 1;
                    above_d = above_q | bit_q;
                end else begin
                    ai_d = ai_q + 1'b1;
                end
            end
            if (tv_q) begin
                if (tlast_q) begin
                    // last value of the pass: decide bit tbit_q of both answers
                    if (!dk0n[C_IW]) begin
                        k0_d    = dk0n[C_IW-1:0];
                        pref0_d = pref0_q | tbit_q;
                    end
                    if (!dk1n[C_IW]) begin
                        k1_d    = dk1n[C_IW-1:0];
                        pref1_d = pref1_q | tbit_q;
                    end
                    // the next pass counts from the rank now decided
                    dk0_d = dk0n[C_IW] ? {1'b0, k0_q} : dk0n;
                    dk1_d = dk1n[C_IW] ? {1'b0, k1_q} : dk1n;
                    if (tbit_q[0]) begin
                        busy_d = 1'b0;
                    end
                end else begin
                    dk0_d = dk0n;
                    dk1_d = dk1n;
                end
            end
        end
    end

    always @(posedge clk) begin
        if (en) begin
            n_q     <= n_d;
            ri_q    <= ri_d;
            rpass_q <= rpass_d;
            ai_q    <= ai_d;
            bit_q   <= bit_d;
            above_q <= above_d;
            pref0_q <= pref0_d;
            pref1_q <= pref1_d;
            k0_q    <= k0_d;
            k1_q    <= k1_d;
            dk0_q   <= dk0_d;
            dk1_q   <= dk1_d;
            tlast_q <= alast;
            tz0_q   <= cand0 && zero;
            tz1_q   <= cand1 && zero;
            tbit_q  <= bit_q;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            busy_q <= 1'b0;
            gap_q  <= 1'b0;
            tv_q   <= 1'b0;
        end else if (en) begin
            busy_q <= busy_d;
            gap_q  <= gap_d;
            tv_q   <= rd_valid && busy_q;
        end
    end

    assign rd_req = issue;
    assign rd_idx = ri_q;
    assign busy   = busy_q;
    assign med2   = {1'b0, pref0_q} + {1'b0, pref1_q};

endmodule

`resetall
