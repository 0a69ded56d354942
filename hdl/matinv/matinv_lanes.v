// matinv6x6 lanes: the arithmetic. C_LANES lanes of fp32_mul -> fp32_addsub behind an
// operand stage, with the tags that travel beside them (docs/design.md §4.1).
//
// Stage 1 is the clock after an issue: the memory words of the issued group arrive
// (C_READ_REG = 1 registers both memories' words once more). The operand stage then
// forms, per lane holding column j of row r in step c:
//   scale  m[c][j] * pivinv, then (-0) + product     (column c itself: 1.0 * pivinv)
//   elim   m[r][j] - m[c][j] * dum                   (column c itself: 0 - ...)
//   score  |m[p][c]| * q_p on lane 0 (pivot search), not added
// and C_OPERAND_REG = 1 registers the operands in front of the multipliers.
// C_PRODUCT_FIRST = 1 puts a second multiplier behind each lane's first (its product
// straight from the first's output register, the reciprocal from a register):
//   scale  (m[c][j] * 1.0) * pivinv, then (-0) + product  (x * 1.0 is x, exactly)
//   elim   m[r][j] - (m[c][j] * dum) * pivinv             (column c: 0 - (1.0 * dum) * ..)
// so that an elim's first product does not wait for the reciprocal (docs/design.md
// §4.1); m[c][*] is then the pivot row as the scale read it, caught at its operand stage,
// and the reciprocals of two steps are kept (an elim of step c may meet the
// reciprocal of step c+1 arriving). dum =
// m[r][c] comes from the op's first read (the group holding column c). The scaled pivot
// row m[c][*] is caught at the multiplier outputs into a small buffer (LUT RAM, or a
// register with one group), or, with 2+ lanes, forwarded straight from them to the first
// elim. Every result reaches the write-back (wb_*) exactly C_OPERAND_REG + C_MUL_LATENCY +
// C_ADD_LATENCY clocks after its operand stage (C_PRODUCT_FIRST: C_MUL_LATENCY more). The tags' valid bits are the truth (the
// units' own out_valid is not used): kill (a frame start) empties the pipelines.
//
// Interface: issue (ro_*, iss_*, step) from matinv_seq, scores from matinv_pivot, the
// registered reads rd0 / rd1 of both memories (step c reads memory c mod 2), the
// reciprocal from matinv_pivinv. Out: products going to the adders (mo_*, lane 0's
// mo_res), results leaving the adders (wb_*), and each unit's flags for matinv_status
// (with C_PRODUCT_FIRST the two multipliers' flags of a product, together).
//
// Parameters: C_LANES (1, 2, 3, 6), C_MUL_LATENCY / C_ADD_LATENCY (passed to the
// units), C_BYPASS (1: the reciprocal may be taken from the divider output),
// C_READ_REG and C_OPERAND_REG (0 or 1: the two optional stages), C_PRODUCT_FIRST (0, 1:
// no scores then, matinv6x6 allows it without pivoting only).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_lanes #(
    // multiply-subtract lanes (1, 2, 3 or 6)
    parameter integer C_LANES       = 1,
    // fp32_mul pipeline depth (clocks)
    parameter integer C_MUL_LATENCY = 7,
    // fp32_addsub pipeline depth (clocks)
    parameter integer C_ADD_LATENCY = 6,
    // 1: a scale may take its reciprocal as it leaves the divider
    parameter integer C_BYPASS      = 0,
    // 1: register the memory words before the operand selection
    parameter integer C_READ_REG    = 1,
    // 1: register the operands in front of the multipliers
    parameter integer C_OPERAND_REG = 1,
    // 1: elim products m[c][j] * dum first, then times the reciprocal (second multiplier)
    parameter integer C_PRODUCT_FIRST = 0
) (
    input  wire                   clk,
    input  wire                   rst,
    input  wire                   kill,

    // row op issued (matinv_seq)
    input  wire                   ro_issue,
    input  wire                   ro_start,
    input  wire                   iss_scale,
    input  wire                   iss_last,
    input  wire [2:0]             iss_phys,
    input  wire [2:0]             iss_grp,
    input  wire [2:0]             step,

    // score issued (matinv_pivot)
    input  wire                   score_issue,
    input  wire [2:0]             score_pos,
    input  wire [2:0]             score_step,
    input  wire [31:0]            score_a,
    input  wire [31:0]            score_b,

    // memory words read for the issue of the previous clock
    input  wire [32*C_LANES-1:0]  rd0,
    input  wire [32*C_LANES-1:0]  rd1,

    // reciprocal of the step's pivot (matinv_pivinv)
    input  wire [31:0]            pivinv,
    input  wire                   recip_now,
    input  wire [2:0]             recip_now_step,
    input  wire [31:0]            recip_res,

    // products leaving the multipliers
    output wire                   mo_valid,
    output wire                   mo_score,       // a score (lane 0 only)
    output wire [2:0]             mo_pos,
    output wire [31:0]            mo_res,         // lane 0's product
    output wire [5*C_LANES-1:0]   mul_flags,

    // results leaving the adders: write-back
    output wire                   wb_valid,
    output wire [2:0]             wb_phys,
    output wire [2:0]             wb_grp,
    output wire [2:0]             wb_step,
    output wire                   wb_last,
    output wire [32*C_LANES-1:0]  wb_data,
    output wire [5*C_LANES-1:0]   add_flags
);

    localparam integer L  = C_LANES;
    localparam integer G  = (C_LANES >= 1 && C_LANES <= 6) ? 6 / C_LANES : 1;
    localparam integer GW = (G > 1) ? $clog2(G) : 1;
    localparam integer LW = (L > 1) ? $clog2(L) : 1;
    localparam integer M  = C_MUL_LATENCY;
    localparam integer A  = C_ADD_LATENCY;
    localparam integer R  = C_READ_REG;
    localparam integer P  = C_OPERAND_REG;
    localparam integer PF = (C_PRODUCT_FIRST != 0) ? 1 : 0;
    // clocks from the first multipliers' outputs to the adders' inputs: the second
    // multipliers
    localparam integer Q  = PF * M;
    localparam [2:0] L3 = L[2:0];
    // 1: the scaled pivot row may be forwarded from the multiplier outputs to the first
    // elim (matinv_seq's PROW_WAIT starts the elim then); not with 1 lane, where the
    // multiplexer would cost a fifth of the core's Spartan-3 LUTs (the smallest
    // configuration's budget) and the elim waits one clock per step instead
    localparam integer FWD = (PF == 0 && L >= 2 && G <= M + P) ? 1 : 0;

    localparam [31:0] F_ONE      = 32'h3F80_0000;
    localparam [31:0] F_NEG_ZERO = 32'h8000_0000;

    // kinds of operation
    localparam [1:0] K_SCALE = 2'd0;
    localparam [1:0] K_ELIM  = 2'd1;
    localparam [1:0] K_SCORE = 2'd2;

    // tag fields {kind, phys, grp, step, last, pos}: bit offsets
    localparam integer T_POS  = 0;
    localparam integer T_LAST = 3;
    localparam integer T_STEP = 4;
    localparam integer T_GRP  = 7;
    localparam integer T_PHYS = T_GRP + GW;
    localparam integer T_KIND = T_PHYS + 3;
    localparam integer TW     = T_KIND + 2;

    // column j -> its lane, j mod C_LANES (3 bits per column)
    localparam [17:0] LANE_TAB = (C_LANES == 1) ? 18'd0 :
                                 (C_LANES == 2) ? {3'd1, 3'd0, 3'd1, 3'd0, 3'd1, 3'd0} :
                                 (C_LANES == 3) ? {3'd2, 3'd1, 3'd0, 3'd2, 3'd1, 3'd0} :
                                                  {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0};

    function [LW-1:0] lane_of(input [2:0] col);
        lane_of = LANE_TAB[3*col +: LW];
    endfunction

    // column of lane `lane` in group `grp`
    function [2:0] col_of(input [GW-1:0] grp, input [2:0] lane);
        col_of = {{(3-GW){1'b0}}, grp} * L3 + lane;
    endfunction

    // word `lane` of an L-word bus
    function [31:0] lane32(input [32*L-1:0] bus, input [LW-1:0] lane);
        integer i;
        begin
            lane32 = bus[31:0];
            for (i = 1; i < L; i = i + 1) begin
                if (lane == i[LW-1:0]) lane32 = bus[32*i +: 32];
            end
        end
    endfunction

    // ================================================================ stage 1: read
    // the clock after issue: the memory words of the issued group arrive
    reg           s1_valid_q;
    reg  [1:0]    s1_kind_q;
    reg  [2:0]    s1_phys_q;
    reg  [GW-1:0] s1_grp_q;
    reg  [2:0]    s1_step_q;
    reg           s1_last_q;
    reg           s1_first_q;             // first group of its row op
    reg  [2:0]    s1_pos_q;
    reg  [31:0]   sc_a_q, sc_a_d;         // score operands |m[p][c]|, q_p
    reg  [31:0]   sc_b_q, sc_b_d;

    always @* begin
        sc_a_d = score_issue ? score_a : sc_a_q;
        sc_b_d = score_issue ? score_b : sc_b_q;
    end

    always @(posedge clk) begin
        if (rst || kill) begin
            s1_valid_q <= 1'b0;
        end else begin
            s1_valid_q <= ro_issue || score_issue;
        end
        s1_kind_q  <= score_issue ? K_SCORE : (iss_scale ? K_SCALE : K_ELIM);
        s1_phys_q  <= iss_phys;
        s1_grp_q   <= iss_grp[GW-1:0];
        s1_step_q  <= score_issue ? score_step : step;
        s1_last_q  <= iss_last;
        s1_first_q <= ro_start;
        s1_pos_q   <= score_pos;
        sc_a_q     <= sc_a_d;
        sc_b_q     <= sc_b_d;
    end

    // ================================================================ operand stage
    // C_READ_REG clocks after stage 1 (the read register, on both memories' words, so
    // that nothing lies between the memory and the register): the operands are formed
    // from the memory read by step op_step (memory op_step[0])
    localparam integer OPW = 2 + 3 + GW + 3 + 1 + 1 + 3 + 32 + 32 + 64 * L;

    wire          op_valid;
    wire [1:0]    op_kind;
    wire [2:0]    op_phys;
    wire [GW-1:0] op_grp;
    wire [2:0]    op_step;
    wire          op_last;
    wire          op_first;
    wire [2:0]    op_pos;
    wire [31:0]   op_sc_a;
    wire [31:0]   op_sc_b;
    wire [32*L-1:0] op_rd0;
    wire [32*L-1:0] op_rd1;

    delay_line #(.C_WIDTH(1), .C_DELAY(R), .C_RESET(1)) u_rd_valid (
        .clk(clk), .rst(rst || kill), .in_d(s1_valid_q), .out_q(op_valid));
    delay_line #(.C_WIDTH(OPW), .C_DELAY(R)) u_rd_reg (
        .clk(clk), .rst(rst),
        .in_d({s1_kind_q, s1_phys_q, s1_grp_q, s1_step_q, s1_last_q, s1_first_q, s1_pos_q,
               sc_a_q, sc_b_q, rd1, rd0}),
        .out_q({op_kind, op_phys, op_grp, op_step, op_last, op_first, op_pos,
                op_sc_a, op_sc_b, op_rd1, op_rd0}));

    wire [32*L-1:0] op_rd = op_step[0] ? op_rd1 : op_rd0;

    reg  [31:0]   dum_q, dum_d;           // m[r][c] of the elim row op
    wire [32*L-1:0] mul_res;              // products leaving the multipliers
    wire          mt_valid;               // ... their valid and tag
    wire [TW-1:0] mo_tag;
    wire [1:0]    mo_kind = mo_tag[T_KIND +: 2];
    wire [GW-1:0] mo_grp  = mo_tag[T_GRP +: GW];

    // dum: m[r][c] from the first read
    wire [31:0]   op_dum = op_first ? lane32(op_rd, lane_of(op_step)) : dum_q;
    // scaled pivot word leaving the multipliers now (forwarded to the first elim; only
    // possible when an elim can start before the scale has issued all its groups)
    wire          fwd    = (FWD != 0) && mt_valid && !kill && mo_kind == K_SCALE &&
                           mo_grp == op_grp;
    // the reciprocal leaving the divider now (a scale started before it arrived)
    wire [31:0]   op_pivinv = (C_BYPASS != 0 && recip_now && recip_now_step == op_step)
                              ? recip_res : pivinv;

    always @* begin
        dum_d = (op_valid && op_first && op_kind == K_ELIM) ? op_dum : dum_q;
    end

    always @(posedge clk) begin
        dum_q <= dum_d;
    end

    wire [TW-1:0] op_tag = {op_kind, op_phys, op_grp, op_step, op_last, op_pos};

    reg  [32*L-1:0] mul_a;
    reg  [32*L-1:0] mul_b;
    reg  [32*L-1:0] old_val;       // minuend (elim) or -0 (scale), for the adder
    reg  [L-1:0]    mul_valid;
    wire [32*L-1:0] prow_rd;       // scaled pivot row, the words of group op_grp

    always @* begin : operands
        integer k;
        reg        pc;             // this lane holds the pivot column c
        reg [31:0] rd;
        for (k = 0; k < L; k = k + 1) begin
            pc = (col_of(op_grp, k[2:0]) == op_step);
            rd = op_rd[32*k +: 32];
            mul_valid[k] = op_valid && (op_kind != K_SCORE || k == 0);
            case (op_kind)
                K_SCALE: begin
                    mul_a[32*k +: 32]   = pc ? F_ONE : rd;
                    mul_b[32*k +: 32]   = (PF != 0) ? F_ONE : op_pivinv;
                    old_val[32*k +: 32] = F_NEG_ZERO;
                end
                K_ELIM: begin
                    if (PF != 0) begin
                        mul_a[32*k +: 32] = pc ? F_ONE : prow_rd[32*k +: 32];
                    end else begin
                        mul_a[32*k +: 32] = fwd ? mul_res[32*k +: 32] : prow_rd[32*k +: 32];
                    end
                    mul_b[32*k +: 32]   = op_dum;
                    old_val[32*k +: 32] = pc ? 32'd0 : rd;
                end
                default: begin
                    mul_a[32*k +: 32]   = op_sc_a;
                    mul_b[32*k +: 32]   = op_sc_b;
                    old_val[32*k +: 32] = 32'd0;
                end
            endcase
        end
    end

    // the operand register (C_OPERAND_REG): the multipliers start from flip-flops
    wire [L-1:0]    mul_in_valid;
    wire [32*L-1:0] mul_in_a;
    wire [32*L-1:0] mul_in_b;

    delay_line #(.C_WIDTH(L), .C_DELAY(P), .C_RESET(1)) u_op_valid (
        .clk(clk), .rst(rst || kill), .in_d(mul_valid), .out_q(mul_in_valid));
    delay_line #(.C_WIDTH(64 * L), .C_DELAY(P)) u_op_reg (
        .clk(clk), .rst(rst), .in_d({mul_a, mul_b}), .out_q({mul_in_a, mul_in_b}));

    // ================================================================ lanes
    wire [32*L-1:0] old_dly;       // minuends, aligned with the products
    wire [L-1:0]    mul_ov;
    wire [L-1:0]    add_ov;
    wire [5*L-1:0]  m1_flags;      // the first multipliers' flags
    wire            m1_valid = mt_valid && !kill;
    wire            mo_scale = m1_valid && mo_kind == K_SCALE;
    // the scaled pivot row at the multiplier outputs, or (C_PRODUCT_FIRST) the pivot row
    // as the scale reads it
    wire            pw_en   = (PF != 0) ? (op_valid && op_kind == K_SCALE) : mo_scale;
    wire [GW-1:0]   pw_grp  = (PF != 0) ? op_grp : mo_grp;
    wire [32*L-1:0] pw_data = (PF != 0) ? op_rd : mul_res;
    // the products going to the adders (C_PRODUCT_FIRST: the second multipliers')
    wire            pt_valid;
    wire [TW-1:0]   po_tag;
    wire [2:0]      pre_step;
    wire [32*L-1:0] prod;
    wire            p_valid      = pt_valid && !kill;
    wire [1:0]      po_kind      = po_tag[T_KIND +: 2];
    wire            add_in_valid = p_valid && po_kind != K_SCORE;
    wire            add_sub      = (po_kind == K_ELIM);

    delay_line #(.C_WIDTH(32 * L), .C_DELAY(P + M + Q)) u_old_dly (
        .clk(clk), .rst(rst), .in_d(old_val), .out_q(old_dly));

    // C_PRODUCT_FIRST: the step of the products leaving the first multipliers in the
    // next clock (it chooses the reciprocal for the second)
    generate
        if (PF != 0) begin : g_pre_step
            delay_line #(.C_WIDTH(3), .C_DELAY(P + M - 1)) u_pre_step (
                .clk(clk), .rst(rst), .in_d(op_step), .out_q(pre_step));
        end else begin : g_no_pre_step
            assign pre_step = 3'd0;
        end
    endgenerate

    genvar gk;
    generate
        for (gk = 0; gk < L; gk = gk + 1) begin : g_lane
            // pivot row, words of this lane by group (LUT RAM, or a register)
            if (G > 1) begin : g_prow_ram
                (* ram_style = "distributed" *)
                reg [31:0] prow_mem [0:G-1];
                always @(posedge clk) begin
                    if (pw_en) begin
                        prow_mem[pw_grp] <= pw_data[32*gk +: 32];
                    end
                end
                assign prow_rd[32*gk +: 32] = prow_mem[op_grp];
            end else begin : g_prow_reg
                reg [31:0] prow_q, prow_d;
                always @* begin
                    prow_d = pw_en ? pw_data[32*gk +: 32] : prow_q;
                end
                always @(posedge clk) begin
                    prow_q <= prow_d;
                end
                assign prow_rd[32*gk +: 32] = prow_q;
            end

            fp32_mul #(
                .C_LATENCY(C_MUL_LATENCY)
            ) u_mul (
                .clk(clk),
                .rst(rst),
                .in_valid(mul_in_valid[gk]),
                .in_a(mul_in_a[32*gk +: 32]),
                .in_b(mul_in_b[32*gk +: 32]),
                .out_valid(mul_ov[gk]),
                .out_result(mul_res[32*gk +: 32]),
                .out_flags(m1_flags[5*gk +: 5])
            );

            if (PF != 0) begin : g_pf
                // second multiplier: the first's product times the reciprocal of its
                // step, loaded into b2_q in the clock before the product comes (the one
                // arriving then, or the stored one of that step's parity)
                reg  [31:0] piv0_q, piv0_d;     // reciprocal of the last even step
                reg  [31:0] piv1_q, piv1_d;     // ... odd step
                reg  [31:0] b2_q, b2_d;
                wire [4:0]  f1_dly;
                wire [4:0]  f2;
                wire        ov2;

                always @* begin
                    piv0_d = (recip_now && !recip_now_step[0]) ? recip_res : piv0_q;
                    piv1_d = (recip_now && recip_now_step[0]) ? recip_res : piv1_q;
                    if (recip_now && recip_now_step == pre_step) begin
                        b2_d = recip_res;
                    end else begin
                        b2_d = pre_step[0] ? piv1_q : piv0_q;
                    end
                end

                always @(posedge clk) begin
                    piv0_q <= piv0_d;
                    piv1_q <= piv1_d;
                    b2_q   <= b2_d;
                end

                fp32_mul #(
                    .C_LATENCY(C_MUL_LATENCY)
                ) u_mul2 (
                    .clk(clk),
                    .rst(rst),
                    .in_valid(mt_valid),
                    .in_a(mul_res[32*gk +: 32]),
                    .in_b(b2_q),
                    .out_valid(ov2),
                    .out_result(prod[32*gk +: 32]),
                    .out_flags(f2)
                );

                // the first product's flags, beside it
                delay_line #(.C_WIDTH(5), .C_DELAY(Q)) u_f1_dly (
                    .clk(clk), .rst(rst), .in_d(m1_flags[5*gk +: 5]), .out_q(f1_dly));

                assign mul_flags[5*gk +: 5] = f1_dly | f2;

                wire unused_pf = ov2;
            end else begin : g_one
                assign prod[32*gk +: 32]    = mul_res[32*gk +: 32];
                assign mul_flags[5*gk +: 5] = m1_flags[5*gk +: 5];
            end

            fp32_addsub #(
                .C_LATENCY(C_ADD_LATENCY)
            ) u_add (
                .clk(clk),
                .rst(rst),
                .in_valid(add_in_valid),
                .in_a(old_dly[32*gk +: 32]),
                .in_b(prod[32*gk +: 32]),
                .in_sub(add_sub),
                .out_valid(add_ov[gk]),
                .out_result(wb_data[32*gk +: 32]),
                .out_flags(add_flags[5*gk +: 5])
            );
        end
    endgenerate

    // ================================================================ tags
    wire          at_valid;
    wire [TW-1:0] ao_tag;

    delay_line #(.C_WIDTH(1), .C_DELAY(P + M), .C_RESET(1)) u_mul_valid (
        .clk(clk), .rst(rst || kill), .in_d(op_valid), .out_q(mt_valid));
    delay_line #(.C_WIDTH(TW), .C_DELAY(P + M)) u_mul_tag (
        .clk(clk), .rst(rst), .in_d(op_tag), .out_q(mo_tag));
    delay_line #(.C_WIDTH(1), .C_DELAY(Q), .C_RESET(1)) u_prod_valid (
        .clk(clk), .rst(rst || kill), .in_d(mt_valid), .out_q(pt_valid));
    delay_line #(.C_WIDTH(TW), .C_DELAY(Q)) u_prod_tag (
        .clk(clk), .rst(rst), .in_d(mo_tag), .out_q(po_tag));
    delay_line #(.C_WIDTH(1), .C_DELAY(A), .C_RESET(1)) u_add_valid (
        .clk(clk), .rst(rst || kill), .in_d(add_in_valid), .out_q(at_valid));
    delay_line #(.C_WIDTH(TW), .C_DELAY(A)) u_add_tag (
        .clk(clk), .rst(rst), .in_d(po_tag), .out_q(ao_tag));

    // none in a restart clock
    assign mo_valid = p_valid;
    assign mo_score = (po_kind == K_SCORE);
    assign mo_pos   = po_tag[T_POS +: 3];
    assign mo_res   = prod[31:0];
    assign wb_valid = at_valid && !kill;
    assign wb_phys  = ao_tag[T_PHYS +: 3];
    assign wb_grp   = {{(3-GW){1'b0}}, ao_tag[T_GRP +: GW]};
    assign wb_step  = ao_tag[T_STEP +: 3];
    assign wb_last  = ao_tag[T_LAST];

    wire unused = ^{iss_grp, mo_tag[T_PHYS +: 3], mo_tag[T_STEP +: 3], mo_tag[T_LAST],
                    po_tag[T_PHYS +: 3], po_tag[T_GRP +: GW], po_tag[T_STEP +: 3],
                    po_tag[T_LAST], ao_tag[T_KIND +: 2], ao_tag[T_POS +: 3], mul_ov, add_ov,
                    pw_grp, pre_step};

endmodule

`resetall
