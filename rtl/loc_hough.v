// loc_hough -- the localization chain (Ghorbel 2012, 2013; docs/algorithms.md section 13.7) as
// one synthesizable block:
//
//   {R, G, B} stream --> grayscale --grey--> sobel --|G|--> threshold --edge bit-->
//   [erosion, 5x5 diamond] --> hough_circle (hough_acc --votes--> hough_peak) --> m_*, peaks
//
// ERODE 1: tracking mode, the robot image (with erosion); ERODE 0: reference mode, the landmark
// image (Ghorbel 2012 erodes the robot image only: the threshold's stream goes straight to the
// Hough stage). The front is rtl/loc_front.v itself (u_front). The bench top
// tb/loc_hough/tb_loc_hough.v instantiates this module (its tap monitors read the stage streams
// inside it by name: u_loc.u_front.a_*, b_*, c_*, and u_loc.e_*), so the bench
// simulates the very wiring `make synth` / `make pnr` measure (tb/cores.py entry "loc_hough").
//
// Ports: the RGB stream in (s_x / s_y: grayscale takes them); the accumulator's votes stream
// (v_*_o); the peak stream out (m_*: m_peak, m_votes per pixel); p_valid_o, one clock per peak
// (with m_x, m_y, m_votes); err_o: bit 0 sobel, bit 1 erosion (0 without it), bits 3:2
// hough_circle (hough_acc, hough_peak): each core's sticky err_o.
//
// Parameters: WIDTH, HEIGHT (pixels); GREY_W (bits of grey); MODE (rtl/sobel.v: 0 exact root,
// 1 |Gx|+|Gy|, 2 shift-add root); THRESH (in sobel's magnitude units, GREY_W + 3 bits);
// RADIUS, VOTE_W, NMS_R, VMIN (rtl/hough_circle.v); ERODE (1: erosion in the chain).
`default_nettype none
module loc_hough #(
    parameter integer WIDTH  = 640,
    parameter integer HEIGHT = 480,
    parameter integer GREY_W = 8,
    parameter integer MODE   = 0,
    parameter integer THRESH = 128,
    parameter integer RADIUS = 8,
    parameter integer VOTE_W = 6,
    parameter integer NMS_R  = 2,
    parameter integer VMIN   = 22,
    parameter integer ERODE  = 1,
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              s_valid,
    input  wire              s_sof,
    input  wire              s_eol,
    input  wire [X_W-1:0]    s_x,
    input  wire [Y_W-1:0]    s_y,
    input  wire [35:0]       s_data,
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
    output wire [3:0]        err_o
);
    // the front (rtl/loc_front.v: grayscale -> sobel -> threshold -> [erosion]) -> hough_circle;
    // the bench's tap monitors read the front's stage streams inside u_front (a_*, b_*, c_*) and
    // this stream (e_*) by name
    wire              e_valid, e_sof, e_eol, e_data;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [X_W-1:0]    e_x;      // read by the bench's tap only (hough_circle counts its own)
    wire [Y_W-1:0]    e_y;
    /* verilator lint_on UNUSEDSIGNAL */

    loc_front #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .GREY_W(GREY_W), .MODE(MODE), .THRESH(THRESH),
                .ERODE(ERODE), .X_W(X_W), .Y_W(Y_W)) u_front (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .s_data(s_data), .m_valid(e_valid), .m_sof(e_sof), .m_eol(e_eol),
        .m_x(e_x), .m_y(e_y), .m_data(e_data), .err_o(err_o[1:0]));

    hough_circle #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .RADIUS(RADIUS), .VOTE_W(VOTE_W),
                   .NMS_R(NMS_R), .VMIN(VMIN)) u_hough (
        .clk(clk), .rst(rst), .s_valid(e_valid), .s_sof(e_sof), .s_eol(e_eol),
        .s_data(e_data), .v_valid_o(v_valid_o), .v_sof_o(v_sof_o), .v_eol_o(v_eol_o),
        .v_x_o(v_x_o), .v_y_o(v_y_o), .v_votes_o(v_votes_o), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_peak(m_peak), .m_votes(m_votes),
        .p_valid_o(p_valid_o), .err_o(err_o[3:2]));
endmodule
`resetall
