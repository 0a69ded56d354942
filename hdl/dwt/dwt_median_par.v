// Median of up to C_MAXN magnitudes for dwt_db5_pipeline, parallel style: the values are
// loaded into a register array as the analysis produces them (no extra cycles), then two
// bit-serial radix selections run side by side, one bit per cycle from the MSB, for the
// order statistics k0 = (n-1)/2 and k1 = n/2 (the same one for odd n). Per bit, each
// selection counts its candidates with a 0 in that bit: if its rank is below that count
// the answer has a 0 there and the candidates with a 1 drop out, else a 1 (rank minus the
// count, the zeros drop out). The count a decision needs is formed over two cycles
// (two-step look-ahead): while a selection decides bit b from the count in its register,
// it forms, for both outcomes y of bit b - 1 and for its own outcome at b, the counts in
// chunks of 12 values of the candidates with b, b - 1 = (its decision, y) and a 0 at
// b - 2 (registered), and adds the chunk counts registered a cycle earlier, picking the
// pair that its decision at b selects; so neither count tree is on a decision's path.
// The array holds two leading zero bits above each value, decided (always 0) before
// the MSB, to fill the look-ahead. C_BITS + 2 cycles after start, med2 = x(k0) + x(k1):
// twice the median, exact.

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

    localparam integer PCW = $clog2(C_MAXN) + 1;   // count width (>= C_IW)
    localparam integer VB  = C_BITS + 2;            // a value with two leading zeros
    localparam integer SW  = $clog2(VB);
    localparam integer CH  = 12;                    // values per chunk count
    localparam integer NCH = (C_MAXN + CH - 1) / CH;
    localparam integer CCW = $clog2(CH) + 1;        // chunk count width
    localparam integer CL  = $clog2(NCH);           // adder levels over the chunks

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

    // chunk sums over the tree levels
    function integer nodes(input integer lv);
        nodes = (NCH + (1 << lv) - 1) >> lv;
    endfunction

    // ---------------------------------------------------------------- state
    reg [C_MAXN-1:0]  cand0_q, cand1_q, cand0_d, cand1_d;
    reg [PCW-1:0]     k0_q, k1_q, k0_d, k1_d;
    reg [C_BITS-1:0]  r0_q, r1_q, r0_d, r1_d;
    reg [SW-1:0]      step_q, step_d;
    reg               busy_q, busy_d;
    reg               first_q, first_d;   // the first cycle: the count is n
    reg [PCW-1:0]     z0_q, z1_q, z0_d, z1_d;   // candidates with a 0 at the bit decided
    // chunk counts for the next bit, by the outcome y of the bit after this one
    reg [NCH*CCW-1:0] c00_q, c01_q, c10_q, c11_q;   // c<sel><y>

    // ---------------------------------------------------------------- value array
    // value i in bits [i*VB +: VB]; shifted left once per selection step, so its MSB is
    // always the bit under examination
    reg [C_MAXN*VB-1:0] val_q;
    reg [C_MAXN-1:0]    b2, b1, b0;       // that bit and the two below it
    integer             i;

    always @* begin
        for (i = 0; i < C_MAXN; i = i + 1) begin
            b2[i] = val_q[i*VB + VB - 1];
            b1[i] = val_q[i*VB + VB - 2];
            b0[i] = val_q[i*VB + VB - 3];
        end
    end

    // per entry: shift while busy, else load when addressed (a decoder, no shifter)
    always @(posedge clk) begin
        for (i = 0; i < C_MAXN; i = i + 1) begin
            if (en && busy_q) begin
                val_q[i*VB +: VB] <= {val_q[i*VB +: VB-1], 1'b0};
            end else if (en && load && load_idx == i[C_IW-1:0]) begin
                val_q[i*VB +: VB] <= {2'b00, load_mag};
            end
        end
    end

    // ---------------------------------------------------------------- decisions
    wire d0 = !(k0_q < z0_q);             // bit decided now: 1 when the rank is past the zeros
    wire d1 = !(k1_q < z1_q);

    // ---------------------------------------------------------------- look-ahead counts
    // selection s, its outcome x at this bit, outcome y at the next: candidates with
    // (b2, b1, b0) = (x, y, 0), counted per chunk of CH values
    reg  [NCH*CH-1:0] p000, p001, p010, p011, p100, p101, p110, p111;
    integer           j;

    always @* begin
        p000 = {(NCH*CH){1'b0}};
        p001 = {(NCH*CH){1'b0}};
        p010 = {(NCH*CH){1'b0}};
        p011 = {(NCH*CH){1'b0}};
        p100 = {(NCH*CH){1'b0}};
        p101 = {(NCH*CH){1'b0}};
        p110 = {(NCH*CH){1'b0}};
        p111 = {(NCH*CH){1'b0}};
        for (j = 0; j < C_MAXN; j = j + 1) begin
            p000[j] = cand0_q[j] && !b2[j] && !b1[j] && !b0[j];
            p001[j] = cand0_q[j] && !b2[j] &&  b1[j] && !b0[j];
            p010[j] = cand0_q[j] &&  b2[j] && !b1[j] && !b0[j];
            p011[j] = cand0_q[j] &&  b2[j] &&  b1[j] && !b0[j];
            p100[j] = cand1_q[j] && !b2[j] && !b1[j] && !b0[j];
            p101[j] = cand1_q[j] && !b2[j] &&  b1[j] && !b0[j];
            p110[j] = cand1_q[j] &&  b2[j] && !b1[j] && !b0[j];
            p111[j] = cand1_q[j] &&  b2[j] &&  b1[j] && !b0[j];
        end
    end

    wire [NCH*CCW-1:0] n000, n001, n010, n011, n100, n101, n110, n111;

    genvar c;
    generate
        for (c = 0; c < NCH; c = c + 1) begin : g_chunk
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_000 (
                .bits(p000[c*CH +: CH]), .count(n000[c*CCW +: CCW]));
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_001 (
                .bits(p001[c*CH +: CH]), .count(n001[c*CCW +: CCW]));
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_010 (
                .bits(p010[c*CH +: CH]), .count(n010[c*CCW +: CCW]));
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_011 (
                .bits(p011[c*CH +: CH]), .count(n011[c*CCW +: CCW]));
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_100 (
                .bits(p100[c*CH +: CH]), .count(n100[c*CCW +: CCW]));
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_101 (
                .bits(p101[c*CH +: CH]), .count(n101[c*CCW +: CCW]));
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_110 (
                .bits(p110[c*CH +: CH]), .count(n110[c*CCW +: CCW]));
            dwt_popcount #(.C_N(CH), .C_CW(CCW)) u_111 (
                .bits(p111[c*CH +: CH]), .count(n111[c*CCW +: CCW]));
        end
    endgenerate

    // the chunk counts registered last cycle, summed (a balanced tree per outcome y)
    wire [PCW-1:0] s00, s01, s10, s11;

    genvar lv, e;
    generate
        for (lv = 0; lv <= CL; lv = lv + 1) begin : g_level
            wire [nodes(lv)*PCW-1:0] t00, t01, t10, t11;
            if (lv == 0) begin : g_in
                for (e = 0; e < NCH; e = e + 1) begin : g_ext
                    assign t00[e*PCW +: PCW] = {{(PCW-CCW){1'b0}}, c00_q[e*CCW +: CCW]};
                    assign t01[e*PCW +: PCW] = {{(PCW-CCW){1'b0}}, c01_q[e*CCW +: CCW]};
                    assign t10[e*PCW +: PCW] = {{(PCW-CCW){1'b0}}, c10_q[e*CCW +: CCW]};
                    assign t11[e*PCW +: PCW] = {{(PCW-CCW){1'b0}}, c11_q[e*CCW +: CCW]};
                end
            end else begin : g_add
                for (e = 0; e < nodes(lv); e = e + 1) begin : g_node
                    if (2 * e + 1 < nodes(lv - 1)) begin : g_two
                        assign t00[e*PCW +: PCW] = g_level[lv-1].t00[2*e*PCW +: PCW] +
                                                   g_level[lv-1].t00[(2*e+1)*PCW +: PCW];
                        assign t01[e*PCW +: PCW] = g_level[lv-1].t01[2*e*PCW +: PCW] +
                                                   g_level[lv-1].t01[(2*e+1)*PCW +: PCW];
                        assign t10[e*PCW +: PCW] = g_level[lv-1].t10[2*e*PCW +: PCW] +
                                                   g_level[lv-1].t10[(2*e+1)*PCW +: PCW];
                        assign t11[e*PCW +: PCW] = g_level[lv-1].t11[2*e*PCW +: PCW] +
                                                   g_level[lv-1].t11[(2*e+1)*PCW +: PCW];
                    end else begin : g_one
                        assign t00[e*PCW +: PCW] = g_level[lv-1].t00[2*e*PCW +: PCW];
                        assign t01[e*PCW +: PCW] = g_level[lv-1].t01[2*e*PCW +: PCW];
                        assign t10[e*PCW +: PCW] = g_level[lv-1].t10[2*e*PCW +: PCW];
                        assign t11[e*PCW +: PCW] = g_level[lv-1].t11[2*e*PCW +: PCW];
                    end
                end
            end
        end
    endgenerate

    assign s00 = g_level[CL].t00;
    assign s01 = g_level[CL].t01;
    assign s10 = g_level[CL].t10;
    assign s11 = g_level[CL].t11;

    // ---------------------------------------------------------------- selections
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
        // the count for the next bit: chunks registered last cycle, by this decision
        z0_d    = first_q ? count_w : d0 ? s01 : s00;
        z1_d    = first_q ? count_w : d1 ? s11 : s10;
        if (busy_q) begin
            if (d0) begin
                cand0_d = cand0_q & b2;
                k0_d    = k0_q - z0_q;
            end else begin
                cand0_d = cand0_q & ~b2;
            end
            if (d1) begin
                cand1_d = cand1_q & b2;
                k1_d    = k1_q - z1_q;
            end else begin
                cand1_d = cand1_q & ~b2;
            end
            r0_d   = {r0_q[C_BITS-2:0], d0};
            r1_d   = {r1_q[C_BITS-2:0], d1};
            step_d = step_q - 1'b1;
            if (step_q == {SW{1'b0}}) begin
                busy_d = 1'b0;
            end
        end else if (start) begin
            cand0_d = ~({C_MAXN{1'b1}} << count);
            cand1_d = ~({C_MAXN{1'b1}} << count);
            k0_d    = (count_w - 1'b1) >> 1;
            k1_d    = count_w >> 1;
            z0_d    = count_w;
            z1_d    = count_w;
            // r0, r1: no clear, the C_BITS + 2 decisions shift every old bit out
            step_d  = VB[SW-1:0] - 1'b1;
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
            // chunk counts by this cycle's decisions (outcome x), for both y
            c00_q   <= d0 ? n010 : n000;
            c01_q   <= d0 ? n011 : n001;
            c10_q   <= d1 ? n110 : n100;
            c11_q   <= d1 ? n111 : n101;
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
