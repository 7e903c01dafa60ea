// noise_filter -- three-row vertical noise filter of the colour marks, one pixel per clock.
//
// Yu 2011, eq. 4.5 (docs/algorithms.md, "Noise filter"): a mark survives only if the same
// column is marked in three consecutive rows. Each of the DATA_W bits of a sample is one
// colour's mark (bit 1 green, bit 0 blue in the detection chain) and is filtered on its own:
//
//     m_data(y, x) = s_data(y-1, x) & s_data(y, x) & s_data(y+1, x)      (bitwise)
//
// The output is aligned to the centre row: the source's causal form M(i) & M(i-1) & M(i-2)
// gives the same value one row later, so our row y is its row y + 1 and the row shift the
// thesis compensates downstream is folded into m_y. Outside the frame a row is unmarked
// (constant 0 border), so the top and the bottom row of the output are always 0.
//
//        s_data --> [stream_window 3x1, constant 0 border] --w_data: rows y-1, y, y+1-->
//                   AND --> [m_* registers]
//
// Mark support (SUPPORT, one bit per colour, 0 = off: the filter above alone). A colour
// whose SUPPORT bit is set keeps a filtered mark only if its left or right neighbour in the
// same row survived the filter too ("rule A", docs/tracker_accuracy.md: it removes the
// 1-px-wide vertical streaks the three-row AND lets through, which widen the tracker's
// boxes); columns outside the frame are unmarked:
//
//     v(y, x)      = s_data(y-1, x) & s_data(y, x) & s_data(y+1, x)
//     m_data(y, x) = v(y, x) & (~SUPPORT | v(y, x-1) | v(y, x+1))               (bitwise)
//
// With SUPPORT != 0 the window is 3 x 3 (one column more of lag: models/noise_filter.py).
//
// Ports: the ubibot stream in (s_valid / s_sof / s_eol / s_data) and out (m_valid / m_sof /
// m_eol / m_x / m_y / m_data, raster order); err_o (sticky until rst) is the window's: a line
// end not at column WIDTH-1, a sample outside a frame, a new frame before the flush ended.
//
// Parameters
//   WIDTH, HEIGHT  frame size in pixels
//   DATA_W         mark bits per sample (one per colour)
//   SUPPORT        [DATA_W-1:0] colours with the mark support rule (0: none)
//   X_W, Y_W       m_x / m_y widths (derived)
//
// Latency: the output of centre k (raster index) is taken by the next core on clock
// t(k + WIDTH) + 2 (SUPPORT != 0: t(k + WIDTH + 1) + 2), where t(n) is the clock input sample n was taken on (the flush after the
// frame's last sample advances one per clock); models/noise_filter.py. Memory: one line RAM
// of WIDTH words x 2*DATA_W bits (two 1-bit line buffers per colour).
`default_nettype none
module noise_filter #(
    parameter integer WIDTH  = 1280,   // pixels per line
    parameter integer HEIGHT = 1024,   // lines per frame
    parameter integer DATA_W = 2,      // mark bits per sample, one per colour
    parameter [DATA_W-1:0] SUPPORT = {DATA_W{1'b0}},  // colours with the mark support rule
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              s_valid,
    input  wire              s_sof,
    input  wire              s_eol,
    input  wire [DATA_W-1:0] s_data,
    output reg               m_valid,
    output reg               m_sof,
    output reg               m_eol,
    output reg  [X_W-1:0]    m_x,
    output reg  [Y_W-1:0]    m_y,
    output reg  [DATA_W-1:0] m_data,
    output wire              err_o
);
    localparam integer COLS = (SUPPORT != {DATA_W{1'b0}}) ? 3 : 1;
    wire                  w_valid, w_sof, w_eol;
    wire [X_W-1:0]        w_x;
    wire [Y_W-1:0]        w_y;
    wire [3*COLS*DATA_W-1:0] w_data;   // element (i, j) at [(i*COLS + j)*DATA_W]: row y-1+i

    stream_window #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .ROWS(3), .COLS(COLS), .DATA_W(DATA_W),
                    .BORDER(1), .BORDER_VALUE({DATA_W{1'b0}}), .X_W(X_W), .Y_W(Y_W)) u_win (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_data(s_data), .w_valid(w_valid), .w_sof(w_sof), .w_eol(w_eol), .w_x(w_x),
        .w_y(w_y), .w_data(w_data), .err_o(err_o));

    // v per window column: the three-row AND
    wire [COLS*DATA_W-1:0] v;
    genvar j;
    generate
        for (j = 0; j < COLS; j = j + 1) begin : g_col
            assign v[j*DATA_W +: DATA_W] = w_data[j*DATA_W +: DATA_W]
                                         & w_data[(COLS + j)*DATA_W +: DATA_W]
                                         & w_data[(2*COLS + j)*DATA_W +: DATA_W];
        end
    endgenerate
    wire [DATA_W-1:0] keep;
    generate
        if (COLS == 3) begin : g_support
            assign keep = v[DATA_W +: DATA_W] & (~SUPPORT | v[0 +: DATA_W] | v[2*DATA_W +: DATA_W]);
        end else begin : g_plain
            assign keep = v;
        end
    endgenerate

    always @(posedge clk) begin
        m_valid <= w_valid;
        m_sof   <= w_sof;
        m_eol   <= w_eol;
        m_x     <= w_x;
        m_y     <= w_y;
        m_data  <= keep;
        if (rst) begin
            m_valid <= 1'b0;
            m_sof   <= 1'b0;
            m_eol   <= 1'b0;
        end
    end
endmodule
`resetall
