// hough_acc -- fixed-radius circle Hough accumulator, streaming, one pixel per clock.
//
// Ghorbel 2012 C.5 (docs/algorithms.md section 13.6). Every edge pixel votes for the centres
// of the circles of radius RADIUS through it; with the perimeter table P (the midpoint circle,
// = skimage.draw.circle_perimeter(0, 0, RADIUS) as a set, each pixel once)
//     m_data(y0, x0) = sum over (dy, dx) in P of s_data(y0 + dy, x0 + dx)   (0 outside)
//
// Ring accumulator: votes for centre row y0 come only from edge rows y0 - RADIUS .. y0 +
// RADIUS, so S = 2*RADIUS + 1 accumulator rows (one RAM of WIDTH x VOTE_W bits each) suffice.
// A 1 x S stream_window (constant-0 border) gives, for each edge pixel (xc, y) with its S
// horizontal neighbours, the row sums c(dy) = popcount(window & ring_row(dy)) for every dy;
// accumulator row (y - dy) mod S takes c(dy) at column xc (written, not added, when dy =
// -RADIUS or y = 0: the row's first contribution; the slot held another row before). Row
// y0 = y - RADIUS gets its last contribution (dy = +RADIUS) now and is given out, column by
// column, as the raster passes edge row y0 + RADIUS; its slot then serves row y + RADIUS.
// After a frame's last pixel the core runs RADIUS more rows of zero edges by itself, one per
// clock (the flush), to give out the last RADIUS rows. No frame store.
//
//   s_data -> [stream_window 1 x S] -> S popcounts c(dy) -> rotate to slots (row mod S)
//          -> S x (RAM read + c, or c) -> RAM write; the dy = +RADIUS slot's sum -> m_*
//
// Ports: the ubibot stream in (s_valid / s_sof / s_eol / s_data, 1 bit) and out (m_valid /
// m_sof / m_eol / m_x / m_y / m_data = the votes, VOTE_W bits); err_o (sticky until rst): the
// window's checks, or a frame whose first centre comes before the previous frame's flush
// ended.
//
// Parameters
//   WIDTH, HEIGHT  frame size in pixels (WIDTH >= 4)
//   RADIUS         circle radius in pixels (>= 1)
//   VOTE_W         vote bits: bit length of |P| (models.hough_circle.vote_bits); checked
//   X_W, Y_W       m_x / m_y widths (derived)
//
// Latency: 3 from the clock the window advance completes centre k's last contribution,
// a(k + D), D = RADIUS*WIDTH + RADIUS (a(n) = t(n) for n < N, t(N-1) + n - N + 1 in the
// flush): the window register, the row-sum register, the output register. Vertical blanking
// >= D + 1 clocks. Memory: S RAMs of WIDTH x VOTE_W bits (at 640 wide, RADIUS 8, 6 bits:
// 17 x 3,840 = 65,280 bits). models/hough_circle.py (HoughAcc).
`default_nettype none
module hough_acc #(
    parameter integer WIDTH  = 640,    // pixels per line
    parameter integer HEIGHT = 480,    // lines per frame
    parameter integer RADIUS = 8,      // circle radius, pixels
    parameter integer VOTE_W = 6,      // vote count bits
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              s_valid,
    input  wire              s_sof,
    input  wire              s_eol,
    input  wire              s_data,
    output reg               m_valid,
    output reg               m_sof,
    output reg               m_eol,
    output reg  [X_W-1:0]    m_x,
    output reg  [Y_W-1:0]    m_y,
    output reg  [VOTE_W-1:0] m_data,
    output wire              err_o
);
    localparam integer S     = 2 * RADIUS + 1;             // accumulator rows
    localparam integer SL_W  = $clog2(S);                  // slot index bits
    localparam integer YE_W  = $clog2(HEIGHT + RADIUS + 1); // edge row, flush rows included
    localparam integer FL    = RADIUS * WIDTH;             // flush advances
    localparam integer FL_W  = $clog2(FL + 1);
    localparam integer XL    = WIDTH - 1;
    localparam integer YL    = HEIGHT - 1;
    localparam [X_W-1:0]  X_LAST = XL[X_W-1:0];
    localparam [Y_W-1:0]  Y_LAST = YL[Y_W-1:0];
    localparam [FL_W-1:0] FL_N   = FL[FL_W-1:0];
    localparam [YE_W-1:0] Y_FL0  = HEIGHT[YE_W-1:0];
    localparam [YE_W-1:0] Y_R    = RADIUS[YE_W-1:0];
    localparam integer    SM1    = S - 1;
    localparam integer    PAD_L  = $clog2(VOTE_W);     // VOTE_W >= 3 (the ring has >= 4 pixels)
    localparam integer    PAD    = 1 << PAD_L;
    localparam [SL_W-1:0] SL_LAST = SM1[SL_W-1:0];

    // ---- the perimeter table (the loop of models.hough_circle.perimeter)
    // ring_row(dy): bit RADIUS + dx set when (dy, dx) is on the circle
    function [S-1:0] ring_row;
        input integer dy;
        integer x, y, d, i;
        reg [S-1:0] m;
        begin
            m = {S{1'b0}};
            x = 0;
            y = RADIUS;
            d = 3 - 2 * RADIUS;
            for (i = 0; i <= RADIUS; i = i + 1) begin
                if (y >= x) begin
                    if (y == dy || -y == dy) begin
                        m[RADIUS + x] = 1'b1;
                        m[RADIUS - x] = 1'b1;
                    end
                    if (x == dy || -x == dy) begin
                        m[RADIUS + y] = 1'b1;
                        m[RADIUS - y] = 1'b1;
                    end
                    if (d < 0) begin
                        d = d + 4 * x + 6;
                    end else begin
                        d = d + 10 + 4 * (x - y);
                        y = y - 1;
                    end
                    x = x + 1;
                end
            end
            ring_row = m;
        end
    endfunction

    // all rows: row i = dy + RADIUS at bits [i*S +: S]
    function [S*S-1:0] ring_all;
        input integer dummy;
        integer k;
        begin
            ring_all = {S*S{1'b0}};
            for (k = 0; k < S; k = k + 1)
                ring_all[k*S +: S] = ring_row(k - RADIUS + dummy);
        end
    endfunction

    function integer ring_count;
        input [S*S-1:0] m;
        integer b;
        begin
            ring_count = 0;
            for (b = 0; b < S * S; b = b + 1)
                ring_count = ring_count + m[b];
        end
    endfunction

    localparam [S*S-1:0] RING = ring_all(0);
    localparam integer COUNT = ring_count(RING);

    // the number of set bits of row k of the ring
    function integer ring_bits;
        input integer k;
        integer b;
        begin
            ring_bits = 0;
            for (b = 0; b < S; b = b + 1)
                ring_bits = ring_bits + RING[k*S + b];
        end
    endfunction

    // the column (bit) of the n-th set bit of row k of the ring, -1 when the row has fewer
    function integer ring_bit;
        input integer k;
        input integer n;
        integer b, c;
        begin
            ring_bit = -1;
            c = 0;
            for (b = 0; b < S; b = b + 1)
                if (RING[k*S + b]) begin
                    if (c == n)
                        ring_bit = b;
                    c = c + 1;
                end
        end
    endfunction
    generate
        if (RADIUS < 1) begin : g_bad_radius
            hough_acc_radius_must_be_positive u_radius_error ();
        end
        if (WIDTH < 4) begin : g_bad_width
            hough_acc_width_must_be_at_least_4 u_width_error ();
        end
        if (COUNT >= (1 << VOTE_W) || COUNT < (1 << (VOTE_W - 1))) begin : g_bad_vote_w
            hough_acc_vote_w_must_be_bit_length_of_ring_count u_vote_w_error ();
        end
    endgenerate

    // ---- the horizontal window: S edge bits around (w_x, w_y), 0 outside the frame
    wire           w_valid;
    wire [X_W-1:0] w_x;
    wire [Y_W-1:0] w_y;
    wire [S-1:0]   w_data;         // bit j: dx = j - RADIUS
    wire           err_win;
    /* verilator lint_off UNUSEDSIGNAL */
    wire           w_sof, w_eol;
    /* verilator lint_on UNUSEDSIGNAL */
    stream_window #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .ROWS(1), .COLS(S), .DATA_W(1),
                    .BORDER(1), .BORDER_VALUE(1'b0), .X_W(X_W), .Y_W(Y_W)) u_win (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_data(s_data), .w_valid(w_valid), .w_sof(w_sof), .w_eol(w_eol), .w_x(w_x),
        .w_y(w_y), .w_data(w_data), .err_o(err_win));

    // ---- flush: RADIUS rows of zero edges after the frame's last centre, one per clock
    reg  [FL_W-1:0] fl_cnt_q;
    reg  [X_W-1:0]  fl_x_q;
    reg  [YE_W-1:0] fl_y_q;
    reg             err_fl_q;
    wire            flushing = (fl_cnt_q != {FL_W{1'b0}});
    always @(posedge clk) begin
        if (w_valid) begin
            if (flushing)
                err_fl_q <= 1'b1;                  // a new frame inside the flush
            fl_cnt_q <= (w_x == X_LAST && w_y == Y_LAST) ? FL_N : {FL_W{1'b0}};
            fl_x_q   <= {X_W{1'b0}};
            fl_y_q   <= Y_FL0;
        end else if (flushing) begin
            fl_cnt_q <= fl_cnt_q - 1'b1;
            fl_x_q   <= (fl_x_q == X_LAST) ? {X_W{1'b0}} : fl_x_q + 1'b1;
            fl_y_q   <= (fl_x_q == X_LAST) ? fl_y_q + 1'b1 : fl_y_q;
        end
        if (rst) begin
            fl_cnt_q <= {FL_W{1'b0}};
            err_fl_q <= 1'b0;
        end
    end
    assign err_o = err_win | err_fl_q;

    // ---- the advance: a window centre or a flush centre
    wire            v_valid = w_valid | flushing;
    wire [X_W-1:0]  v_x     = w_valid ? w_x : fl_x_q;
    wire [YE_W-1:0] v_y     = w_valid ? {{(YE_W - Y_W){1'b0}}, w_y} : fl_y_q;
    wire [S-1:0]    v_data  = w_valid ? w_data : {S{1'b0}};

    // edge row mod S (0 at each frame's first centre)
    reg  [SL_W-1:0] ymod_q;
    wire            top_row = (v_y == {YE_W{1'b0}});
    wire [SL_W-1:0] ymod = (v_x == {X_W{1'b0}} && top_row) ? {SL_W{1'b0}} : ymod_q;
    always @(posedge clk) begin
        if (v_valid && v_x == X_LAST)
            ymod_q <= (ymod == SL_LAST) ? {SL_W{1'b0}} : ymod + 1'b1;
        else if (v_valid)
            ymod_q <= ymod;
    end

    // row sums c(dy), rotated to the slots: slot j holds centre rows y0 = j (mod S); at edge
    // row y its dy = y - y0, index i = dy + RADIUS = (ymod - j + RADIUS) mod S
    reg [S*VOTE_W-1:0] c_slot;
    reg [S-1:0]        first_slot;
    reg [SL_W-1:0]     emit_slot;
    // c(dy) of row i = dy + RADIUS: a chain of adders over the ring's set bits of that row
    // only (structural, so a simulator evaluates just those bits)
    wire [S*VOTE_W-1:0] c_row;
    genvar gk, gn;
    generate
        for (gk = 0; gk < S; gk = gk + 1) begin : g_row
            localparam integer NB = ring_bits(gk);     // set bits of this row (>= 1)
            wire [(NB+1)*VOTE_W-1:0] part;             // part n: the sum of the first n
            assign part[0 +: VOTE_W] = {VOTE_W{1'b0}};
            for (gn = 0; gn < NB; gn = gn + 1) begin : g_bit
                assign part[(gn+1)*VOTE_W +: VOTE_W] = part[gn*VOTE_W +: VOTE_W] +
                    {{(VOTE_W - 1){1'b0}}, v_data[ring_bit(gk, gn)]};
            end
            assign c_row[gk*VOTE_W +: VOTE_W] = part[NB*VOTE_W +: VOTE_W];
        end
    endgenerate

    // rows padded to PAD = 2^PAD_L bits, so a row's place is its index shifted (no multiply)
    wire [S*PAD-1:0] c_pad;
    generate
        for (gk = 0; gk < S; gk = gk + 1) begin : g_pad
            assign c_pad[gk*PAD +: VOTE_W] = c_row[gk*VOTE_W +: VOTE_W];
            if (PAD > VOTE_W) begin : g_zero
                assign c_pad[gk*PAD + VOTE_W +: PAD - VOTE_W] = {(PAD - VOTE_W){1'b0}};
            end
        end
    endgenerate

    integer j, t;
    reg [SL_W+PAD_L-1:0] row_at;
    always @(*) begin
        emit_slot = {SL_W{1'b0}};
        for (j = 0; j < S; j = j + 1) begin
            t = {{(32 - SL_W){1'b0}}, ymod} + RADIUS + S - j;
            if (t >= S) t = t - S;
            if (t >= S) t = t - S;
            row_at = {t[SL_W-1:0], {PAD_L{1'b0}}};
            c_slot[j*VOTE_W +: VOTE_W] = c_pad[row_at +: VOTE_W];
            first_slot[j] = (t == 0) || top_row;
            if (t == S - 1)
                emit_slot = j[SL_W-1:0];
        end
    end

    // ---- stage 1: row sums, slot flags, the RAM reads
    reg                s1_valid_q;
    reg  [X_W-1:0]     s1_x_q;
    reg  [YE_W-1:0]    s1_y_q;
    reg  [S*VOTE_W-1:0] s1_c_q;
    reg  [S-1:0]       s1_first_q;
    reg  [SL_W-1:0]    s1_emit_q;
    wire [S*VOTE_W-1:0] rd;
    always @(posedge clk) begin
        s1_valid_q <= v_valid;
        s1_x_q     <= v_x;
        s1_y_q     <= v_y;
        s1_c_q     <= c_slot;
        s1_first_q <= first_slot;
        s1_emit_q  <= emit_slot;
        if (rst)
            s1_valid_q <= 1'b0;
    end

    // ---- stage 2: accumulate, write back, give out the completed row
    reg [S*VOTE_W-1:0] sum;
    reg [S*PAD-1:0]    sum_pad;
    integer js;
    always @(*) begin
        sum_pad = {S*PAD{1'b0}};
        for (js = 0; js < S; js = js + 1) begin
            sum[js*VOTE_W +: VOTE_W] = (s1_first_q[js] ? {VOTE_W{1'b0}} :
                                        rd[js*VOTE_W +: VOTE_W]) + s1_c_q[js*VOTE_W +: VOTE_W];
            sum_pad[js*PAD +: VOTE_W] = sum[js*VOTE_W +: VOTE_W];
        end
    end
    wire [SL_W+PAD_L-1:0] emit_at = {s1_emit_q, {PAD_L{1'b0}}};

    genvar g;
    generate
        for (g = 0; g < S; g = g + 1) begin : g_slot
            reg [VOTE_W-1:0] mem [0:WIDTH-1];
            reg [VOTE_W-1:0] rd_q;
            always @(posedge clk) begin
                if (s1_valid_q)
                    mem[s1_x_q] <= sum[g*VOTE_W +: VOTE_W];
                rd_q <= mem[v_x];
            end
            assign rd[g*VOTE_W +: VOTE_W] = rd_q;
        end
    endgenerate

    wire            out_row = (s1_y_q >= Y_R);
    wire [YE_W-1:0] y0      = s1_y_q - Y_R;
    always @(posedge clk) begin
        m_valid <= s1_valid_q && out_row;
        m_sof   <= s1_valid_q && out_row && s1_x_q == {X_W{1'b0}} && y0 == {YE_W{1'b0}};
        m_eol   <= s1_valid_q && out_row && s1_x_q == X_LAST;
        m_x     <= s1_x_q;
        m_y     <= y0[Y_W-1:0];
        m_data  <= sum_pad[emit_at +: VOTE_W];
        if (rst) begin
            m_valid <= 1'b0;
            m_sof   <= 1'b0;
            m_eol   <= 1'b0;
        end
    end
endmodule
`resetall
