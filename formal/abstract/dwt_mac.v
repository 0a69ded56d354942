// Abstract dwt_mac for the framing proofs (formal/*.sby read it instead of
// hdl/dwt/dwt_mac.v): the same module name, parameters and ports, and the real unit's
// control pipeline (valid, first/last and tag through the operand, partial-product,
// product, adder-tree and sum registers, every one advancing only when en = 1, so
// out_valid, out_tag and busy are exact), with the sum out_acc left undriven, so the
// proof script (setundef -undriven -anyseq) makes it free in every clock: the proof
// holds for any data and coefficients.
//
// Interface and parameters: as hdl/dwt/dwt_mac.v.

`resetall
`timescale 1ns / 1ps
`default_nettype none

// the results are left undriven on purpose (free in the proof)
/* verilator lint_off UNDRIVEN */
module dwt_mac #(
    // multipliers (products per cycle)
    parameter integer C_MACS = 10,
    // data operand width, 2..35
    parameter integer C_DW   = 27,
    // coefficient width
    parameter integer C_CW   = 18,
    // width of the tag carried along with each operation
    parameter integer C_TW   = 16
) (
    input  wire                   clk,
    input  wire                   rst,
    input  wire                   en,
    input  wire                   in_valid,
    input  wire                   in_first,
    input  wire                   in_last,
    input  wire [C_MACS*C_DW-1:0] in_data,
    input  wire [C_MACS*C_CW-1:0] in_coef,
    input  wire [C_DW+C_CW-1:0]   in_bias,
    input  wire [C_TW-1:0]        in_tag,
    output wire                   out_valid,
    output wire [C_DW+C_CW-1:0]   out_acc,
    output wire [C_TW-1:0]        out_tag,
    output wire                   busy
);

    initial begin
        if (C_MACS < 1) begin
            $display("dwt_mac: C_MACS = %0d, must be >= 1", C_MACS);
            $finish;
        end
        if (C_DW < 2 || C_DW > 35) begin
            $display("dwt_mac: C_DW = %0d, must be 2..35", C_DW);
            $finish;
        end
    end

    localparam integer LEVELS = $clog2(C_MACS);
    localparam integer DL     = (LEVELS > 1) ? LEVELS - 1 : 0;
    localparam integer KW     = 2 + C_TW;              // first, last, tag

    wire unused_ops = ^{in_data, in_coef, in_bias, in_first};

    reg [KW-1:0] k1_q;
    reg [KW-1:0] kp_q;
    reg [KW-1:0] k2_q;
    reg [KW-1:0] k3_q;
    reg [C_TW-1:0] t4_q;
    reg          v1_q;
    reg          vp_q;
    reg          v2_q;
    reg          v3_q;
    reg          v4_q;

    wire [KW-1:0] kt;
    wire          vt;
    wire          vt_busy;
    generate
        if (DL > 0) begin : g_delay
            reg [KW*DL-1:0] k_q;
            reg [DL-1:0]    v_q;
            integer         d;
            always @(posedge clk) begin
                if (en) begin
                    k_q[0 +: KW] <= k2_q;
                    for (d = 1; d < DL; d = d + 1) begin
                        k_q[d*KW +: KW] <= k_q[(d-1)*KW +: KW];
                    end
                end
            end
            always @(posedge clk) begin
                if (rst) begin
                    v_q <= {DL{1'b0}};
                end else if (en) begin
                    v_q[0] <= v2_q;
                    for (d = 1; d < DL; d = d + 1) begin
                        v_q[d] <= v_q[d-1];
                    end
                end
            end
            assign kt      = k_q[(DL-1)*KW +: KW];
            assign vt      = v_q[DL-1];
            assign vt_busy = |v_q;
        end else begin : g_nodelay
            assign kt      = k2_q;
            assign vt      = v2_q;
            assign vt_busy = 1'b0;
        end
    endgenerate

    wire            l3 = k3_q[KW-2];
    wire [C_TW-1:0] t3 = k3_q[C_TW-1:0];

    always @(posedge clk) begin
        if (en) begin
            k1_q <= {in_first, in_last, in_tag};
            kp_q <= k1_q;
            k2_q <= kp_q;
            k3_q <= kt;
            if (v3_q && l3) begin
                t4_q <= t3;
            end
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            v1_q <= 1'b0;
            vp_q <= 1'b0;
            v2_q <= 1'b0;
            v3_q <= 1'b0;
            v4_q <= 1'b0;
        end else if (en) begin
            v1_q <= in_valid;
            vp_q <= v1_q;
            v2_q <= vp_q;
            v3_q <= vt;
            v4_q <= v3_q && l3;
        end
    end

    assign out_valid = v4_q;
    assign out_tag   = t4_q;
    assign busy      = v1_q || vp_q || v2_q || vt_busy || v3_q || v4_q;

endmodule
/* verilator lint_on UNDRIVEN */

`resetall
