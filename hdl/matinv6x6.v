// FSL-attached 6x6 matrix inverse by Gauss-Jordan elimination in IEEE-754 binary32
// (docs/design.md §4.1: frame formats, status word, algorithm and schedule), bit-exact
// with its software model ncu.linalg.gauss_jordan_inv. Cycle counts: `make latency`;
// area: `make area`.
//
// The top is the block diagram; the parts are in hdl/matinv/:
//   matinv_frame_rx   FSL slave: input words to (row, column), frame start/restart;
//                     with C_FRAME_BUFFERS = 2 through an input buffer (the next frame)
//   matinv_banks      the matrix: two ping-pong memories of C_LANES banks (ram_sdp),
//                     with C_FRAME_BUFFERS = 2 a third for the result being sent
//   matinv_seq        the schedule: row ops in order, one group per clock; scoreboard
//   matinv_lanes      the arithmetic: operand stage, C_LANES fp32_mul -> fp32_addsub
//   matinv_pivinv     the divider (fp32_recip or fp32_div): q_r and 1/pivot per step
//   matinv_pivot      the pivot of each step (diagonal, or scaled partial pivoting)
//   matinv_status     sticky flags and the status word
//   matinv_frame_tx   FSL master: the inverse row-major, then the status word
//   matinv_handoff    C_FRAME_BUFFERS = 2: the frame being sent, apart from the
//                     sequencer's, so that the next frame starts while it drains
// A row op is issued (seq), its group read (banks), computed (lanes) and written back
// (banks) C_MUL_LATENCY + C_ADD_LATENCY clocks after its read; the write-back advances
// the scoreboard that the next step, the pivot search and the output wait on. With two
// frame buffers the next frame is read while one computes, and starts once the last
// row op is issued (docs/design.md §4.1): back to back, a frame per compute time.
//
// Interface: fsl_v20 slave (input frame) and master (output frame) on FSL_Clk; FSL_S_Clk
// and FSL_M_Clk exist for EDK's asynchronous mode and are not used.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv6x6 #(
    // 0: no pivoting (the thesis' choice, for SPD innovation covariances); 1: scaled
    // partial pivoting (docs/design.md §4.1), for general matrices
    parameter integer C_PIVOT = 0,
    // multiply-subtract lanes: columns of a row operation done per clock (1, 2, 3 or 6)
    parameter integer C_LANES = 1,
    // fp32_mul pipeline depth (clocks), passed to the core (which checks it)
    parameter integer C_MUL_LATENCY = 7,
    // fp32_addsub pipeline depth (clocks), passed to the core (which checks it)
    parameter integer C_ADD_LATENCY = 6,
    // reciprocal unit: 1 fp32_recip (1/x only, a third of fp32_div's area), 0 the
    // general fp32_div of hdl/fp with a = 1.0; both are correctly rounded (same bits)
    parameter integer C_RECIP = 1,
    // its quotient bits per clock (1, 2 or 4), passed to it
    parameter integer C_DIV_RADIX_BITS = 2,
    // its latency (clocks from acceptance to result), passed to it (which checks it:
    // fp32_recip iterations + 2 or + 3 (29|30 / 16|17 / 9|10 for 1 / 2 / 4 bits),
    // fp32_div iterations + 2 .. + 5 (28..31 / 15..18 / 9..12))
    parameter integer C_DIV_LATENCY = 17,
    // matrix memories (2 x C_LANES banks of 6 x 6 / C_LANES words), ram_sdp's
    // C_MEM_STYLE: 0 automatic (by bank depth), 1 block RAM, 2 LUT (distributed) RAM
    parameter integer C_MEM_STYLE = 1,
    // 1: register the memory words before the operand selection (the memory's output
    // register), 0: select the operands from the memory outputs
    parameter integer C_READ_REG = 1,
    // 1: register the operands in front of the multipliers, 0: multiply them as selected
    parameter integer C_OPERAND_REG = 1,
    // 1: one frame at a time (the link waits for the status word); 2: an input buffer
    // and an output memory, so that the next frame is read while one computes and
    // starts while it drains and is sent (docs/design.md §4.1)
    parameter integer C_FRAME_BUFFERS = 2,
    // 0: elim m[r][j] - m[c][j] * m[r][c] with the scaled pivot row (NR's order); 1:
    // m[r][j] - (m'[c][j] * m[r][c]) * pivinv with the row before scaling, so that the
    // product does not wait for the reciprocal (a second multiplier per lane; other
    // rounding, the model's product_first; without pivoting, 2+ lanes; docs/design.md §4.1)
    parameter integer C_PRODUCT_FIRST = 0
) (
    input  wire        FSL_Clk,
    input  wire        FSL_Rst,

    // input link (slave side): the matrix
    input  wire        FSL_S_Clk,
    output wire        FSL_S_Read,
    input  wire [31:0] FSL_S_Data,
    input  wire        FSL_S_Control,
    input  wire        FSL_S_Exists,

    // output link (master side): the inverse, then the status word
    input  wire        FSL_M_Clk,
    output wire        FSL_M_Write,
    output wire [31:0] FSL_M_Data,
    output wire        FSL_M_Control,
    input  wire        FSL_M_Full
);

    initial begin
        if (C_PIVOT != 0 && C_PIVOT != 1) begin
            $display("matinv6x6: C_PIVOT = %0d, must be 0 or 1", C_PIVOT);
            $finish;
        end
        if (C_LANES != 1 && C_LANES != 2 && C_LANES != 3 && C_LANES != 6) begin
            $display("matinv6x6: C_LANES = %0d, must be 1, 2, 3 or 6", C_LANES);
            $finish;
        end
        if (C_MUL_LATENCY < 1 || C_ADD_LATENCY < 1 || C_DIV_LATENCY < 2) begin
            $display("matinv6x6: C_MUL_LATENCY, C_ADD_LATENCY must be >= 1, C_DIV_LATENCY >= 2");
            $finish;
        end
        if (C_RECIP != 0 && C_RECIP != 1) begin
            $display("matinv6x6: C_RECIP = %0d, must be 0 or 1", C_RECIP);
            $finish;
        end
        if (C_MEM_STYLE < 0 || C_MEM_STYLE > 2) begin
            $display("matinv6x6: C_MEM_STYLE = %0d, must be 0, 1 or 2", C_MEM_STYLE);
            $finish;
        end
        if (C_READ_REG < 0 || C_READ_REG > 1 || C_OPERAND_REG < 0 || C_OPERAND_REG > 1) begin
            $display("matinv6x6: C_READ_REG = %0d, C_OPERAND_REG = %0d, must be 0 or 1",
                     C_READ_REG, C_OPERAND_REG);
            $finish;
        end
        if (C_FRAME_BUFFERS != 1 && C_FRAME_BUFFERS != 2) begin
            $display("matinv6x6: C_FRAME_BUFFERS = %0d, must be 1 or 2", C_FRAME_BUFFERS);
            $finish;
        end
        if (C_PRODUCT_FIRST != 0 && (C_PRODUCT_FIRST != 1 || C_PIVOT != 0 || C_LANES < 2)) begin
            $display("matinv6x6: C_PRODUCT_FIRST = %0d, must be 0, or 1 with C_PIVOT = 0 and C_LANES >= 2",
                     C_PRODUCT_FIRST);
            $finish;
        end
    end


    // With 2 or more lanes the per-step chain (pivot -> divide -> scale -> multiply ->
    // subtract) limits the latency: then a pivot goes to the divider in the clock it is
    // written and a scale starts a clock before its reciprocal arrives (bypass muxes).
    // With one lane a step's 36 issue clocks are the limit and they are left out.
    localparam integer BYPASS = (C_LANES >= 2) ? 1 : 0;
    // clocks from a row op's issue to the clock that takes the reciprocal: the scale's
    // operand selection, or with C_PRODUCT_FIRST the second multipliers' operand (a
    // register loaded the clock before the first multipliers' product comes)
    localparam integer AHEAD = 1 + C_READ_REG +
                               ((C_PRODUCT_FIRST != 0) ? C_OPERAND_REG + C_MUL_LATENCY - 1 : 0);

    wire clk = FSL_Clk;
    wire rst = FSL_Rst;
    wire unused_clk = FSL_S_Clk ^ FSL_M_Clk;

    // ---------------------------------------------------------------- wires
    // input words; kill = a frame start clears every part's state
    wire        kill;
    wire        in_word;
    wire [31:0] in_data;
    wire [2:0]  in_row;
    wire [2:0]  in_col;
    wire        frame_open;
    wire        frame_run;
    wire [7:0]  discards;
    wire        status_sent;
    // issue (sequencer -> banks, lanes)
    wire        ro_start;
    wire        ro_issue;
    wire        ro_active;
    wire [2:0]  iss_phys;
    wire [2:0]  iss_grp;
    wire        iss_scale;
    wire        iss_last;
    wire [2:0]  step;
    wire [17:0] rows;                       // scoreboard
    // memories
    wire [32*C_LANES-1:0] rd0;
    wire [32*C_LANES-1:0] rd1;
    wire        out_on;
    wire [2:0]  out_phys;
    wire [2:0]  out_grp;
    // lanes: products and write-back
    wire        mo_valid;
    wire        mo_score;
    wire [2:0]  mo_pos;
    wire [31:0] mo_res;                     // lane 0's product (scores)
    wire [5*C_LANES-1:0]  mul_flags;
    wire        wb_valid;
    wire [2:0]  wb_phys;
    wire [2:0]  wb_grp;
    wire [2:0]  wb_step;
    wire        wb_last;
    wire [32*C_LANES-1:0] wb_data;
    wire [5*C_LANES-1:0]  add_flags;
    // pivot search and divider
    wire        score_issue;
    wire [2:0]  score_pos;
    wire [2:0]  score_step;
    wire [31:0] score_a;
    wire [31:0] score_b;
    wire        q_want;
    wire [2:0]  q_row;
    wire [31:0] q_x;
    wire        q_taken;
    wire        q_valid;
    wire [2:0]  q_res_row;
    wire        pv_set;
    wire [2:0]  pv_set_step;
    wire [31:0] pv_set_val;
    wire [17:0] ptr;
    wire [17:0] colmap;
    wire        res_valid;
    wire [31:0] res;
    wire [4:0]  res_flags;
    wire        recip_now;
    wire [2:0]  recip_now_step;
    wire [5:0]  recip_due;
    wire [31:0] pivinv;
    wire [2:0]  pivinv_for;
    wire        zero_pivot;
    wire [31:0] status;
    // the frame being sent (two buffers: matinv_handoff; one: the sequencer's)
    wire [32*C_LANES-1:0] rdo;
    wire        tx_run;
    wire [2:0]  tx_step;
    wire [17:0] tx_rows;
    wire [17:0] tx_ptr;
    wire [17:0] tx_colmap;
    wire [7:0]  tx_disc;
    wire        out_free;
    wire        tail;
    wire        hold;
    wire        tx_owns;

    // ---------------------------------------------------------------- FSL in
    matinv_frame_rx #(.C_FRAME_BUFFERS(C_FRAME_BUFFERS), .C_MEM_STYLE(C_MEM_STYLE)) u_rx (
        .clk(clk), .rst(rst),
        .s_exists(FSL_S_Exists), .s_control(FSL_S_Control), .s_data(FSL_S_Data),
        .s_read(FSL_S_Read),
        .in_start(kill), .in_word(in_word), .in_row(in_row), .in_col(in_col),
        .in_data(in_data),
        .status_sent(status_sent), .eng_done(step == 3'd6), .tail(tail),
        .frame_open(frame_open), .frame_run(frame_run), .discards(discards));

    // ---------------------------------------------------------------- the matrix
    matinv_banks #(
        .C_LANES(C_LANES),
        .C_MEM_STYLE(C_MEM_STYLE),
        .C_FRAME_BUFFERS(C_FRAME_BUFFERS)
    ) u_banks (
        .clk(clk),
        .in_word(in_word), .in_row(in_row), .in_col(in_col), .in_data(in_data),
        .wb_valid(wb_valid), .wb_phys(wb_phys), .wb_grp(wb_grp), .wb_step(wb_step),
        .wb_data(wb_data),
        .iss_phys(iss_phys), .iss_grp(iss_grp),
        .out_on(out_on), .out_phys(out_phys), .out_grp(out_grp),
        .rd0(rd0), .rd1(rd1), .rdo(rdo));

    // ---------------------------------------------------------------- the algorithm
    matinv_seq #(
        .C_LANES(C_LANES),
        .C_MUL_LATENCY(C_MUL_LATENCY),
        .C_BYPASS(BYPASS),
        .C_OPERAND_REG(C_OPERAND_REG),
        .C_FRAME_BUFFERS(C_FRAME_BUFFERS),
        .C_PRODUCT_FIRST(C_PRODUCT_FIRST)
    ) u_seq (
        .clk(clk), .rst(rst), .kill(kill), .frame_open(frame_open && !hold),
        .out_free(out_free),
        .score_issue(score_issue), .ro_start(ro_start), .ro_issue(ro_issue),
        .ro_active(ro_active), .iss_phys(iss_phys), .iss_grp(iss_grp),
        .iss_scale(iss_scale), .iss_last(iss_last), .step(step),
        .pivinv_for(pivinv_for), .recip_due(recip_due),
        .ptr(ptr),
        .in_word(in_word), .in_row(in_row), .in_col(in_col),
        .wb_valid(wb_valid), .wb_last(wb_last), .wb_phys(wb_phys), .wb_step(wb_step),
        .rows(rows));

    matinv_pivot #(.C_PIVOT(C_PIVOT), .C_LANES(C_LANES)) u_pivot (
        .clk(clk), .rst(rst), .kill(kill),
        .in_word(in_word), .in_row(in_row), .in_col(in_col), .in_data(in_data),
        .wb_valid(wb_valid), .wb_phys(wb_phys), .wb_grp(wb_grp), .wb_step(wb_step),
        .wb_data(wb_data),
        .rows(rows), .ro_active(ro_active || hold),
        .score_issue(score_issue), .score_pos(score_pos), .score_step(score_step),
        .score_a(score_a), .score_b(score_b),
        .mo_valid(mo_valid), .mo_score(mo_score), .mo_pos(mo_pos), .mo_res(mo_res),
        .q_want(q_want), .q_row(q_row), .q_x(q_x), .q_taken(q_taken), .q_valid(q_valid),
        .q_res_row(q_res_row), .div_res(res),
        .pv_set(pv_set), .pv_set_step(pv_set_step), .pv_set_val(pv_set_val),
        .ptr(ptr), .colmap(colmap));

    // ---------------------------------------------------------------- the arithmetic
    matinv_pivinv #(
        .C_RECIP(C_RECIP),
        .C_DIV_RADIX_BITS(C_DIV_RADIX_BITS),
        .C_DIV_LATENCY(C_DIV_LATENCY),
        .C_BYPASS(BYPASS),
        .C_AHEAD(AHEAD)
    ) u_pivinv (
        .clk(clk), .rst(rst), .kill(kill),
        .pv_set(pv_set), .pv_set_step(pv_set_step), .pv_set_val(pv_set_val),
        .q_want(q_want), .q_row(q_row), .q_x(q_x), .q_taken(q_taken),
        .res_valid(res_valid), .res(res), .res_flags(res_flags),
        .q_valid(q_valid), .q_res_row(q_res_row),
        .recip_now(recip_now), .recip_now_step(recip_now_step),
        .recip_due(recip_due),
        .pivinv(pivinv), .pivinv_for(pivinv_for), .zero_pivot(zero_pivot));

    matinv_lanes #(
        .C_LANES(C_LANES),
        .C_MUL_LATENCY(C_MUL_LATENCY),
        .C_ADD_LATENCY(C_ADD_LATENCY),
        .C_BYPASS(BYPASS),
        .C_READ_REG(C_READ_REG),
        .C_OPERAND_REG(C_OPERAND_REG),
        .C_PRODUCT_FIRST(C_PRODUCT_FIRST)
    ) u_lanes (
        .clk(clk), .rst(rst), .kill(kill && !tail),
        .ro_issue(ro_issue), .ro_start(ro_start), .iss_scale(iss_scale),
        .iss_last(iss_last), .iss_phys(iss_phys), .iss_grp(iss_grp), .step(step),
        .score_issue(score_issue), .score_pos(score_pos), .score_step(score_step),
        .score_a(score_a), .score_b(score_b),
        .rd0(rd0), .rd1(rd1),
        .pivinv(pivinv), .recip_now(recip_now), .recip_now_step(recip_now_step),
        .recip_res(res),
        .mo_valid(mo_valid), .mo_score(mo_score), .mo_pos(mo_pos),
        .mo_res(mo_res), .mul_flags(mul_flags),
        .wb_valid(wb_valid), .wb_phys(wb_phys), .wb_grp(wb_grp), .wb_step(wb_step),
        .wb_last(wb_last), .wb_data(wb_data), .add_flags(add_flags));

    // ---------------------------------------------------------------- flags, FSL out
    matinv_status #(.C_LANES(C_LANES), .C_FRAME_BUFFERS(C_FRAME_BUFFERS)) u_status (
        .clk(clk), .rst(rst), .kill(kill),
        .in_word(in_word), .in_data(in_data), .zero_pivot(zero_pivot),
        .res_valid(res_valid), .res_flags(res_flags),
        .mo_valid(mo_valid), .mo_score(mo_score), .mul_flags(mul_flags),
        .wb_valid(wb_valid), .add_flags(add_flags),
        .discards(tx_disc), .tx_owns(tx_owns), .tail(tail), .status_sent(status_sent),
        .status(status));

    generate
        if (C_FRAME_BUFFERS == 2) begin : g_handoff
            matinv_handoff u_handoff (
                .clk(clk), .rst(rst), .kill(kill),
                .step(step), .wb_valid(wb_valid), .wb_last(wb_last), .wb_step(wb_step),
                .wb_phys(wb_phys), .ptr(ptr), .colmap(colmap), .disc(discards),
                .status_sent(status_sent), .tx_run(tx_run), .tx_rows(tx_rows),
                .tx_ptr(tx_ptr), .tx_colmap(tx_colmap), .tx_disc(tx_disc),
                .out_free(out_free), .tail(tail), .hold(hold), .tx_owns(tx_owns));
            // the transmitter sees its frame at the last step: memory reads are its own
            assign tx_step = 3'd5;

            wire unused_run = frame_run;
        end else begin : g_direct
            assign tx_run    = frame_run;
            assign tx_step   = step;
            assign tx_rows   = rows;
            assign tx_ptr    = ptr;
            assign tx_colmap = colmap;
            assign tx_disc   = discards;
            assign out_free  = 1'b1;
            assign tail      = 1'b0;
            assign hold      = 1'b0;
            assign tx_owns   = 1'b0;
        end
    endgenerate

    matinv_frame_tx #(.C_LANES(C_LANES)) u_tx (
        .clk(clk), .rst(rst),
        .frame_run(tx_run), .step(tx_step), .rows(tx_rows),
        .out_on(out_on), .out_phys(out_phys), .out_grp(out_grp), .rd0(rdo),
        .ptr(tx_ptr), .colmap(tx_colmap), .status(status),
        .m_full(FSL_M_Full), .m_write(FSL_M_Write), .m_data(FSL_M_Data),
        .m_control(FSL_M_Control), .status_sent(status_sent));

endmodule

`resetall
