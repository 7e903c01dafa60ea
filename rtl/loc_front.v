// loc_front -- the front of the absolute-localization pipeline (Ghorbel 2012, 2013;
// docs/algorithms.md section 13) as one synthesizable block:
//
//   {R, G, B} stream --> grayscale --grey--> sobel --|G| (m_mag)--> threshold --edge bit-->
//   [erosion (5x5 diamond)] --> m_* (1 bit)
//
// ERODE 1 (default): the robot image's front, with erosion; ERODE 0: the landmark image's, the
// threshold's stream straight out (Ghorbel 2012 erodes the robot image only). rtl/loc_hough.v
// puts hough_circle behind this module.
//
// The bench top tb/loc_front/tb_loc_front.v instantiates this module (its tap monitors read
// the stage streams inside it by name: u_loc.a_*, b_*, c_*), so the bench simulates the very
// wiring `make synth` / `make pnr` measure (tb/cores.py entry "loc_front").
//
// Ports: the RGB stream in (s_x / s_y: grayscale takes them); the erosion's stream out;
// err_o: bit 0 sobel, bit 1 erosion (their sticky err_o, 0 without erosion; grayscale and
// threshold have none).
//
// Parameters: WIDTH, HEIGHT (pixels); GREY_W (bits of grey); MODE (rtl/sobel.v: 0 exact root,
// 1 |Gx|+|Gy|, 2 shift-add root); THRESH (in sobel's magnitude units, GREY_W + 3 bits); ERODE
// (1: erosion in the chain).
`default_nettype none
module loc_front #(
    parameter integer WIDTH  = 640,
    parameter integer HEIGHT = 480,
    parameter integer GREY_W = 8,
    parameter integer MODE   = 0,
    parameter integer THRESH = 128,
    parameter integer ERODE  = 1,
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire           clk,
    input  wire           rst,
    input  wire           s_valid,
    input  wire           s_sof,
    input  wire           s_eol,
    input  wire [X_W-1:0] s_x,
    input  wire [Y_W-1:0] s_y,
    input  wire [35:0]    s_data,
    output wire           m_valid,
    output wire           m_sof,
    output wire           m_eol,
    output wire [X_W-1:0] m_x,
    output wire [Y_W-1:0] m_y,
    output wire           m_data,
    output wire [1:0]     err_o
);
    localparam integer GW = GREY_W + 3;     // sobel's gradient / magnitude width
    // grayscale -> sobel
    wire              a_valid, a_sof, a_eol;
    wire [GREY_W-1:0] a_data;
    // sobel -> threshold
    wire              b_valid, b_sof, b_eol;
    wire [X_W-1:0]    b_x;
    wire [Y_W-1:0]    b_y;
    wire [GW-1:0]     b_mag;
    // threshold -> erosion
    wire              c_valid, c_sof, c_eol, c_data;
    // not used by the next stage (it counts its own coordinates, or takes none): synthesis
    // removes what drives them
    /* verilator lint_off UNUSEDSIGNAL */
    wire [X_W-1:0]    a_x, c_x;
    wire [Y_W-1:0]    a_y, c_y;
    wire [GW-1:0]     b_gx, b_gy;
    /* verilator lint_on UNUSEDSIGNAL */

    grayscale #(.IN_W(12), .GREY_W(GREY_W), .X_W(X_W), .Y_W(Y_W)) u_gray (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(a_valid), .m_sof(a_sof), .m_eol(a_eol), .m_x(a_x), .m_y(a_y), .m_data(a_data));

    sobel #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .GREY_W(GREY_W), .MODE(MODE)) u_sobel (
        .clk(clk), .rst(rst), .s_valid(a_valid), .s_sof(a_sof), .s_eol(a_eol), .s_data(a_data),
        .m_valid(b_valid), .m_sof(b_sof), .m_eol(b_eol), .m_x(b_x), .m_y(b_y),
        .m_gx(b_gx), .m_gy(b_gy), .m_mag(b_mag), .err_o(err_o[0]));

    threshold #(.VALUE_W(GW), .THRESH(THRESH), .X_W(X_W), .Y_W(Y_W)) u_thresh (
        .clk(clk), .rst(rst), .s_valid(b_valid), .s_sof(b_sof), .s_eol(b_eol), .s_x(b_x),
        .s_y(b_y), .s_data(b_mag), .m_valid(c_valid), .m_sof(c_sof), .m_eol(c_eol),
        .m_x(c_x), .m_y(c_y), .m_data(c_data));

    generate
        if (ERODE != 0) begin : g_erode
            erosion #(.WIDTH(WIDTH), .HEIGHT(HEIGHT)) u_erode (
                .clk(clk), .rst(rst), .s_valid(c_valid), .s_sof(c_sof), .s_eol(c_eol),
                .s_data(c_data), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x),
                .m_y(m_y), .m_data(m_data), .err_o(err_o[1]));
        end else begin : g_no_erode
            assign {m_valid, m_sof, m_eol, m_data, m_x, m_y} =
                   {c_valid, c_sof, c_eol, c_data, c_x, c_y};
            assign err_o[1] = 1'b0;
        end
    endgenerate
endmodule
`resetall
