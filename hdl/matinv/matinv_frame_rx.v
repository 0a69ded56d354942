// matinv6x6 frame receiver: the FSL slave side. Reads the 36 words of an input frame
// (docs/design.md §4.1) into their row and column, restarts on a control word in mid
// frame, drops words outside a frame, counts discarded partial frames, and holds the
// link while a frame is being computed and sent.
//
// Interface: s_read is FSL_S_Read. When in_word = 1 the word on the link is matrix
// element (in_row, in_col) of the current frame; in_start = 1 (a control word) starts a
// frame and clears every unit's state of the previous one ("kill"). frame_open: a frame
// is being read or computed; frame_run: all 36 words are in, the result is being
// computed and sent, until status_sent. discards: partial frames discarded since the
// last status word (saturating).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_frame_rx (
    input  wire       clk,
    input  wire       rst,

    // FSL slave side (data goes straight to the memories)
    input  wire       s_exists,
    input  wire       s_control,
    output wire       s_read,

    // the word read this clock
    output wire       in_start,
    output wire       in_word,
    output wire [2:0] in_row,
    output wire [2:0] in_col,

    // frame state
    input  wire       status_sent,
    output wire       frame_open,
    output wire       frame_run,
    output wire [7:0] discards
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

    wire in_stray = s_read && !s_control && fstate_q == F_IDLE;
    wire in_last  = in_word && in_row == IDX_LAST && in_col == IDX_LAST;
    wire discard  = (in_start && fstate_q == F_LOAD) || (in_stray && !stray_q);

    assign in_start = s_read && s_control;
    assign in_word  = s_read && (s_control || fstate_q == F_LOAD);
    assign in_row   = in_start ? 3'd0 : row_q;
    assign in_col   = in_start ? 3'd0 : col_q;

    always @* begin
        fstate_d   = fstate_q;
        row_d      = row_q;
        col_d      = col_q;
        stray_d    = stray_q;
        discards_d = discards_q;
        if (in_word) begin
            col_d = (in_col == IDX_LAST) ? 3'd0 : in_col + 3'd1;
            row_d = (in_col == IDX_LAST) ? in_row + 3'd1 : in_row;
        end
        if (in_start) begin
            fstate_d = F_LOAD;
        end
        if (in_last) begin
            fstate_d = F_RUN;
        end
        if (status_sent) begin
            fstate_d = F_IDLE;
        end
        if (in_stray) begin
            stray_d = 1'b1;
        end else if (in_start) begin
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
