// matinv6x6 reciprocal unit: the one divider of the core and who gets it. It makes
// q_r = 1/s_r for each input row (scaled pivoting, first) and pivinv = 1/pivot for each
// step, tags every division with what it is for, and keeps the current step's pivinv.
//
// Interface: a pivot known in a clock (pv_set, its step and value) is held until the
// divider takes it; with C_BYPASS it is also offered in the clock it is made. q
// requests (q_want, row q_row, operand q_x) have priority and are taken with q_taken.
// Out: q results (q_valid, q_res_row, res), the step's reciprocal as it leaves the unit
// (recip_now, recip_now_step; recip_due: within C_AHEAD clocks, counting, when C_AHEAD
// >= C_DIV_LATENCY, the pivot the divider takes in this clock) and as stored (pivinv,
// pivinv_for: its step, 7 none), the unit's flags (res_valid, res_flags), and
// zero_pivot: a zero pivot went to the divider (singular). kill (frame start) cancels
// the old frame's requests and divisions, not the one it starts itself.
//
// Parameters: C_RECIP (1 fp32_recip, 0 fp32_div with a = 1.0: same bits),
// C_DIV_RADIX_BITS and C_DIV_LATENCY (passed to the unit, which checks them), C_BYPASS,
// C_AHEAD (>= 0).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_pivinv #(
    // 1: fp32_recip, 0: fp32_div(1.0, x)
    parameter integer C_RECIP          = 1,
    // quotient bits per clock (1, 2 or 4)
    parameter integer C_DIV_RADIX_BITS = 2,
    // clocks from acceptance to result
    parameter integer C_DIV_LATENCY    = 17,
    // 1: offer a pivot to the divider in the clock it is known
    parameter integer C_BYPASS         = 0,
    // recip_due looks this many clocks ahead (a scale's issue to the clock that takes
    // the reciprocal: its operand selection, or with matinv6x6's C_PRODUCT_FIRST its
    // second multiplier's operand register)
    parameter integer C_AHEAD          = 1
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        kill,

    // requests
    input  wire        pv_set,           // the pivot of step pv_set_step is known now
    input  wire [2:0]  pv_set_step,
    input  wire [31:0] pv_set_val,
    input  wire        q_want,           // q of row q_row wanted (operand q_x)
    input  wire [2:0]  q_row,
    input  wire [31:0] q_x,
    output wire        q_taken,

    // results
    output wire        res_valid,        // a division result leaves the unit
    output wire [31:0] res,
    output wire [4:0]  res_flags,
    output wire        q_valid,          // ... and it is q of row q_res_row
    output wire [2:0]  q_res_row,
    output wire        recip_now,        // ... or the pivinv of step recip_now_step
    output wire [2:0]  recip_now_step,
    output wire [5:0]  recip_due,        // bit s: step s's pivinv leaves within C_AHEAD
    output wire [31:0] pivinv,           // stored pivinv, of step pivinv_for (7: none)
    output wire [2:0]  pivinv_for,
    output wire        zero_pivot        // a +-0 pivot goes to the divider now
);

    localparam integer D = C_DIV_LATENCY;
    localparam [31:0] F_ONE     = 32'h3F80_0000;
    localparam [2:0]  STEP_NONE = 3'd7;

    // division tag {is_q, row or step}
    localparam integer DT_IDX = 0;
    localparam integer DT_Q   = 3;
    localparam integer DTW    = 4;

    // the stages recip_due looks at: every one when C_AHEAD reaches past the divider
    localparam integer AH = (C_AHEAD < D) ? C_AHEAD : D - 1;
    // 1: also the pivot taken in this clock (its result is C_DIV_LATENCY clocks away)
    localparam integer AH_NOW = (C_AHEAD >= D) ? 1 : 0;

    initial begin
        if (C_AHEAD < 0) begin
            $display("matinv_pivinv: C_AHEAD = %0d, must be >= 0", C_AHEAD);
            $finish;
        end
    end

    // ---------------------------------------------------------------- requests
    reg         pv_req_q, pv_req_d;     // the reciprocal of step pv_step_q's pivot is wanted
    reg  [2:0]  pv_step_q, pv_step_d;
    reg  [31:0] pv_val_q, pv_val_d;     // its pivot
    wire        div_ready;

    // kill only gates the requests; the operand is selected without it (it leaves a
    // flip-flop of wide fan-out, the operand goes through the divider's 3M adder): a
    // killed q request leaves nothing to issue in its clock (no pivot is made while a
    // row is being scored), and a pivot made while an old one waits (pv_req_q, killed
    // by this frame start) is stored and issued a clock later
    wire        q_go     = q_want && !kill;
    wire        pv_old   = pv_req_q && !kill;
    wire        pv_now   = (C_BYPASS != 0) && pv_set && !pv_req_q;
    wire        pv_want  = (pv_old || pv_now) && !q_go;
    wire [2:0]  pv_step  = pv_req_q ? pv_step_q : pv_set_step;
    wire [31:0] pv_value = (C_BYPASS == 0 || pv_req_q) ? pv_val_q : pv_set_val;
    wire [31:0] div_x    = q_want ? q_x : pv_value;
    wire        div_go   = (q_go || pv_want) && div_ready;

    assign q_taken    = div_go && q_go;
    assign zero_pivot = div_go && pv_want && !q_go && pv_value[30:0] == 31'd0;

    always @* begin
        pv_req_d  = pv_req_q;
        pv_step_d = pv_step_q;
        pv_val_d  = pv_val_q;
        if (pv_set && !(div_go && pv_now && !q_go)) begin
            pv_req_d = 1'b1;                        // made now, issued later
        end else if (kill || (div_go && pv_want)) begin
            pv_req_d = 1'b0;
        end
        if (pv_set && !(pv_old && !div_go)) begin
            pv_step_d = pv_set_step;
            pv_val_d  = pv_set_val;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            pv_req_q <= 1'b0;
        end else begin
            pv_req_q <= pv_req_d;
        end
        pv_step_q <= pv_step_d;
        pv_val_q  <= pv_val_d;
    end

    // ---------------------------------------------------------------- the unit
    wire div_ov;

    generate
        if (C_RECIP != 0) begin : g_recip
            fp32_recip #(
                .C_RADIX_BITS(C_DIV_RADIX_BITS),
                .C_LATENCY(C_DIV_LATENCY)
            ) u_div (
                .clk(clk),
                .rst(rst),
                .in_valid(q_go || pv_want),
                .in_ready(div_ready),
                .in_x(div_x),
                .out_valid(div_ov),
                .out_result(res),
                .out_flags(res_flags)
            );
        end else begin : g_fp32_div
            fp32_div #(
                .C_RADIX_BITS(C_DIV_RADIX_BITS),
                .C_LATENCY(C_DIV_LATENCY)
            ) u_div (
                .clk(clk),
                .rst(rst),
                .in_valid(q_go || pv_want),
                .in_ready(div_ready),
                .in_a(F_ONE),
                .in_b(div_x),
                .out_valid(div_ov),
                .out_result(res),
                .out_flags(res_flags)
            );
        end
    endgenerate

    // ---------------------------------------------------------------- tags
    // One stage per clock of the division; stage 0 takes the division a frame start
    // issues itself, kill clears the others. Stage D-1 is the result's; stages D-1-j,
    // j <= C_AHEAD, are the divisions that end within C_AHEAD clocks (recip_due).
    reg  [D-1:0]     dtv_q, dtv_d;
    reg  [DTW*D-1:0] dtt_q, dtt_d;
    wire [DTW-1:0]   dt0_tag = q_go ? {1'b1, q_row} : {1'b0, pv_step};
    wire [DTW-1:0]   dtl_tag = dtt_q[DTW*(D-1) +: DTW];
    reg  [5:0]       due;

    always @* begin : tag_pipe
        integer j;
        reg [DTW-1:0] t;
        dtv_d = {dtv_q[D-2:0] & {(D-1){!kill}}, div_go};
        dtt_d = {dtt_q[DTW*(D-1)-1:0], dt0_tag};
        due   = 6'd0;
        for (j = 0; j <= AH; j = j + 1) begin
            t = dtt_q[DTW*(D-1-j) +: DTW];
            if (dtv_q[D-1-j] && !kill && !t[DT_Q] && t[DT_IDX +: 3] < 3'd6) begin
                due[t[DT_IDX +: 3]] = 1'b1;
            end
        end
        // the pivot going to the divider now (not a q: one goes first then)
        if (AH_NOW != 0 && div_go && !q_go && pv_step < 3'd6) begin
            due[pv_step] = 1'b1;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            dtv_q <= {D{1'b0}};
        end else begin
            dtv_q <= dtv_d;
        end
        dtt_q <= dtt_d;
    end

    assign res_valid      = dtv_q[D-1] && !kill;
    assign q_valid        = res_valid && dtl_tag[DT_Q];
    assign q_res_row      = dtl_tag[DT_IDX +: 3];
    assign recip_now      = res_valid && !dtl_tag[DT_Q];
    assign recip_now_step = dtl_tag[DT_IDX +: 3];
    assign recip_due      = due;

    // ---------------------------------------------------------------- pivinv
    reg  [31:0] pivinv_q, pivinv_d;
    reg  [2:0]  pivinv_for_q, pivinv_for_d;

    always @* begin
        pivinv_d     = recip_now ? res : pivinv_q;
        pivinv_for_d = recip_now ? recip_now_step : pivinv_for_q;
    end

    always @(posedge clk) begin
        if (rst || kill) begin
            pivinv_for_q <= STEP_NONE;
        end else begin
            pivinv_for_q <= pivinv_for_d;
        end
        pivinv_q <= pivinv_d;
    end

    assign pivinv     = pivinv_q;
    assign pivinv_for = pivinv_for_q;

    wire unused = div_ov;

endmodule

`resetall
