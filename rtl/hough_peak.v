// hough_peak -- peak picking with non-maximum suppression on a stream of Hough votes.
//
// Ghorbel 2012 C.5 step 4, "find one or several maxima in the accumulator" (docs/algorithms.md
// section 13.6). A centre is a peak when its votes reach VMIN and no vote in its
// (2*NMS_R + 1)^2 neighbourhood is larger (outside the frame 0):
//     m_peak(y, x) = v(y, x) >= VMIN  and  v(y, x) >= v(y + dy, x + dx) for |dy|, |dx| <= NMS_R
// Tie rule [choice]: ties are kept -- every centre of a plateau of equal maxima is a peak.
// The rule is its own mirror image (a mirrored vote map gives the mirrored peaks), which
// "the first in raster order wins" is not; the localization step merges the peaks of a
// plateau (models/localize.py).
//
//   s_data (votes) --> [stream_window (2 NMS_R + 1)^2, constant 0] --> compare --> m_*
//
// Ports: the ubibot stream in (s_valid / s_sof / s_eol / s_data = votes) and out (m_valid /
// m_sof / m_eol / m_x / m_y, m_peak, m_votes = the centre's votes); err_o is the window's.
//
// Parameters
//   WIDTH, HEIGHT  frame size in pixels
//   VOTE_W         vote bits
//   NMS_R          suppression radius in pixels (>= 1)
//   VMIN           least votes of a peak (1 .. 2^VOTE_W - 1)
//   X_W, Y_W       m_x / m_y widths (derived)
//
// Latency: 2 from the clock the window completes centre k, t(k + NMS_R*WIDTH + NMS_R)
// (the window register, the output register); vertical blanking >= NMS_R*(WIDTH + 1) + 1.
// Memory: one line RAM of WIDTH x 2*NMS_R*VOTE_W bits. models/hough_circle.py (HoughPeak).
`default_nettype none
module hough_peak #(
    parameter integer WIDTH  = 640,    // pixels per line
    parameter integer HEIGHT = 480,    // lines per frame
    parameter integer VOTE_W = 6,      // vote count bits
    parameter integer NMS_R  = 2,      // suppression radius, pixels
    parameter integer VMIN   = 22,     // least votes of a peak
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              s_valid,
    input  wire              s_sof,
    input  wire              s_eol,
    input  wire [VOTE_W-1:0] s_data,
    output reg               m_valid,
    output reg               m_sof,
    output reg               m_eol,
    output reg  [X_W-1:0]    m_x,
    output reg  [Y_W-1:0]    m_y,
    output reg               m_peak,
    output reg  [VOTE_W-1:0] m_votes,
    output wire              err_o
);
    localparam integer N = 2 * NMS_R + 1;
    localparam integer C = NMS_R * N + NMS_R;            // the centre element
    localparam [VOTE_W-1:0] V_MIN = VMIN[VOTE_W-1:0];
    generate
        if (NMS_R < 1) begin : g_bad_nms_r
            hough_peak_nms_r_must_be_positive u_nms_r_error ();
        end
        if (VMIN < 1 || VMIN >= (1 << VOTE_W)) begin : g_bad_vmin
            hough_peak_vmin_must_fit_vote_w u_vmin_error ();
        end
    endgenerate

    wire                  w_valid, w_sof, w_eol;
    wire [X_W-1:0]        w_x;
    wire [Y_W-1:0]        w_y;
    wire [N*N*VOTE_W-1:0] w_data;
    stream_window #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .ROWS(N), .COLS(N), .DATA_W(VOTE_W),
                    .BORDER(1), .BORDER_VALUE({VOTE_W{1'b0}}), .X_W(X_W), .Y_W(Y_W)) u_win (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_data(s_data), .w_valid(w_valid), .w_sof(w_sof), .w_eol(w_eol), .w_x(w_x),
        .w_y(w_y), .w_data(w_data), .err_o(err_o));

    wire [VOTE_W-1:0] centre = w_data[C*VOTE_W +: VOTE_W];
    reg               is_max;
    integer           e;
    always @(*) begin
        is_max = 1'b1;
        for (e = 0; e < N * N; e = e + 1)
            if (w_data[e*VOTE_W +: VOTE_W] > centre)
                is_max = 1'b0;
    end

    always @(posedge clk) begin
        m_valid <= w_valid;
        m_sof   <= w_sof;
        m_eol   <= w_eol;
        m_x     <= w_x;
        m_y     <= w_y;
        m_peak  <= is_max && centre >= V_MIN;
        m_votes <= centre;
        if (rst) begin
            m_valid <= 1'b0;
            m_sof   <= 1'b0;
            m_eol   <= 1'b0;
        end
    end
endmodule
`resetall
