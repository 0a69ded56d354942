// FSL-attached 6x6 matrix inverse by Gauss-Jordan elimination in IEEE-754 binary32
// (DESIGN.md §4.1), bit-exact with its software model ncu.linalg.gauss_jordan_inv.
//
// Frames. In: 36 words A[0][0]..A[5][5] row-major, the first with FSL_S_Control = 1. A
// control word in mid-frame discards the partial frame and starts a new one; words with
// control = 0 while no frame is open are dropped (a run of them counts as one discarded
// partial frame). Out: the 36 words of inv(A) row-major (control 0), then the status
// word (control 1): bit 0 singular (a pivot is +-0), bit 1 invalid (a NaN in the input
// or produced by an operation), bit 2 overflow (an operation on finite operands rounded
// to +-Inf; 1/0 is a zero pivot, bit 0), bits 15:8 the number of discarded partial
// frames since the last status (saturating at 255). Every frame gets a complete output
// frame, whatever the data.
//
// Algorithm (Numerical Recipes' gaussj, in place; one step per column c = 0..5):
//   pivinv  = 1 / m[c][c]
//   m[c][j] = m'[c][j] * pivinv                 m'[c][c] = 1.0          ("scale" row op)
//   m[r][j] = m'[r][j] - m[c][j] * m[r][c]      m'[r][c] = +0, r != c   ("elim" row op)
// C_PIVOT = 1 adds scaled partial pivoting: q_r = 1/max_j|A[r][j]| per input row (during
// input); before step c the pivot row is the p >= c with the largest |m[p][c]|*q_p
// (binary32 product, compared as magnitudes, NaN lowest, ties to the lowest row). Rows
// are swapped through a row-pointer table and the result's columns are unscrambled on
// output through a column map (NR's column interchanges), so no data moves.
//
// Datapath: C_LANES lanes of fp32_mul -> fp32_addsub; a row operation takes G = 6 /
// C_LANES clocks (L columns per clock). Scale ops pass their product through the adder
// as (-0) + p, so every result is written back C_MUL_LATENCY + C_ADD_LATENCY clocks
// after its read, and the scaled pivot row is also caught at the multiplier output
// (forwarded to the next row op). One reciprocal unit (fp32_recip, or fp32_div:
// C_RECIP) makes the reciprocals. The matrix lives in two memories (ping-pong: step c
// reads memory c mod 2 and writes the other; the input goes to memory 0, the result
// ends in memory 0), each with C_LANES banks of one write and one registered read
// port: block RAM or LUT RAM (C_MEM_STYLE).
//
// Schedule. Row ops issue in a fixed order: step c = scale of row c, then elim of rows
// c+1, c+2, ..., c-1 (mod 6), so the next pivot row is eliminated first. Within a row
// op the groups start at the one holding column c, whose read brings dum = m[r][c]. An
// op starts when its row has been written back by the previous step (per-row step
// counters), a scale when the step's reciprocal is ready, an elim when the scaled pivot
// row is coming out of the multipliers. So step 0 runs while the input streams in (no
// pivoting), step c+1 starts while step c finishes, and the output streams rows as the
// last step writes them. The critical path per step is pivot -> reciprocal -> scale ->
// multiply -> subtract (with 2+ lanes; one lane is limited by its 36 issue clocks per
// step). With pivoting, each candidate is scored as soon as its row is written and the
// rows swap in the clock the last score comes out. A new frame is read after the status
// word of the previous one (the link holds its first words meanwhile).
//
// Latency from the first input word read to the status word written, unstalled, with
// the default arithmetic: 257 (1 lane) .. 212 (6 lanes) cycles without pivoting, 177
// with 6 lanes and a 4-bit-per-clock reciprocal; every configuration: `make latency`
// (sw/ncu/studies/cores/matinv.py).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv6x6 #(
    // 0: no pivoting (the thesis' choice, for SPD innovation covariances); 1: scaled
    // partial pivoting (DESIGN.md §4.1), for general matrices
    parameter integer C_PIVOT = 0,
    // multiply-subtract lanes: columns of a row operation done per clock (1, 2, 3 or 6)
    parameter integer C_LANES = 1,
    // fp32_mul pipeline depth (clocks), passed to the core (which checks it)
    parameter integer C_MUL_LATENCY = 4,
    // fp32_addsub pipeline depth (clocks), passed to the core (which checks it)
    parameter integer C_ADD_LATENCY = 5,
    // reciprocal unit: 1 fp32_recip (1/x only, a third of fp32_div's area), 0 the
    // general fp32_div of hdl/fp with a = 1.0; both are correctly rounded (same bits)
    parameter integer C_RECIP = 1,
    // its quotient bits per clock (1, 2 or 4), passed to it
    parameter integer C_DIV_RADIX_BITS = 2,
    // its latency (clocks from acceptance to result), passed to it (which checks it:
    // fp32_recip 29 / 16 / 9, fp32_div 28|29 / 15|16 / 9|10 for 1 / 2 / 4 bits)
    parameter integer C_DIV_LATENCY = 16,
    // matrix memories (2 x C_LANES banks of 6 x 6 / C_LANES words), ram_sdp's
    // C_MEM_STYLE: 0 automatic (by bank depth), 1 block RAM, 2 LUT (distributed) RAM
    parameter integer C_MEM_STYLE = 1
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

    // ---------------------------------------------------------------- parameters
    localparam integer L     = C_LANES;
    localparam integer G     = (C_LANES >= 1 && C_LANES <= 6) ? 6 / C_LANES : 1;
    localparam integer GW    = (G > 1) ? $clog2(G) : 1;     // group index width
    localparam integer LW    = (L > 1) ? $clog2(L) : 1;     // lane index width
    localparam integer AW    = 3 + GW;                      // bank address {row, group}
    localparam integer DEPTH = 1 << AW;
    localparam integer M     = C_MUL_LATENCY;
    localparam integer A     = C_ADD_LATENCY;
    localparam integer D     = C_DIV_LATENCY;
    localparam [2:0]  L3 = L[2:0];
    localparam [GW-1:0] GLAST = G[GW-1:0] - 1'b1;

    // With 2 or more lanes the per-step chain (pivot -> divide -> scale -> multiply ->
    // subtract) limits the latency: then a pivot goes to the divider in the clock it is
    // written and a scale starts a clock before its reciprocal arrives (bypass muxes).
    // With one lane a step's 36 issue clocks are the limit and they are left out.
    localparam integer BYPASS = (C_LANES >= 2) ? 1 : 0;

    localparam [31:0] F_ONE      = 32'h3F80_0000;
    localparam [31:0] F_NEG_ZERO = 32'h8000_0000;

    // kinds of operation in the multiplier / adder pipelines
    localparam [1:0] K_SCALE = 2'd0;
    localparam [1:0] K_ELIM  = 2'd1;
    localparam [1:0] K_SCORE = 2'd2;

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
    end

    // FSL_S_Clk / FSL_M_Clk exist for EDK's asynchronous mode; all runs on FSL_Clk
    wire unused_clk = FSL_S_Clk ^ FSL_M_Clk;

    wire clk = FSL_Clk;
    wire rst = FSL_Rst;

    // ---------------------------------------------------------------- small helpers
    function [2:0] mod6_add(input [2:0] a, input [2:0] b);
        reg [3:0] s;
        begin
            s = {1'b0, a} + {1'b0, b};
            mod6_add = (s >= 4'd6) ? s[2:0] - 3'd6 : s[2:0];
        end
    endfunction

    // column j -> group j / C_LANES and lane j mod C_LANES (3 bits per column)
    localparam [17:0] GRP_TAB  = (C_LANES == 1) ? {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0} :
                                 (C_LANES == 2) ? {3'd2, 3'd2, 3'd1, 3'd1, 3'd0, 3'd0} :
                                 (C_LANES == 3) ? {3'd1, 3'd1, 3'd1, 3'd0, 3'd0, 3'd0} :
                                                  18'd0;
    localparam [17:0] LANE_TAB = (C_LANES == 1) ? 18'd0 :
                                 (C_LANES == 2) ? {3'd1, 3'd0, 3'd1, 3'd0, 3'd1, 3'd0} :
                                 (C_LANES == 3) ? {3'd2, 3'd1, 3'd0, 3'd2, 3'd1, 3'd0} :
                                                  {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0};

    function [GW-1:0] grp_of(input [2:0] col);
        grp_of = GRP_TAB[3*col +: GW];
    endfunction

    function [LW-1:0] lane_of(input [2:0] col);
        lane_of = LANE_TAB[3*col +: LW];
    endfunction

    // column of lane `lane` in group `grp`
    function [2:0] col_of(input [GW-1:0] grp, input [2:0] lane);
        col_of = {{(3-GW){1'b0}}, grp} * L3 + lane;
    endfunction

    function [GW-1:0] grp_next(input [GW-1:0] g);
        grp_next = (g == GLAST) ? {GW{1'b0}} : g + 1'b1;
    endfunction

    function is_nan(input [30:0] mag);
        is_nan = (mag[30:23] == 8'hFF) && (mag[22:0] != 23'd0);
    endfunction

    // ================================================================ frame control
    localparam [1:0] F_IDLE = 2'd0;   // waiting for a frame start
    localparam [1:0] F_LOAD = 2'd1;   // reading the 36 input words
    localparam [1:0] F_RUN  = 2'd2;   // computing and sending

    reg  [1:0] fstate_q;
    reg  [2:0] in_row_q;
    reg  [2:0] in_col_q;
    reg        stray_q;               // dropping words outside a frame (counted once)
    reg  [7:0] discards_q;
    wire       status_sent;           // the status word is written this clock

    assign FSL_S_Read = FSL_S_Exists && (fstate_q != F_RUN);

    wire       in_start = FSL_S_Read && FSL_S_Control;
    wire       in_word  = FSL_S_Read && (FSL_S_Control || fstate_q == F_LOAD);
    wire       in_stray = FSL_S_Read && !FSL_S_Control && fstate_q == F_IDLE;
    wire [2:0] w_row    = in_start ? 3'd0 : in_row_q;
    wire [2:0] w_col    = in_start ? 3'd0 : in_col_q;
    wire       in_last  = in_word && w_row == 3'd5 && w_col == 3'd5;
    // a frame start clears everything the previous (complete or partial) frame left
    wire       kill     = in_start;
    wire       discard  = (in_start && fstate_q == F_LOAD) || (in_stray && !stray_q);

    always @(posedge clk) begin
        if (rst) begin
            fstate_q   <= F_IDLE;
            in_row_q   <= 3'd0;
            in_col_q   <= 3'd0;
            stray_q    <= 1'b0;
            discards_q <= 8'd0;
        end else begin
            if (in_word) begin
                in_col_q <= (w_col == 3'd5) ? 3'd0 : w_col + 3'd1;
                in_row_q <= (w_col == 3'd5) ? w_row + 3'd1 : w_row;
            end
            if (in_start) begin
                fstate_q <= F_LOAD;
            end
            if (in_last) begin
                fstate_q <= F_RUN;
            end
            if (status_sent) begin
                fstate_q <= F_IDLE;
            end
            if (in_stray) begin
                stray_q <= 1'b1;
            end else if (in_start) begin
                stray_q <= 1'b0;
            end
            if (status_sent) begin
                discards_q <= 8'd0;
            end else if (discard && discards_q != 8'hFF) begin
                discards_q <= discards_q + 8'd1;
            end
        end
    end

    // ================================================================ shared state
    // per physical row: steps done + 1 (0: not loaded, 1: loaded, c+2: step c written)
    reg  [17:0] row_cnt_q;
    // logical row (position) -> physical row, and output column -> stored column
    // (the identity without pivoting)
    wire [17:0] ptr_q;
    wire [17:0] colmap_q;
    localparam [17:0] IDENTITY = {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0};
    // reciprocal of the current step's pivot, and the step it belongs to (7: none)
    reg  [31:0] pivinv_q;
    reg  [2:0]  pivinv_for_q;
    // sticky status flags of the frame
    reg         flag_sing_q;
    reg         flag_inv_q;
    reg         flag_ovf_q;

    // Field `idx` of a vector of six fields, as a case mux (a variable part-select
    // would make Yosys build a full-width shifter). Pure, so `always @*` sees its inputs.
    function [2:0] sel3(input [17:0] vec, input [2:0] idx);
        case (idx)
            3'd0:    sel3 = vec[2:0];
            3'd1:    sel3 = vec[5:3];
            3'd2:    sel3 = vec[8:6];
            3'd3:    sel3 = vec[11:9];
            3'd4:    sel3 = vec[14:12];
            default: sel3 = vec[17:15];
        endcase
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

    // ================================================================ sequencer
    reg  [2:0]    seq_c_q;        // step of the next row op (6: all issued)
    reg  [2:0]    seq_k_q;        // row op within the step: 0 scale, 1..5 elim
    reg  [GW-1:0] seq_gi_q;       // next group of the running row op
    reg           ro_active_q;    // a row op is half way through its groups
    reg  [2:0]    ro_phys_q;
    reg  [31:0]   dum_q;          // m[r][c] of the elim row op (from its first read)
    reg  [7:0]    prow_wait_q;    // clocks until the scaled pivot row comes out

    wire [2:0]    seq_pos   = mod6_add(seq_c_q, seq_k_q);
    wire [2:0]    seq_phys  = sel3(ptr_q, seq_pos);
    // a row op starts with the group holding column c (it brings dum = m[r][c])
    wire [GW-1:0] g_first   = grp_of(seq_c_q);
    wire          seq_scale = (seq_k_q == 3'd0);

    // div result for the current step leaving the divider this clock
    wire          div_pivinv_now;
    wire [2:0]    div_pivinv_step;
    wire          div_pivinv_soon;
    wire [2:0]    div_pivinv_sstep;

    wire row_ok   = sel3(row_cnt_q, seq_phys) == seq_c_q + 3'd1;
    // a scale may start one clock before its reciprocal arrives (taken from the divider
    // output by its first group)
    wire scale_ok = (pivinv_for_q == seq_c_q) ||
                    (BYPASS != 0 && div_pivinv_now && div_pivinv_step == seq_c_q) ||
                    (BYPASS != 0 && div_pivinv_soon && div_pivinv_sstep == seq_c_q);
    wire ro_ready = (seq_c_q != 3'd6) && row_ok &&
                    (seq_scale ? scale_ok : (prow_wait_q == 8'd0));

    wire score_issue;                                   // from the pivot search
    wire ro_start = !ro_active_q && !score_issue && ro_ready && fstate_q != F_IDLE;
    wire ro_issue = ro_start || ro_active_q;
    wire [GW-1:0] iss_grp  = ro_start ? g_first : seq_gi_q;
    wire [GW-1:0] iss_gi_n = grp_next(iss_grp);
    wire          iss_last = (iss_gi_n == g_first);
    wire [2:0]    iss_phys = ro_start ? seq_phys : ro_phys_q;
    reg           iss_kind_scale_q;
    wire          iss_scale = ro_start ? seq_scale : iss_kind_scale_q;

    always @(posedge clk) begin
        if (rst || kill) begin
            seq_c_q      <= 3'd0;
            seq_k_q      <= 3'd0;
            seq_gi_q     <= {GW{1'b0}};
            ro_active_q  <= 1'b0;
            prow_wait_q  <= 8'd0;
        end else begin
            if (ro_issue) begin
                seq_gi_q    <= iss_gi_n;
                ro_active_q <= !iss_last;
                if (iss_last) begin
                    seq_k_q <= (seq_k_q == 3'd5) ? 3'd0 : seq_k_q + 3'd1;
                    if (seq_k_q == 3'd5) begin
                        seq_c_q <= seq_c_q + 3'd1;
                    end
                end
            end
            if (ro_start && seq_scale) begin
                prow_wait_q <= M[7:0] - 8'd1;
            end else if (prow_wait_q != 8'd0) begin
                prow_wait_q <= prow_wait_q - 8'd1;
            end
        end
    end

    always @(posedge clk) begin
        if (ro_start) begin
            ro_phys_q        <= seq_phys;
            iss_kind_scale_q <= seq_scale;
        end
    end

    // ================================================================ memories
    // step c reads memory c[0] and writes memory !c[0]; the input goes to memory 0
    wire [L-1:0]    m0_we;
    wire [AW-1:0]   m0_waddr;
    wire [32*L-1:0] m0_wdata;
    wire [AW-1:0]   m0_raddr;
    wire [32*L-1:0] m0_rdata;
    wire [L-1:0]    m1_we;
    wire [AW-1:0]   m1_waddr;
    wire [32*L-1:0] m1_wdata;
    wire [AW-1:0]   m1_raddr;
    wire [32*L-1:0] m1_rdata;

    genvar gk;
    generate
        for (gk = 0; gk < L; gk = gk + 1) begin : g_bank
            ram_sdp #(.C_WIDTH(32), .C_DEPTH(DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) u_mem0 (
                .clk(clk),
                .wr_en(m0_we[gk]), .wr_addr(m0_waddr), .wr_data(m0_wdata[32*gk +: 32]),
                .rd_en(1'b1), .rd_addr(m0_raddr), .rd_data(m0_rdata[32*gk +: 32]));
            ram_sdp #(.C_WIDTH(32), .C_DEPTH(DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) u_mem1 (
                .clk(clk),
                .wr_en(m1_we[gk]), .wr_addr(m1_waddr), .wr_data(m1_wdata[32*gk +: 32]),
                .rd_en(1'b1), .rd_addr(m1_raddr), .rd_data(m1_rdata[32*gk +: 32]));
        end
    endgenerate

    // ================================================================ stage 1: operands
    // the clock after issue: read data is here, the multipliers take their operands
    localparam integer TW = 2 + 3 + GW + 3 + 1 + 3;   // {kind, phys, grp, step, last, pos}

    reg           s1_valid_q;
    reg  [1:0]    s1_kind_q;
    reg  [2:0]    s1_phys_q;
    reg  [GW-1:0] s1_grp_q;
    reg  [2:0]    s1_step_q;
    reg           s1_last_q;
    reg           s1_first_q;     // first group of its row op
    reg  [2:0]    s1_pos_q;
    reg  [31:0]   sc_a_q;         // score operands |m[p][c]|, q_p
    reg  [31:0]   sc_b_q;
    wire [2:0]    score_pos;
    wire [31:0]   score_a;
    wire [31:0]   score_b;
    wire [2:0]    score_step;

    always @(posedge clk) begin
        if (rst || kill) begin
            s1_valid_q <= 1'b0;
        end else begin
            s1_valid_q <= ro_issue || score_issue;
        end
        s1_kind_q <= score_issue ? K_SCORE : (iss_scale ? K_SCALE : K_ELIM);
        s1_phys_q <= iss_phys;
        s1_grp_q  <= iss_grp;
        s1_step_q <= score_issue ? score_step : seq_c_q;
        s1_last_q <= iss_last;
        s1_first_q <= ro_start;
        s1_pos_q  <= score_pos;
        if (score_issue) begin
            sc_a_q <= score_a;
            sc_b_q <= score_b;
        end
    end

    wire [TW-1:0] s1_tag = {s1_kind_q, s1_phys_q, s1_grp_q, s1_step_q, s1_last_q, s1_pos_q};

    // multiplier outputs (forwarded scale products) and tags, declared for stage 1
    wire [L-1:0]    mul_ov;
    wire [32*L-1:0] mul_res;
    wire [5*L-1:0]  mul_flg;
    wire            mo_valid;
    wire [TW-1:0]   mo_tag;
    wire [1:0]      mo_kind = mo_tag[TW-1 -: 2];
    wire [2:0]      mo_phys = mo_tag[TW-3 -: 3];
    wire [GW-1:0]   mo_grp  = mo_tag[TW-6 -: GW];
    wire [2:0]      mo_step = mo_tag[TW-6-GW -: 3];
    wire            mo_last = mo_tag[3];
    wire [2:0]      mo_pos  = mo_tag[2:0];

    reg  [32*L-1:0] mul_a;
    reg  [32*L-1:0] mul_b;
    reg  [32*L-1:0] old_val;       // minuend (elim) or -0 (scale), for the adder
    reg  [L-1:0]    mul_in_valid;
    wire [32*L-1:0] prow_rd;       // scaled pivot row, the words of group s1_grp

    // the row read this clock (memory s1_step[0]) and dum: m[r][c] from the first read
    wire [32*L-1:0] s1_rd  = s1_step_q[0] ? m1_rdata : m0_rdata;
    wire [31:0]     s1_dum = s1_first_q ? lane32(s1_rd, lane_of(s1_step_q)) : dum_q;
    // scaled pivot word leaving the multipliers now (forwarded to the first elim; only
    // possible when an elim can start before the scale has issued all its groups' M)
    wire            fwd    = (G <= M) && mo_valid && mo_kind == K_SCALE && mo_grp == s1_grp_q;
    // the reciprocal leaving the divider now (a scale started one clock early)
    wire [31:0]     s1_pivinv = (BYPASS != 0 && div_pivinv_now && div_pivinv_step == s1_step_q)
                                ? div_res : pivinv_q;

    always @(posedge clk) begin
        if (s1_valid_q && s1_first_q && s1_kind_q == K_ELIM) begin
            dum_q <= s1_dum;
        end
    end

    integer k;
    always @* begin
        for (k = 0; k < L; k = k + 1) begin : lane_operands
            reg        pc;                    // this lane holds the pivot column c
            reg [31:0] rd;
            pc = (col_of(s1_grp_q, k[2:0]) == s1_step_q);
            rd = s1_rd[32*k +: 32];
            mul_in_valid[k] = s1_valid_q && (s1_kind_q != K_SCORE || k == 0);
            case (s1_kind_q)
                K_SCALE: begin
                    mul_a[32*k +: 32]   = pc ? F_ONE : rd;
                    mul_b[32*k +: 32]   = s1_pivinv;
                    old_val[32*k +: 32] = F_NEG_ZERO;
                end
                K_ELIM: begin
                    mul_a[32*k +: 32]   = fwd ? mul_res[32*k +: 32] : prow_rd[32*k +: 32];
                    mul_b[32*k +: 32]   = s1_dum;
                    old_val[32*k +: 32] = pc ? 32'd0 : rd;
                end
                default: begin
                    mul_a[32*k +: 32]   = sc_a_q;
                    mul_b[32*k +: 32]   = sc_b_q;
                    old_val[32*k +: 32] = 32'd0;
                end
            endcase
        end
    end

    // ================================================================ lanes
    wire [L-1:0]    add_ov;
    wire [32*L-1:0] add_res;
    wire [5*L-1:0]  add_flg;
    reg  [32*L-1:0] old_dly_q [0:M-1];   // minuends, aligned with the products

    always @(posedge clk) begin : old_delay
        integer i;
        old_dly_q[0] <= old_val;
        for (i = 1; i < M; i = i + 1) begin
            old_dly_q[i] <= old_dly_q[i-1];
        end
    end

    wire add_in_valid = mo_valid && mo_kind != K_SCORE;
    wire add_sub      = (mo_kind == K_ELIM);

    generate
        for (gk = 0; gk < L; gk = gk + 1) begin : g_lane
            // scaled pivot row, words of this lane by group (LUT RAM, or a register)
            if (G > 1) begin : g_prow_ram
                (* ram_style = "distributed" *)
                reg [31:0] prow_mem [0:G-1];
                always @(posedge clk) begin
                    if (mo_valid && mo_kind == K_SCALE) begin
                        prow_mem[mo_grp] <= mul_res[32*gk +: 32];
                    end
                end
                assign prow_rd[32*gk +: 32] = prow_mem[s1_grp_q];
            end else begin : g_prow_reg
                reg [31:0] prow_q;
                always @(posedge clk) begin
                    if (mo_valid && mo_kind == K_SCALE) begin
                        prow_q <= mul_res[32*gk +: 32];
                    end
                end
                assign prow_rd[32*gk +: 32] = prow_q;
            end

            fp32_mul #(
                .C_LATENCY(C_MUL_LATENCY)
            ) u_mul (
                .clk(clk),
                .rst(rst),
                .in_valid(mul_in_valid[gk]),
                .in_a(mul_a[32*gk +: 32]),
                .in_b(mul_b[32*gk +: 32]),
                .out_valid(mul_ov[gk]),
                .out_result(mul_res[32*gk +: 32]),
                .out_flags(mul_flg[5*gk +: 5])
            );

            fp32_addsub #(
                .C_LATENCY(C_ADD_LATENCY)
            ) u_add (
                .clk(clk),
                .rst(rst),
                .in_valid(add_in_valid),
                .in_a(old_dly_q[M-1][32*gk +: 32]),
                .in_b(mul_res[32*gk +: 32]),
                .in_sub(add_sub),
                .out_valid(add_ov[gk]),
                .out_result(add_res[32*gk +: 32]),
                .out_flags(add_flg[5*gk +: 5])
            );
        end
    endgenerate

    // Tags travel beside the cores. Their valid bits are the truth (the cores' own
    // out_valid is not used): a frame restart kills the operations in flight.
    reg [M-1:0]  mt_valid_q;
    reg [TW-1:0] mt_tag_q [0:M-1];
    reg [A-1:0]  at_valid_q;
    reg [TW-1:0] at_tag_q [0:A-1];

    always @(posedge clk) begin : tag_pipes
        integer i;
        if (rst || kill) begin
            mt_valid_q <= {M{1'b0}};
            at_valid_q <= {A{1'b0}};
        end else begin
            mt_valid_q[0] <= s1_valid_q;
            for (i = 1; i < M; i = i + 1) begin
                mt_valid_q[i] <= mt_valid_q[i-1];
            end
            at_valid_q[0] <= add_in_valid;
            for (i = 1; i < A; i = i + 1) begin
                at_valid_q[i] <= at_valid_q[i-1];
            end
        end
        mt_tag_q[0] <= s1_tag;
        for (i = 1; i < M; i = i + 1) begin
            mt_tag_q[i] <= mt_tag_q[i-1];
        end
        at_tag_q[0] <= mo_tag;
        for (i = 1; i < A; i = i + 1) begin
            at_tag_q[i] <= at_tag_q[i-1];
        end
    end

    // results leaving the multipliers / adders this clock (none in a restart clock)
    assign mo_valid = mt_valid_q[M-1] && !kill;
    assign mo_tag   = mt_tag_q[M-1];
    wire          ao_valid = at_valid_q[A-1] && !kill;
    wire [TW-1:0] ao_tag   = at_tag_q[A-1];
    wire [2:0]    ao_phys  = ao_tag[TW-3 -: 3];
    wire [GW-1:0] ao_grp   = ao_tag[TW-6 -: GW];
    wire [2:0]    ao_step  = ao_tag[TW-6-GW -: 3];
    wire          ao_last  = ao_tag[3];
    wire          unused_tags = ^{ao_tag[TW-1 -: 2], ao_tag[2:0], mo_phys, mo_last, mo_pos,
                                  mo_step, mul_ov, add_ov, wb_pivot, dr_q};

    // ================================================================ write-back
    wire [2:0]    wb_next     = ao_step + 3'd1;          // the pivot column of step + 1
    wire          wb_colv     = ao_valid && ao_step != 3'd5 && ao_grp == grp_of(wb_next);
    wire [31:0]   wb_colv_val = lane32(add_res, lane_of(wb_next));
    // no pivoting: the next pivot m[c+1][c+1] is written now
    wire          wb_pivot    = (C_PIVOT == 0) && wb_colv && ao_phys == wb_next;

    wire [AW-1:0] wb_addr = {ao_phys, ao_grp};
    wire [AW-1:0] in_addr = {w_row, grp_of(w_col)};
    wire [L-1:0]  in_we;

    generate
        for (gk = 0; gk < L; gk = gk + 1) begin : g_in_we
            assign in_we[gk] = in_word && lane_of(w_col) == gk;
        end
    endgenerate

    // step c writes memory !c[0]; memory 0 also takes the input (never at the same
    // time: step 1 starts after step 0 has read every row)
    wire wb_m0 = ao_valid && ao_step[0];
    assign m0_we    = wb_m0 ? {L{1'b1}} : in_we;
    assign m0_waddr = wb_m0 ? wb_addr : in_addr;
    assign m0_wdata = wb_m0 ? add_res : {L{FSL_S_Data}};
    assign m1_we    = {L{ao_valid && !ao_step[0]}};
    assign m1_waddr = wb_addr;
    assign m1_wdata = add_res;

    // ================================================================ divider
    // requests: q_r = 1/s_r per input row (pivoting, first), pivinv = 1/pivot per step.
    // A pivot request (pv_set, operand pv_set_val) is held in pv_req_q / pv_val_q until
    // the divider takes it; with BYPASS it is also issued in the clock it is made.
    reg           pv_req_q;          // the reciprocal of step pv_step_q's pivot is wanted
    reg  [2:0]    pv_step_q;
    wire          pv_set;            // a pivot is known this clock
    wire [2:0]    pv_set_step;
    wire [31:0]   pv_set_val;
    wire          q_want_any;        // from the pivot search: a q_r is wanted
    wire [31:0]   q_b;
    wire [2:0]    q_idx;
    wire          div_ready;
    wire          div_ov;
    wire [31:0]   div_res;
    wire [4:0]    div_flg;

    // a frame start cancels the old frame's requests (its own first request stays)
    wire          q_want   = q_want_any && !kill;
    wire          pv_old   = pv_req_q && !kill;
    wire          pv_now   = (BYPASS != 0) && pv_set && !pv_old;
    wire          pv_want  = (pv_old || pv_now) && !q_want;
    wire [2:0]    pv_step  = pv_old ? pv_step_q : pv_set_step;
    reg  [31:0]   pv_val_q;          // its pivot
    wire [31:0]   pv_value = (BYPASS == 0 || pv_old) ? pv_val_q : pv_set_val;
    wire [31:0]   div_b    = q_want ? q_b : pv_value;
    wire          div_go   = (q_want || pv_want) && div_ready;

    generate
        if (C_RECIP != 0) begin : g_recip
            fp32_recip #(
                .C_RADIX_BITS(C_DIV_RADIX_BITS),
                .C_LATENCY(C_DIV_LATENCY)
            ) u_div (
                .clk(clk),
                .rst(rst),
                .in_valid(q_want || pv_want),
                .in_ready(div_ready),
                .in_x(div_b),
                .out_valid(div_ov),
                .out_result(div_res),
                .out_flags(div_flg)
            );
        end else begin : g_fp32_div
            fp32_div #(
                .C_RADIX_BITS(C_DIV_RADIX_BITS),
                .C_LATENCY(C_DIV_LATENCY)
            ) u_div (
                .clk(clk),
                .rst(rst),
                .in_valid(q_want || pv_want),
                .in_ready(div_ready),
                .in_a(F_ONE),
                .in_b(div_b),
                .out_valid(div_ov),
                .out_result(div_res),
                .out_flags(div_flg)
            );
        end
    endgenerate

    always @(posedge clk) begin
        if (rst) begin
            pv_req_q <= 1'b0;
        end else if (pv_set && !(div_go && pv_now && !q_want)) begin
            pv_req_q <= 1'b1;                       // made now, issued later
        end else if (kill || (div_go && pv_want)) begin
            pv_req_q <= 1'b0;
        end
        if (pv_set && !(pv_old && !div_go)) begin
            pv_step_q <= pv_set_step;
            pv_val_q  <= pv_set_val;
        end
    end

    // tag of each accepted division {is_q, row or step}, C_DIV_LATENCY clocks; a frame
    // start kills the old frame's divisions but not the one it starts itself
    reg [D-1:0] dt_valid_q;
    reg [3:0]   dt_tag_q [0:D-1];

    always @(posedge clk) begin : div_tags
        integer i;
        if (rst) begin
            dt_valid_q <= {D{1'b0}};
        end else begin
            dt_valid_q[0] <= div_go;
            for (i = 1; i < D; i = i + 1) begin
                dt_valid_q[i] <= dt_valid_q[i-1] && !kill;
            end
        end
        dt_tag_q[0] <= q_want ? {1'b1, q_idx} : {1'b0, pv_step};
        for (i = 1; i < D; i = i + 1) begin
            dt_tag_q[i] <= dt_tag_q[i-1];
        end
    end

    wire       dr_valid = dt_valid_q[D-1] && !kill;
    wire [3:0] dr_tag   = dt_tag_q[D-1];
    wire       dr_q     = dr_valid && dr_tag[3];
    assign div_pivinv_now  = dr_valid && !dr_tag[3];
    assign div_pivinv_step = dr_tag[2:0];
    // the reciprocal of step div_pivinv_step arrives in the next clock
    assign div_pivinv_soon  = dt_valid_q[D-2] && !dt_tag_q[D-2][3] && !kill;
    assign div_pivinv_sstep = dt_tag_q[D-2][2:0];
    wire       unused_div = ^{div_ov, div_flg[3], div_flg[1:0]};

    always @(posedge clk) begin
        if (rst || kill) begin
            pivinv_for_q <= 3'd7;
        end else if (div_pivinv_now) begin
            pivinv_for_q <= div_pivinv_step;
        end
        if (div_pivinv_now) begin
            pivinv_q <= div_res;
        end
    end

    // ================================================================ pivot search

    generate
        if (C_PIVOT != 0) begin : g_pivot
            // ---- small LUT RAMs, one write and one read port each:
            // colv: column c of each physical row for step c (the pivot candidates),
            //   written by the input (column 0) or by the write-back of step c-1, which
            //   never overlap here (step 0 waits for all q_r); read by the scores, and at
            //   the swap for the pivot value
            // s:    s_r = max_j |A[r][j]| per input row; q: q_r = 1/s_r
            (* ram_style = "distributed" *)
            reg  [31:0] colv_mem [0:7];
            (* ram_style = "distributed" *)
            reg  [30:0] s_mem [0:7];
            (* ram_style = "distributed" *)
            reg  [31:0] q_mem [0:7];
            wire [2:0]  colv_raddr;
            wire [31:0] colv_rd = colv_mem[colv_raddr];

            always @(posedge clk) begin
                if (wb_colv) begin
                    colv_mem[ao_phys] <= wb_colv_val;
                end else if (in_word && w_col == 3'd0) begin
                    colv_mem[w_row] <= FSL_S_Data;
                end
            end

            reg  [30:0]  smax_q;
            reg  [2:0]   qi_q;          // next row whose q_r is requested
            reg  [2:0]   q_cnt_q;       // q_r received (in row order)
            wire [30:0]  in_mag = FSL_S_Data[30:0];
            wire [30:0]  smax_n = (w_col == 3'd0 || in_mag > smax_q) ? in_mag : smax_q;

            assign q_want_any = (qi_q != 3'd6) && sel3(row_cnt_q, qi_q) != 3'd0;
            assign q_b        = {1'b0, s_mem[qi_q]};
            assign q_idx      = qi_q;

            always @(posedge clk) begin
                if (rst || kill) begin
                    qi_q    <= 3'd0;
                    q_cnt_q <= 3'd0;
                end else begin
                    if (div_go && q_want) begin
                        qi_q <= qi_q + 3'd1;
                    end
                    if (dr_q) begin
                        q_cnt_q <= q_cnt_q + 3'd1;
                    end
                end
                if (in_word) begin
                    smax_q <= smax_n;
                end
                if (in_word && w_col == 3'd5) begin
                    s_mem[w_row] <= smax_n;
                end
                if (dr_q) begin
                    q_mem[dr_tag[2:0]] <= div_res;
                end
            end

            // ---- pivot of step c: argmax over p >= c of |m[p][c]| * q_p (on lane 0).
            // Position p is scored as soon as its row is written by step c-1 (step 0:
            // as soon as q_p is in); the swap is made as the last score comes out.
            localparam [1:0] S_ISSUE = 2'd0, S_COLLECT = 2'd1, S_DONE = 2'd2;
            reg [1:0]  st_q;
            reg [2:0]  step_q;              // step whose pivot is searched
            reg [2:0]  p_q;                 // next position to score
            reg [30:0] best_key_q;
            reg        best_nan_q;
            reg [2:0]  best_pos_q;

            wire [2:0] p_phys  = sel3(ptr_q, p_q);
            wire       p_ready = (step_q == 3'd0) ? (q_cnt_q > p_q)
                                                  : (sel3(row_cnt_q, p_phys) == step_q + 3'd1);

            assign score_issue = (st_q == S_ISSUE) && !ro_active_q && p_ready;
            assign score_pos   = p_q;
            assign score_step  = step_q;
            assign score_a     = colv_rd & 32'h7FFF_FFFF;    // |m[p][c]|
            assign score_b     = q_mem[p_phys];

            // scores are never negative; a NaN score ranks lowest (0 * Inf, or a NaN
            // entry: never a useful pivot). The first score, or a strictly larger one,
            // replaces the best (ties keep the lower row).
            wire       mo_score = mo_valid && mo_kind == K_SCORE;
            wire       new_nan  = is_nan(mul_res[30:0]);
            wire       better   = (mo_pos == step_q) ||
                                  (!new_nan && (best_nan_q || mul_res[30:0] > best_key_q));
            wire       last     = mo_score && mo_pos == 3'd5;
            wire [2:0] final_p  = better ? mo_pos : best_pos_q;

            always @(posedge clk) begin
                if (rst || kill) begin
                    st_q   <= S_ISSUE;
                    step_q <= 3'd0;
                    p_q    <= 3'd0;
                end else begin
                    case (st_q)
                        S_ISSUE: begin
                            if (score_issue) begin
                                p_q <= p_q + 3'd1;
                                if (p_q == 3'd5) begin
                                    st_q <= S_COLLECT;
                                end
                            end
                        end
                        S_COLLECT: begin
                            if (last) begin
                                step_q <= step_q + 3'd1;
                                p_q    <= step_q + 3'd1;
                                st_q   <= (step_q == 3'd5) ? S_DONE : S_ISSUE;
                            end
                        end
                        default: ;
                    endcase
                end
                if (mo_score && better) begin
                    best_key_q <= mul_res[30:0];
                    best_nan_q <= new_nan;
                    best_pos_q <= mo_pos;
                end
            end

            // ---- row pointers and column map: swaps move no data
            wire       swap = last && st_q == S_COLLECT;   // exchange sw_c and sw_p
            wire [2:0] sw_c = step_q;
            wire [2:0] sw_p = final_p;
            reg [17:0] ptr_r;
            reg [17:0] colmap_r;
            assign ptr_q    = ptr_r;
            assign colmap_q = colmap_r;
            always @(posedge clk) begin : pointers
                integer i;
                if (rst || kill) begin
                    ptr_r    <= IDENTITY;
                    colmap_r <= IDENTITY;
                end else if (swap && sw_p != sw_c) begin
                    for (i = 0; i < 6; i = i + 1) begin
                        if (sw_c == i[2:0]) ptr_r[3*i +: 3] <= sel3(ptr_r, sw_p);
                        if (sw_p == i[2:0]) ptr_r[3*i +: 3] <= sel3(ptr_r, sw_c);
                        // NR's column interchange: output column j is stored column
                        // colmap[j]
                        if (colmap_r[3*i +: 3] == sw_c) begin
                            colmap_r[3*i +: 3] <= sw_p;
                        end else if (colmap_r[3*i +: 3] == sw_p) begin
                            colmap_r[3*i +: 3] <= sw_c;
                        end
                    end
                end
            end

            assign pv_set      = swap;
            assign pv_set_step = step_q;
            // the swap clock (no score issued then) reads the new pivot
            assign colv_raddr  = (st_q == S_COLLECT) ? sel3(ptr_q, final_p) : p_phys;
            assign pv_set_val  = colv_rd;
        end else begin : g_no_pivot
            assign ptr_q       = IDENTITY;
            assign colmap_q    = IDENTITY;
            assign q_want_any  = 1'b0;
            assign q_b         = 32'd0;
            assign q_idx       = 3'd0;
            assign score_issue = 1'b0;
            assign score_pos   = 3'd0;
            assign score_step  = 3'd0;
            assign score_a     = 32'd0;
            assign score_b     = 32'd0;
            // step 0: the first input word; step c+1: written back by step c
            assign pv_set      = (in_word && w_row == 3'd0 && w_col == 3'd0) || wb_pivot;
            assign pv_set_step = wb_pivot ? wb_next : 3'd0;
            assign pv_set_val  = wb_pivot ? wb_colv_val : FSL_S_Data;
        end
    endgenerate

    // ================================================================ row state
    always @(posedge clk) begin : row_state
        integer i;
        if (rst || kill) begin
            row_cnt_q <= 18'd0;
        end else begin
            for (i = 0; i < 6; i = i + 1) begin
                if (in_word && w_col == 3'd5 && w_row == i[2:0]) begin
                    row_cnt_q[3*i +: 3] <= 3'd1;
                end
                if (ao_valid && ao_last && ao_phys == i[2:0]) begin
                    row_cnt_q[3*i +: 3] <= ao_step + 3'd2;
                end
            end
        end
    end

    // sticky flags: cleared by a frame start (whose first word may be a NaN)
    reg        op_inv;
    reg        op_ovf;
    integer    f;
    always @* begin
        op_inv = dr_valid && div_flg[4];
        op_ovf = dr_valid && div_flg[2];
        for (f = 0; f < L; f = f + 1) begin
            if (mo_valid && (mo_kind != K_SCORE || f == 0)) begin
                op_inv = op_inv || mul_flg[5*f + 4];
                op_ovf = op_ovf || mul_flg[5*f + 2];
            end
            if (ao_valid) begin
                op_inv = op_inv || add_flg[5*f + 4];
                op_ovf = op_ovf || add_flg[5*f + 2];
            end
        end
    end

    wire in_nan   = in_word && is_nan(FSL_S_Data[30:0]);
    wire zero_piv = div_go && pv_want && !q_want && pv_value[30:0] == 31'd0;

    always @(posedge clk) begin
        if (rst) begin
            flag_sing_q <= 1'b0;
            flag_inv_q  <= 1'b0;
            flag_ovf_q  <= 1'b0;
        end else if (kill) begin
            flag_sing_q <= zero_piv;            // the new frame's first word (no pivoting)
            flag_inv_q  <= in_nan;
            flag_ovf_q  <= 1'b0;
        end else begin
            flag_sing_q <= flag_sing_q || zero_piv;
            flag_inv_q  <= flag_inv_q || in_nan || op_inv;
            flag_ovf_q  <= flag_ovf_q || op_ovf;
        end
    end

    wire unused_flags = ^{mul_flg, add_flg};

    // ================================================================ output
    // Rows leave in order as soon as the last step has written them. Memory 0's read
    // port belongs to the output once step 4 (its last row-op reader) has issued. The
    // word read is the one being sent, or the next one when this one goes now, so the
    // link gets a word every clock.
    reg  [2:0]    out_i_q;
    reg  [2:0]    out_j_q;
    reg           out_st_q;            // sending the status word
    reg           rd_ok_q;             // the read data is word (out_i, out_j), final
    reg  [LW-1:0] rd_lane_q;
    wire          out_on   = (fstate_q == F_RUN) && (seq_c_q == 3'd5 || seq_c_q == 3'd6);
    wire          out_take = FSL_M_Write && !out_st_q;
    wire          out_end  = out_take && out_i_q == 3'd5 && out_j_q == 3'd5;
    wire [2:0]    on_i     = (out_take && out_j_q == 3'd5) ? out_i_q + 3'd1 : out_i_q;
    wire [2:0]    on_j     = out_take ? ((out_j_q == 3'd5) ? 3'd0 : out_j_q + 3'd1) : out_j_q;
    wire [2:0]    on_phys  = sel3(ptr_q, (on_i == 3'd6) ? 3'd5 : on_i);
    wire [2:0]    on_col   = sel3(colmap_q, on_j);
    wire [AW-1:0] out_addr = {on_phys, grp_of(on_col)};

    assign status_sent   = FSL_M_Write && out_st_q;
    assign FSL_M_Write   = out_on && !FSL_M_Full && (out_st_q || rd_ok_q);
    assign FSL_M_Control = out_st_q;
    assign FSL_M_Data    = out_st_q
                           ? {16'd0, discards_q, 5'd0, flag_ovf_q, flag_inv_q, flag_sing_q}
                           : lane32(m0_rdata, rd_lane_q);

    always @(posedge clk) begin
        if (rst || !out_on) begin
            out_i_q  <= 3'd0;
            out_j_q  <= 3'd0;
            out_st_q <= 1'b0;
            rd_ok_q  <= 1'b0;
        end else begin
            out_i_q  <= on_i;
            out_j_q  <= on_j;
            out_st_q <= out_st_q || out_end;
            rd_ok_q  <= !out_st_q && !out_end && sel3(row_cnt_q, on_phys) == 3'd7;
        end
        rd_lane_q <= lane_of(on_col);
    end

    // memory 0 read port: the row ops of steps 0, 2, 4, then the output
    wire [AW-1:0] iss_addr = {iss_phys, iss_grp};
    assign m0_raddr = out_on ? out_addr : iss_addr;
    assign m1_raddr = iss_addr;

endmodule

`resetall
