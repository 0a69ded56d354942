// Median of up to C_MAXN magnitudes for dwt_db5_pipeline, parallel style: the values are
// loaded into a register array as the analysis produces them (no extra cycles), then two
// bit-serial radix selections run side by side, one bit per cycle from the MSB, for the
// order statistics k0 = (n-1)/2 and k1 = n/2 (the same one for odd n). Per bit, each
// selection counts its candidates with a 0 in that bit (popcount tree): if its rank is
// below that count the answer has a 0 there and the candidates with a 1 drop out, else a
// 1 (rank minus the count, the zeros drop out). The counts are registered: while a
// selection decides bit b from the count in its register, the counts for bit b-1 of
// both outcomes are formed (candidates with a 0, or with a 1, at b and a 0 at b-1) and
// the decision picks one; so the count is off the decision's path. C_BITS + 1 cycles
// after start (one to count the MSB), med2 = x(k0) + x(k1): twice the median, exact.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_median_par #(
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

    // value load (while not busy)
    input  wire              load,
    input  wire [C_IW-1:0]   load_idx,
    input  wire [C_BITS-1:0] load_mag,

    // start a median of values 0 .. count-1 (count >= 1)
    input  wire              start,
    input  wire [C_IW-1:0]   count,
    output wire              busy,
    output wire [C_BITS:0]   med2
);

    localparam integer PCW = $clog2(C_MAXN) + 1;   // popcount width (>= C_IW)
    localparam integer SW  = $clog2(C_BITS);

    initial begin
        if (C_MAXN < 2) begin
            $display("dwt_median_par: C_MAXN = %0d, must be >= 2", C_MAXN);
            $finish;
        end
        if (C_IW != $clog2(C_MAXN + 1)) begin
            $display("dwt_median_par: C_IW = %0d, must be $clog2(C_MAXN + 1)", C_IW);
            $finish;
        end
        if (C_BITS < 2) begin
            $display("dwt_median_par: C_BITS = %0d, must be >= 2", C_BITS);
            $finish;
        end
    end

    // ---------------------------------------------------------------- state
    reg [C_MAXN-1:0] cand0_q, cand1_q, cand0_d, cand1_d;
    reg [PCW-1:0]    k0_q, k1_q, k0_d, k1_d;
    reg [C_BITS-1:0] r0_q, r1_q, r0_d, r1_d;
    reg [SW-1:0]     step_q, step_d;
    reg              busy_q, busy_d;
    reg              first_q, first_d;   // the first cycle: count the MSB
    reg [PCW-1:0]    z0_q, z1_q, z0_d, z1_d;   // candidates with a 0 at the bit decided

    // ---------------------------------------------------------------- value array
    // value i in bits [i*C_BITS +: C_BITS]; shifted left once per selection step, so
    // its MSB is always the bit under examination
    reg [C_MAXN*C_BITS-1:0] val_q;
    reg [C_MAXN-1:0]        msb;
    reg [C_MAXN-1:0]        nsb;            // the bit below it
    integer                 i;

    always @* begin
        for (i = 0; i < C_MAXN; i = i + 1) begin
            msb[i] = val_q[i*C_BITS + C_BITS - 1];
            nsb[i] = val_q[i*C_BITS + C_BITS - 2];
        end
    end

    // per entry: shift while busy, else load when addressed (a decoder, no shifter)
    always @(posedge clk) begin
        for (i = 0; i < C_MAXN; i = i + 1) begin
            if (en && busy_q && !first_q) begin
                val_q[i*C_BITS +: C_BITS] <= {val_q[i*C_BITS +: C_BITS-1], 1'b0};
            end else if (en && load && load_idx == i[C_IW-1:0]) begin
                val_q[i*C_BITS +: C_BITS] <= load_mag;
            end
        end
    end

    // ---------------------------------------------------------------- selections
    wire [C_MAXN-1:0] zeros0 = cand0_q & ~msb;
    wire [C_MAXN-1:0] zeros1 = cand1_q & ~msb;
    wire [C_MAXN-1:0] ones0  = cand0_q & msb;
    wire [C_MAXN-1:0] ones1  = cand1_q & msb;
    // next counts: after a 0 (first cycle: the MSB count itself), after a 1
    wire [PCW-1:0]    za0, zb0, za1, zb1;

    dwt_popcount #(.C_N(C_MAXN), .C_CW(PCW)) u_pca0 (
        .bits(first_q ? zeros0 : zeros0 & ~nsb), .count(za0));
    dwt_popcount #(.C_N(C_MAXN), .C_CW(PCW)) u_pcb0 (.bits(ones0 & ~nsb), .count(zb0));
    dwt_popcount #(.C_N(C_MAXN), .C_CW(PCW)) u_pca1 (
        .bits(first_q ? zeros1 : zeros1 & ~nsb), .count(za1));
    dwt_popcount #(.C_N(C_MAXN), .C_CW(PCW)) u_pcb1 (.bits(ones1 & ~nsb), .count(zb1));

    wire [PCW-1:0] count_w = {{(PCW-C_IW){1'b0}}, count};

    always @* begin
        cand0_d = cand0_q;
        cand1_d = cand1_q;
        k0_d    = k0_q;
        k1_d    = k1_q;
        r0_d    = r0_q;
        r1_d    = r1_q;
        step_d  = step_q;
        busy_d  = busy_q;
        first_d = 1'b0;
        z0_d    = za0;           // first cycle: the MSB counts
        z1_d    = za1;
        if (busy_q && !first_q) begin
            if (k0_q < z0_q) begin
                cand0_d = zeros0;
                r0_d    = {r0_q[C_BITS-2:0], 1'b0};
                z0_d    = za0;
            end else begin
                cand0_d = ones0;
                k0_d    = k0_q - z0_q;
                r0_d    = {r0_q[C_BITS-2:0], 1'b1};
                z0_d    = zb0;
            end
            if (k1_q < z1_q) begin
                cand1_d = zeros1;
                r1_d    = {r1_q[C_BITS-2:0], 1'b0};
                z1_d    = za1;
            end else begin
                cand1_d = ones1;
                k1_d    = k1_q - z1_q;
                r1_d    = {r1_q[C_BITS-2:0], 1'b1};
                z1_d    = zb1;
            end
            step_d = step_q - 1'b1;
            if (step_q == {SW{1'b0}}) begin
                busy_d = 1'b0;
            end
        end else if (!busy_q && start) begin
            cand0_d = ~({C_MAXN{1'b1}} << count);
            cand1_d = ~({C_MAXN{1'b1}} << count);
            k0_d    = (count_w - 1'b1) >> 1;
            k1_d    = count_w >> 1;
            r0_d    = {C_BITS{1'b0}};
            r1_d    = {C_BITS{1'b0}};
            step_d  = C_BITS[SW-1:0] - 1'b1;
            busy_d  = 1'b1;
            first_d = 1'b1;
        end
    end

    always @(posedge clk) begin
        if (en) begin
            cand0_q <= cand0_d;
            cand1_q <= cand1_d;
            k0_q    <= k0_d;
            k1_q    <= k1_d;
            r0_q    <= r0_d;
            r1_q    <= r1_d;
            step_q  <= step_d;
            z0_q    <= z0_d;
            z1_q    <= z1_d;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            busy_q  <= 1'b0;
            first_q <= 1'b0;
        end else if (en) begin
            busy_q  <= busy_d;
            first_q <= first_d;
        end
    end

    assign busy = busy_q;
    assign med2 = {1'b0, r0_q} + {1'b0, r1_q};

endmodule

`resetall
