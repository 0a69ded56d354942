// Formal properties of hdl/uart/uart_baud_gen.v, read by Yosys' slang frontend.
//
// rst is free in every clock. With M = C_CLK_FREQ/G and INC = 16*C_BAUDRATE/G
// (G = gcd), the wrapper counts the clocks n since reset modulo M and the ticks in the
// current period of M clocks. Properties:
//   - exact rate: after n clocks of a period, floor(n*INC/M) ticks have come, so every
//     M clocks bring exactly INC ticks (16 x C_BAUDRATE per C_CLK_FREQ clocks, no error);
//   - spacing: consecutive ticks are floor(M/INC) or ceil(M/INC) clocks apart (at least
//     4), so every tick is a one-clock pulse;
//   - no tick in the clock after rst.

`default_nettype none

module uart_baud_gen_formal #(
    parameter integer C_CLK_FREQ = 50000000,
    parameter integer C_BAUDRATE = 115200
) (
    input wire clk,
    input wire rst
);

    function integer gcd(input integer a, input integer b);
        integer x, y, r, i;
        begin
            x = a;
            y = b;
            for (i = 0; i < 48; i = i + 1) begin
                if (y != 0) begin
                    r = x % y;
                    x = y;
                    y = r;
                end
            end
            gcd = x;
        end
    endfunction

    localparam integer G   = gcd(C_CLK_FREQ, 16 * C_BAUDRATE);
    localparam integer M   = C_CLK_FREQ / G;
    localparam integer INC = (16 * C_BAUDRATE) / G;
    localparam integer LO  = M / INC;                      // shortest tick spacing
    localparam integer HI  = (M + INC - 1) / INC;          // longest
    localparam integer NW  = $clog2(M + 1) + 1;
    localparam integer PW  = $clog2(M * INC + M + 1) + 1;
    localparam [PW-1:0] PM = M;
    localparam [PW-1:0] PI = INC;

    wire tick;

    uart_baud_gen #(.C_CLK_FREQ(C_CLK_FREQ), .C_BAUDRATE(C_BAUDRATE)) dut (
        .clk(clk), .rst(rst), .tick(tick));

    // Periods: clocks 1..M after reset, M+1..2M, ... (a period's last tick comes at its
    // last clock). n is the clock in the period (f_n), ticks counted up to n (T).
    // f_prod = n*INC and f_tm = M * (ticks before n) are kept by additions only.
    reg          f_init = 1'b0;
    reg          f_rst_past = 1'b0;
    reg [NW-1:0] f_n = {NW{1'b0}};
    reg [PW-1:0] f_prod = {PW{1'b0}};
    reg [PW-1:0] f_tm = {PW{1'b0}};
    reg [NW-1:0] f_k = {NW{1'b0}};          // ticks before n in this period
    reg [NW-1:0] f_gap = {NW{1'b0}};        // clocks since the last tick (or reset)
    reg [PW-1:0] f_gi = {PW{1'b0}};         // f_gap * INC
    reg          f_ticked = 1'b0;           // a tick since reset
    reg          f_wrapped = 1'b0;          // a whole period completed: cover

    wire [PW-1:0] f_t = f_tm + (tick ? PM : {PW{1'b0}});   // M * ticks up to n

    always @(*) if (!f_init) assume (rst);

    always @(posedge clk) begin
        f_rst_past <= rst;
        if (rst) begin
            f_init    <= 1'b1;
            f_n       <= {NW{1'b0}};
            f_prod    <= {PW{1'b0}};
            f_tm      <= {PW{1'b0}};
            f_k       <= {NW{1'b0}};
            f_gap     <= {NW{1'b0}};
            f_gi      <= {PW{1'b0}};
            f_ticked  <= 1'b0;
            f_wrapped <= 1'b0;
        end else begin
            if (f_n == M) begin
                f_n       <= {{(NW-1){1'b0}}, 1'b1};
                f_prod    <= PI;
                f_tm      <= {PW{1'b0}};
                f_k       <= {NW{1'b0}};
                f_wrapped <= 1'b1;
            end else begin
                f_n    <= f_n + 1'b1;
                f_prod <= f_prod + PI;
                f_tm   <= f_t;
                f_k    <= f_k + {{(NW-1){1'b0}}, tick};
            end
            if (tick) begin
                f_ticked <= 1'b1;
                f_gap    <= {{(NW-1){1'b0}}, 1'b1};
                f_gi     <= PI;
            end else if (f_gap <= HI) begin
                f_gap <= f_gap + 1'b1;
                f_gi  <= f_gi + PI;
            end
        end
    end

    always @(*) if (f_init) begin
        if (f_rst_past) assert (!tick);
        // exact rate: T = floor(n*INC/M), i.e. T*M <= n*INC < T*M + M; at n = M this
        // is T = INC
        assert (f_t <= f_prod && f_prod < f_t + PM);
        assert (f_n <= M);
        if (f_n == {NW{1'b0}}) assert (f_prod == {PW{1'b0}} && !f_ticked);
        if (tick && f_ticked) assert (f_gap >= LO && f_gap <= HI);
        if (f_ticked) assert (f_gap <= HI);
        // internal: the accumulator is n*INC - T*M, grown by INC a clock since the
        // last tick
        assert (f_prod == f_n * PI);
        assert (f_k <= INC);
        assert (f_tm == f_k * PM);
        assert (f_gi == f_gap * PI);
        assert (dut.acc_q == f_prod - f_t);
        if (f_n != {NW{1'b0}}) assert (tick == (dut.acc_q < INC));
        if (!tick) assert (f_gi <= f_prod - f_t && f_prod - f_t < f_gi + PI);
    end

    always @(posedge clk) begin
        cover (f_init && tick && f_ticked && f_gap == LO);
        cover (f_init && tick && f_ticked && f_gap == HI);
        cover (f_init && f_n == M);           // a whole period: INC ticks
    end

endmodule
