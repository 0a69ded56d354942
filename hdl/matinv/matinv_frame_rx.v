// matinv6x6 frame receiver: the FSL slave side. Reads the 36 words of an input frame
// (docs/design.md §4.1) into their row and column, restarts on a control word in mid
// frame, drops words outside a frame, counts discarded partial frames, and holds the
// link while a frame is being computed and sent.
//
// Interface: s_read is FSL_S_Read. The word read reaches the other units a clock later,
// from registers: when in_word = 1, in_data is matrix element (in_row, in_col) of the
// current frame; in_start = 1 (a control word) starts a frame and clears every unit's
// state of the previous one ("kill"). frame_open: a frame
// is being read or computed; frame_run: all 36 words are in, the result is being
// computed and sent, until status_sent. discards: partial frames discarded since the
// last status word (saturating).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_frame_rx (
    input  wire        clk,
    input  wire        rst,

    // FSL slave side
    input  wire        s_exists,
    input  wire        s_control,
    input  wire [31:0] s_data,
    output wire        s_read,

    // the word read in the previous clock, registered
    output wire        in_start,
    output wire        in_word,
    output wire [2:0]  in_row,
    output wire [2:0]  in_col,
    output wire [31:0] in_data,

    // frame state
    input  wire        status_sent,
    output wire        frame_open,
    output wire        frame_run,
    output wire [7:0]  discards
);

    localparam [2:0] IDX_LAST = 3'd5;     // last row / column index

    localparam [1:0] F_IDLE = 2'd0;       // waiting for a frame start
    localparam [1:0] F_LOAD = 2'd1;       // reading the 36 input words
    localparam [1:0] F_RUN  = 2'd2;       // computing and sending

    reg  [1:0] fstate_q, fstate_d;
    reg  [2:0] row_q, row_d;              // position of the next word of the frame
    reg  [2:0] col_q, col_d;
    reg        stray_q, stray_d;          // dropping words outside a frame (counted once)
    reg  [7:0] discards_q, discards_d;

    assign s_read = s_exists && (fstate_q != F_RUN);

    wire       rd_start = s_read && s_control;
    wire       rd_word  = s_read && (s_control || fstate_q == F_LOAD);
    wire [2:0] rd_row   = rd_start ? 3'd0 : row_q;
    wire [2:0] rd_col   = rd_start ? 3'd0 : col_q;
    wire       rd_last  = rd_word && rd_row == IDX_LAST && rd_col == IDX_LAST;
    wire       in_stray = s_read && !s_control && fstate_q == F_IDLE;
    wire       discard  = (rd_start && fstate_q == F_LOAD) || (in_stray && !stray_q);

    // the word goes to the other units a clock after its read: the frame start
    // (kill, which resets nearly every register of the core) leaves a flip-flop
    reg        in_start_q, in_word_q;
    reg  [2:0] in_row_q, in_col_q;
    reg [31:0] in_data_q;

    always @(posedge clk) begin
        if (rst) begin
            in_start_q <= 1'b0;
            in_word_q  <= 1'b0;
        end else begin
            in_start_q <= rd_start;
            in_word_q  <= rd_word;
        end
        in_row_q  <= rd_row;
        in_col_q  <= rd_col;
        in_data_q <= s_data;
    end

    assign in_start = in_start_q;
    assign in_word  = in_word_q;
    assign in_row   = in_row_q;
    assign in_col   = in_col_q;
    assign in_data  = in_data_q;

    always @* begin
        fstate_d   = fstate_q;
        row_d      = row_q;
        col_d      = col_q;
        stray_d    = stray_q;
        discards_d = discards_q;
        if (rd_word) begin
            col_d = (rd_col == IDX_LAST) ? 3'd0 : rd_col + 3'd1;
            row_d = (rd_col == IDX_LAST) ? rd_row + 3'd1 : rd_row;
        end
        if (rd_start) begin
            fstate_d = F_LOAD;
        end
        if (rd_last) begin
            fstate_d = F_RUN;
        end
        if (status_sent) begin
            fstate_d = F_IDLE;
        end
        if (in_stray) begin
            stray_d = 1'b1;
        end else if (rd_start) begin
            stray_d = 1'b0;
        end
        if (status_sent) begin
            discards_d = 8'd0;
        end else if (discard && discards_q != 8'hFF) begin
            discards_d = discards_q + 8'd1;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            fstate_q   <= F_IDLE;
            row_q      <= 3'd0;
            col_q      <= 3'd0;
            stray_q    <= 1'b0;
            discards_q <= 8'd0;
        end else begin
            fstate_q   <= fstate_d;
            row_q      <= row_d;
            col_q      <= col_d;
            stray_q    <= stray_d;
            discards_q <= discards_d;
        end
    end

    assign frame_open = (fstate_q != F_IDLE);
    assign frame_run  = (fstate_q == F_RUN);
    assign discards   = discards_q;

endmodule

`resetall
