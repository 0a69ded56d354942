// Filter-bank feed of dwt_db5_pipeline: turns the reader's word stream into the MAC
// array's operations. Words enter an 8-word queue; a 10-word window shifts by two words
// per window step; per window two dot products of 10 taps, each in P = 10 / C_MACS
// phases of C_MACS products: analysis (w[e] = x[2o-8+e]) cA with h[9-e] and cD with
// g[9-e]; synthesis (interleaved window cA[m], cD[m], ..., cA[m+4], cD[m+4]) the even
// output with h[2k+1], g[2k+1] and the odd one with h[2k], g[2k] (the last odd output
// is skipped when L_(j-1) is odd). Taps: db5, h_q = round(dec_lo * 2^17), g_q[k] =
// (-1)^(k+1) h_q[9-k] (docs/design.md §4.2). Each operation carries a tag: where its
// result goes (RAM write-back, write-back and median load, output sample, T_j), the
// RAM address and the median index. The threshold unit's T_j operation (thr_*) is
// issued on thr_issue, a cycle in which the sequencer issues nothing.
//
// Interface: pass starts with their level; the queue's input and q_room (a word read
// now fits when it arrives); the operation for dwt_mac; idle (no pass under way).
// Every register advances only when adv = 1.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_feed #(
    // sample width D in bits
    parameter integer      C_DATA_WIDTH   = 16,
    // multiply-accumulate units: 1, 2, 5 or 10
    parameter integer      C_MACS         = 10,
    // median style (1: parallel, its values are loaded from the analysis results)
    parameter integer      C_MEDIAN_STYLE = 1,
    // RAM address width, median index width, the RAM map (see dwt_reader)
    parameter integer      C_RA           = 8,
    parameter integer      C_MW           = 6,
    parameter [8*C_RA-1:0] C_LENS         = {16'd0, 8'd11, 8'd13, 8'd17, 8'd25, 8'd42, 8'd75},
    parameter [8*C_RA-1:0] C_DBASES       = {16'd0, 8'd172, 8'd159, 8'd142, 8'd117, 8'd75, 8'd0},
    parameter [8*C_RA-1:0] C_ABASES       = {16'd0, 8'd183, 8'd0, 8'd183, 8'd0, 8'd183, 8'd0}
) (
    input  wire                            clk,
    input  wire                            rst,
    input  wire                            adv,

    // pass starts
    input  wire                            ana_start,
    input  wire                            syn_start,
    input  wire [2:0]                      start_lvl,
    input  wire [1:0]                      mode,

    // the T_j operation (one phase, on multiplier 0)
    input  wire                            thr_issue,
    input  wire [2:0]                      thr_lvl,
    input  wire [C_DATA_WIDTH+10:0]        thr_data,
    input  wire [17:0]                     thr_coef,
    input  wire [C_DATA_WIDTH+28:0]        thr_bias,

    // queue
    input  wire                            q_inflight,   // a word on its way to q_push: in the RAM
    input  wire                            q_staged,     // ... in the threshold stage
    input  wire                            q_push,
    input  wire [C_DATA_WIDTH+10:0]        q_word,
    output wire                            q_room,
    output wire                            idle,

    // operation for the MAC array
    output reg                             op_valid,
    output reg                             op_first,
    output reg                             op_last,
    output reg  [C_MACS*(C_DATA_WIDTH+11)-1:0] op_data,
    output reg  [C_MACS*18-1:0]            op_coef,
    output reg  [C_DATA_WIDTH+28:0]        op_bias,
    output reg  [C_RA+C_MW+1:0]            op_tag
);

    // ---------------------------------------------------------------- parameters
    localparam integer D  = C_DATA_WIDTH;
    localparam integer F  = 6;                      // fraction bits of internal words
    localparam integer W  = D + 11;                 // internal word
    localparam integer HW = 18;                     // filter taps
    localparam integer HF = 17;                     // fraction bits of the taps
    localparam integer AW = W + HW;                 // accumulator
    localparam integer M  = C_MACS;
    localparam integer P  = (C_MACS >= 1 && C_MACS <= 10) ? 10 / C_MACS : 1;
    localparam integer PW = $clog2(2 * P + 1);      // phase counter
    localparam integer IW = C_RA;                   // lengths and indices
    localparam integer P1 = P - 1;
    localparam integer P2 = 2 * P - 1;
    localparam [PW-1:0] PH_SET1 = P[PW-1:0];        // first phase of the second product
    localparam [PW-1:0] PH_MID  = P1[PW-1:0];       // last phase of the first product
    localparam [PW-1:0] PH_LAST = P2[PW-1:0];       // last phase of the second product
    // rounding constants, the accumulator's start value: (acc + 2^16) >>> 17 for a
    // filter output on F fraction bits, (acc + 2^22) >>> 23 for a final sample
    localparam [AW-1:0] BIAS_WORD = {{(AW-HF){1'b0}}, 1'b1, {(HF-1){1'b0}}};
    localparam [AW-1:0] BIAS_OUT  = {{(AW-HF-F){1'b0}}, 1'b1, {(HF+F-1){1'b0}}};

    localparam [1:0] MODE_SOFT = 2'd0, MODE_HARD = 2'd1;
    // what a finished dot product is (the tag's kind field)
    localparam [1:0] K_RAM = 2'd0, K_RAMMED = 2'd1, K_OUT = 2'd2, K_THR = 2'd3;
    // sequencer
    localparam [1:0] C_IDLE = 2'd0, C_PRIME = 2'd1, C_RUN = 2'd2, C_WAIT = 2'd3;

    initial begin
        if (C_MACS != 1 && C_MACS != 2 && C_MACS != 5 && C_MACS != 10) begin
            $display("dwt_feed: C_MACS = %0d, must be 1, 2, 5 or 10", C_MACS);
            $finish;
        end
    end

    // ---------------------------------------------------------------- tables
    // db5 analysis lowpass h_q[k] = round(dec_lo[k] * 2^17)
    function [HW-1:0] htap(input integer k);
        case (k)
            0:       htap = 18'sd437;
            1:       htap = -18'sd1649;
            2:       htap = -18'sd818;
            3:       htap = 18'sd10167;
            4:       htap = -18'sd4226;
            5:       htap = -18'sd31758;
            6:       htap = 18'sd18144;
            7:       htap = 18'sd94937;
            8:       htap = 18'sd79145;
            9:       htap = 18'sd20985;
            default: htap = 18'sd0;
        endcase
    endfunction

    // highpass, the quadrature mirror: g_q[k] = (-1)^(k+1) h_q[9-k]
    function [HW-1:0] gtap(input integer k);
        gtap = (k % 2 == 1) ? htap(9 - k) : -htap(9 - k);
    endfunction

    // tap applied to window entry e (0..9) in coefficient set s: 0 analysis cA,
    // 1 analysis cD, 2 synthesis output 2m, 3 synthesis output 2m+1
    function [HW-1:0] ctap(input integer s, input integer e);
        case (s)
            0:       ctap = htap(9 - e);
            1:       ctap = gtap(9 - e);
            2:       ctap = (e % 2 == 0) ? htap(e + 1) : gtap(e);
            default: ctap = (e % 2 == 0) ? htap(e) : gtap(e - 1);
        endcase
    endfunction

    // per-level tables of the pass set-up, formed at elaboration (so no adder follows
    // the level, which the frame machine decides in the same cycle): entry j of the
    // analysis of level j (last window L_j - 1) and of the synthesis of level j (last
    // window ceil(L_(j-1) / 2) - 1, L_(j-1) odd, the approximation base of level j - 1)
    function [8*IW-1:0] tab_lwin_ana(input [8*IW-1:0] lens);
        integer k;
        begin
            for (k = 0; k < 8; k = k + 1) begin
                tab_lwin_ana[k*IW +: IW] = lens[k*IW +: IW] - 1'b1;
            end
        end
    endfunction

    function [8*IW-1:0] tab_lwin_syn(input [8*IW-1:0] lens);
        integer k;
        begin
            for (k = 0; k < 8; k = k + 1) begin
                tab_lwin_syn[k*IW +: IW] = ((lens[((k+7)%8)*IW +: IW] + 1'b1) >> 1) - 1'b1;
            end
        end
    endfunction

    function [7:0] tab_odd(input [8*IW-1:0] lens);
        integer k;
        begin
            for (k = 0; k < 8; k = k + 1) begin
                tab_odd[k] = lens[((k+7)%8)*IW];
            end
        end
    endfunction

    function [8*C_RA-1:0] tab_prev(input [8*C_RA-1:0] t);
        integer k;
        begin
            for (k = 0; k < 8; k = k + 1) begin
                tab_prev[k*C_RA +: C_RA] = t[((k+7)%8)*C_RA +: C_RA];
            end
        end
    endfunction

    localparam [8*IW-1:0]   LWIN_ANA = tab_lwin_ana(C_LENS);
    localparam [8*IW-1:0]   LWIN_SYN = tab_lwin_syn(C_LENS);
    localparam [7:0]        ODD_SYN  = tab_odd(C_LENS);
    localparam [8*C_RA-1:0] ABASE_M1 = tab_prev(C_ABASES);

    function [IW-1:0] len_of(input [2:0] j);
        len_of = C_LENS[j*IW +: IW];
    endfunction

    function [C_RA-1:0] dbase_of(input [2:0] j);
        dbase_of = C_DBASES[j*C_RA +: C_RA];
    endfunction

    function [C_RA-1:0] abase_of(input [2:0] j);
        abase_of = C_ABASES[j*C_RA +: C_RA];
    endfunction

    // ---------------------------------------------------------------- queue
    // QD words: a word read now arrives three cycles later (RAM, its output register,
    // the threshold stage), so a one-word-per-cycle stream keeps three words on the
    // way and needs room for two more beside a window step's pair
    localparam integer QD = 8;
    localparam integer QP = 3;              // pointer bits
    reg  [QP:0]   q_cnt_q;
    reg  [QP-1:0] q_rp_q, q_wp_q;
    reg  [W-1:0]  q_mem [0:QD-1];
    reg           pop2;

    // words after this cycle; the words held and on their way, counted before this
    // cycle's pop (from registers only, off the sequencer's path): room for the word
    // read now
    wire [QP:0]   q_after = q_cnt_q + {{QP{1'b0}}, q_push} - (pop2 ? 4'd2 : 4'd0);
    wire [QP+1:0] q_held  = {1'b0, q_cnt_q} + {{(QP+1){1'b0}}, q_push} +
                            {{(QP+1){1'b0}}, q_inflight} + {{(QP+1){1'b0}}, q_staged};

    always @(posedge clk) begin
        if (adv && q_push) begin
            q_mem[q_wp_q] <= q_word;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            q_cnt_q <= {(QP+1){1'b0}};
            q_rp_q  <= {QP{1'b0}};
            q_wp_q  <= {QP{1'b0}};
        end else if (adv) begin
            q_cnt_q <= q_after;
            q_rp_q  <= q_rp_q + (pop2 ? 3'd2 : 3'd0);
            q_wp_q  <= q_wp_q + {{(QP-1){1'b0}}, q_push};
        end
    end

    wire [W-1:0] q_head0 = q_mem[q_rp_q];
    wire [W-1:0] q_head1 = q_mem[q_rp_q + 1'b1];
    wire         q_two   = (q_cnt_q >= 4'd2);

    assign q_room = (q_held < QD[QP+1:0]);

    // ---------------------------------------------------------------- sequencer
    // per pass: 5 double shifts fill the window, then per window 2 dot products of P
    // phases each (set 0, set 1), then a double shift for the next window
    reg  [1:0]      cs_q, cs_d;
    reg  [2:0]      prime_q, prime_d;
    reg  [PW-1:0]   ph_q, ph_d;
    reg  [IW-1:0]   win_q, win_d;
    reg  [IW-1:0]   lwin_q, lwin_d;        // index of the pass' last window
    reg             last_q, last_d;        // win_q == lwin_q, registered
    reg             syn_q, syn_d;
    reg             skip_q, skip_d;
    reg  [C_RA-1:0] dst0_q, dst0_d;
    reg  [C_RA-1:0] dst1_q, dst1_d;
    reg  [1:0]      kind0_q, kind0_d;
    reg  [1:0]      kind1_q, kind1_d;
    reg  [W*10-1:0] w_q;
    reg             issue;

    wire          last_win = last_q;
    wire          next_last = (win_q + 1'b1 == lwin_q);   // after a window step
    wire          end_win  = (ph_q == PH_LAST) || (skip_q && last_win && ph_q == PH_MID);
    wire          med_load = (C_MEDIAN_STYLE == 1) && (mode == MODE_SOFT || mode == MODE_HARD);

    always @* begin
        cs_d    = cs_q;
        prime_d = prime_q;
        ph_d    = ph_q;
        win_d   = win_q;
        lwin_d  = lwin_q;
        last_d  = last_q;
        syn_d   = syn_q;
        skip_d  = skip_q;
        dst0_d  = dst0_q;
        dst1_d  = dst1_q;
        kind0_d = kind0_q;
        kind1_d = kind1_q;
        issue   = 1'b0;
        pop2    = 1'b0;
        case (cs_q)
            C_PRIME: begin
                if (q_two) begin
                    pop2    = 1'b1;
                    prime_d = prime_q + 1'b1;
                    if (prime_q == 3'd4) begin
                        cs_d  = C_RUN;
                        ph_d   = {PW{1'b0}};
                        win_d  = {IW{1'b0}};
                        last_d = (lwin_q == {IW{1'b0}});
                    end
                end
            end
            C_RUN: begin
                issue = 1'b1;
                if (end_win) begin
                    if (last_win) begin
                        cs_d = C_IDLE;
                    end else if (q_two) begin
                        pop2  = 1'b1;
                        ph_d  = {PW{1'b0}};
                        win_d  = win_q + 1'b1;
                        last_d = next_last;
                    end else begin
                        cs_d = C_WAIT;
                    end
                end else begin
                    ph_d = ph_q + 1'b1;
                end
            end
            C_WAIT: begin
                if (q_two) begin
                    pop2  = 1'b1;
                    cs_d  = C_RUN;
                    ph_d   = {PW{1'b0}};
                    win_d  = win_q + 1'b1;
                    last_d = next_last;
                end
            end
            default: ;
        endcase
        if (ana_start) begin
            cs_d    = C_PRIME;
            prime_d = 3'd0;
            lwin_d  = LWIN_ANA[start_lvl*IW +: IW];
            syn_d   = 1'b0;
            skip_d  = 1'b0;
            dst0_d  = abase_of(start_lvl);
            dst1_d  = dbase_of(start_lvl);
            kind0_d = K_RAM;
            kind1_d = med_load ? K_RAMMED : K_RAM;
        end
        if (syn_start) begin
            cs_d    = C_PRIME;
            prime_d = 3'd0;
            lwin_d  = LWIN_SYN[start_lvl*IW +: IW];
            syn_d   = 1'b1;
            skip_d  = ODD_SYN[start_lvl];
            dst0_d  = ABASE_M1[start_lvl*C_RA +: C_RA];
            dst1_d  = ABASE_M1[start_lvl*C_RA +: C_RA];
            kind0_d = (start_lvl == 3'd1) ? K_OUT : K_RAM;
            kind1_d = (start_lvl == 3'd1) ? K_OUT : K_RAM;
        end
    end

    always @(posedge clk) begin
        if (adv) begin
            prime_q <= prime_d;
            ph_q    <= ph_d;
            win_q   <= win_d;
            lwin_q  <= lwin_d;
            last_q  <= last_d;
            syn_q   <= syn_d;
            skip_q  <= skip_d;
            dst0_q  <= dst0_d;
            dst1_q  <= dst1_d;
            kind0_q <= kind0_d;
            kind1_q <= kind1_d;
            if (pop2) begin
                w_q <= {q_head1, q_head0, w_q[W*10-1:W*2]};
            end
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            cs_q <= C_IDLE;
        end else if (adv) begin
            cs_q <= cs_d;
        end
    end

    assign idle = (cs_q == C_IDLE);

    // ---------------------------------------------------------------- operands
    reg          set;        // second product of the window
    reg [PW-1:0] ph;         // phase within the product
    integer      i, pp;

    always @* begin
        set      = (ph_q >= PH_SET1);
        ph       = set ? ph_q - PH_SET1 : ph_q;
        op_data  = {M*W{1'b0}};
        op_coef  = {M*HW{1'b0}};
        op_valid = issue || thr_issue;
        op_first = thr_issue || (ph == {PW{1'b0}});
        op_last  = thr_issue || (ph == PH_MID);
        op_bias  = (kind0_q == K_OUT) ? BIAS_OUT : BIAS_WORD;
        if (thr_issue) begin
            op_bias         = thr_bias;
            op_data[W-1:0]  = thr_data;
            op_coef[HW-1:0] = thr_coef;
            op_tag          = {K_THR, {(C_RA-3){1'b0}}, thr_lvl, {C_MW{1'b0}}};
        end else begin
            for (i = 0; i < M; i = i + 1) begin
                for (pp = 0; pp < P; pp = pp + 1) begin
                    if (ph == pp[PW-1:0]) begin
                        op_data[i*W +: W] = w_q[(pp*M+i)*W +: W];
                        case ({syn_q, set})
                            2'b00:   op_coef[i*HW +: HW] = ctap(0, pp*M+i);
                            2'b01:   op_coef[i*HW +: HW] = ctap(1, pp*M+i);
                            2'b10:   op_coef[i*HW +: HW] = ctap(2, pp*M+i);
                            default: op_coef[i*HW +: HW] = ctap(3, pp*M+i);
                        endcase
                    end
                end
            end
            if (!syn_q) begin
                // analysis: cA_j[w] or cD_j[w] (and the median's value w)
                op_tag = {set ? kind1_q : kind0_q, (set ? dst1_q : dst0_q) + win_q[C_RA-1:0],
                          win_q[C_MW-1:0]};
            end else begin
                // synthesis: output 2w + set
                op_tag = {kind0_q, dst0_q + {win_q[C_RA-2:0], set}, {C_MW{1'b0}}};
            end
        end
    end

endmodule

`resetall
