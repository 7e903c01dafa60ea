// hough_circle -- fixed-radius circle Hough transform with peak picking, one pixel per clock.
//
// Ghorbel 2012 C.5, Ghorbel 2013 (docs/algorithms.md section 13.6): the edge map in, the
// centres of the circles of radius RADIUS out, as a raster of {peak, votes} and as a peak
// strobe (p_valid_o with m_x, m_y, m_votes: one record per peak, raster order).
//
//   s_data (edge) --> hough_acc (ring accumulator, 2*RADIUS + 1 rows) --> v_* (votes)
//                 --> hough_peak (non-maximum suppression, (2*NMS_R + 1)^2) --> m_*
//
// Ports: the ubibot stream in (1 bit) and out (m_valid / m_sof / m_eol / m_x / m_y, m_peak,
// m_votes); the votes stream between the two cores (v_valid_o, v_sof_o, v_eol_o, v_x_o,
// v_y_o, v_votes_o: a bench taps it); p_valid_o = m_valid & m_peak; err_o[0] hough_acc's,
// err_o[1] hough_peak's (sticky until rst).
//
// Parameters: WIDTH, HEIGHT (pixels), RADIUS (pixels), VOTE_W (bits, the bit length of the
// perimeter's pixel count), NMS_R (pixels), VMIN (votes), X_W, Y_W (derived).
//
// Latency: hough_acc 3 from a(k + RADIUS*(WIDTH + 1)), then hough_peak 2 from its window's
// t(k + NMS_R*(WIDTH + 1)); vertical blanking >= max(RADIUS, NMS_R)*(WIDTH + 1) + 1.
// Memory at 640 wide, RADIUS 8, NMS_R 2: 17 x 640 x 6 + 640 x 24 = 80,640 bits.
// models/hough_circle.py (hough_circle: HoughAcc, HoughPeak).
`default_nettype none
module hough_circle #(
    parameter integer WIDTH  = 640,    // pixels per line
    parameter integer HEIGHT = 480,    // lines per frame
    parameter integer RADIUS = 8,      // circle radius, pixels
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
    input  wire              s_data,
    output wire              v_valid_o,
    output wire              v_sof_o,
    output wire              v_eol_o,
    output wire [X_W-1:0]    v_x_o,
    output wire [Y_W-1:0]    v_y_o,
    output wire [VOTE_W-1:0] v_votes_o,
    output wire              m_valid,
    output wire              m_sof,
    output wire              m_eol,
    output wire [X_W-1:0]    m_x,
    output wire [Y_W-1:0]    m_y,
    output wire              m_peak,
    output wire [VOTE_W-1:0] m_votes,
    output wire              p_valid_o,
    output wire [1:0]        err_o
);
    hough_acc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .RADIUS(RADIUS), .VOTE_W(VOTE_W), .X_W(X_W),
                .Y_W(Y_W)) u_acc (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_data(s_data), .m_valid(v_valid_o), .m_sof(v_sof_o), .m_eol(v_eol_o), .m_x(v_x_o),
        .m_y(v_y_o), .m_data(v_votes_o), .err_o(err_o[0]));
    hough_peak #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .VOTE_W(VOTE_W), .NMS_R(NMS_R), .VMIN(VMIN),
                 .X_W(X_W), .Y_W(Y_W)) u_peak (
        .clk(clk), .rst(rst), .s_valid(v_valid_o), .s_sof(v_sof_o), .s_eol(v_eol_o),
        .s_data(v_votes_o), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x),
        .m_y(m_y), .m_peak(m_peak), .m_votes(m_votes), .err_o(err_o[1]));
    assign p_valid_o = m_valid & m_peak;
endmodule
`resetall
