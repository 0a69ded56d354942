// Unpack one binary32 operand for fp32_mul and fp32_div (combinational): class bits,
// and the significand with its biased exponent, so that
//   |value| = out_sig * 2^(out_exp - 127 - 23)   for every finite nonzero operand.
// C_NORMALISE = 1: a subnormal's significand is shifted up until its MSB is at bit 23
// and its exponent goes below 1 by the same amount (leading-zero count + shifter);
// 0: the significand as stored (hidden bit 0 for a subnormal, exponent 1).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fp32_unpack #(
    // 1: normalise subnormal significands; 0: leave them as stored
    parameter integer C_NORMALISE = 1
) (
    input  wire [31:0]       in_word,

    output wire              out_sign,
    output wire              out_zero,
    output wire              out_inf,
    output wire              out_nan,
    // signalling NaN (quiet bit 22 clear)
    output wire              out_snan,
    // significand; normalised (C_NORMALISE = 1): MSB (bit 23) set unless zero
    output wire [23:0]       out_sig,
    // biased exponent of out_sig: -22 .. 254 (normalised), 1 .. 254 (as stored)
    output wire signed [9:0] out_exp
);

    initial begin
        if (C_NORMALISE != 0 && C_NORMALISE != 1) begin
            $display("fp32_unpack: C_NORMALISE = %0d, must be 0 or 1", C_NORMALISE);
            $finish;
        end
    end

    wire [7:0]  exp       = in_word[30:23];
    wire [22:0] frac      = in_word[22:0];
    wire        exp_zero  = (exp == 8'd0);
    wire        exp_ones  = (exp == 8'hFF);
    wire        frac_zero = (frac == 23'd0);
    wire [23:0] sig       = {!exp_zero, frac};
    wire [4:0]  lz;

    generate
        if (C_NORMALISE != 0) begin : g_norm
            lzc #(.C_WIDTH(24), .C_COUNT_WIDTH(5)) u_lzc (.in_data(sig), .out_count(lz));
        end else begin : g_stored
            assign lz = 5'd0;
        end
    endgenerate

    assign out_sign = in_word[31];
    assign out_zero = exp_zero && frac_zero;
    assign out_inf  = exp_ones && frac_zero;
    assign out_nan  = exp_ones && !frac_zero;
    assign out_snan = exp_ones && !frac_zero && !frac[22];
    assign out_sig  = sig << lz;
    // subnormals have the exponent of the smallest normal, 1
    assign out_exp  = $signed({2'b00, exp[7:1], exp[0] | exp_zero}) - $signed({5'd0, lz});

endmodule

`resetall
