// detect -- the detection chain as one synthesizable block, the chip's front end:
//
//   D5M pins (fval_i, lval_i, data_i)
//     --> cam_rx --12-bit Bayer stream--> demosaic --{R, G, B}--> colour_disc
//     --{green, blue} marks--> noise_filter --> m_* (filtered marks, 2 bits)
//
// The same cores, parameters and wiring as the bench top tb/detect/tb_detect.v (which has the
// harness's cam_rx in front and tap monitors between the stages); this top exists so that
// `make synth` / `make pnr` measure the chain as one netlist (tb/cores.py entry "detect").
//
// Ports: the camera pins in; colour_disc's settings in (mode_i, green_* / blue_*: runtime,
// rtl/colour_disc.v; the chip drives them from rtl/regmap.v, the bench top ties them to
// models/colour_disc.py's values); the noise filter's stream out (m_valid / m_sof / m_eol /
// m_x / m_y / m_data: bit 1 green, bit 0 blue); err_o, one sticky bit per stage: bit 0
// cam_rx, bit 1 demosaic, bit 2 colour_disc, bit 3 noise_filter (each core's err_o, until rst).
//
// Parameters: WIDTH, HEIGHT (pixels); PATTERN, ALGO (rtl/demosaic.v).
`default_nettype none
module detect #(
    parameter integer WIDTH        = 1280,
    parameter integer HEIGHT       = 1024,
    parameter integer PATTERN      = 1,       // GRBG, the D5M
    parameter integer ALGO         = 1,       // linear (Yu 2011 Table 4.1)
    parameter integer X_W          = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W          = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire           clk,
    input  wire           rst,
    input  wire           fval_i,
    input  wire           lval_i,
    input  wire [11:0]    data_i,
    input  wire           mode_i,
    input  wire [47:0]    green_tol_i,
    input  wire [47:0]    green_tstar_i,
    input  wire           green_skip_b_i,
    input  wire [47:0]    blue_tol_i,
    input  wire [47:0]    blue_tstar_i,
    input  wire           blue_skip_g_i,
    output wire           m_valid,
    output wire           m_sof,
    output wire           m_eol,
    output wire [X_W-1:0] m_x,
    output wire [Y_W-1:0] m_y,
    output wire [1:0]     m_data,
    output wire [3:0]     err_o
);
    // cam_rx -> demosaic
    wire           b_valid, b_sof, b_eol;
    wire [11:0]    b_data;
    // demosaic -> colour_disc
    wire           d_valid, d_sof, d_eol;
    wire [11:0]    d_r, d_g, d_b;
    // colour_disc -> noise_filter
    wire           c_valid, c_sof, c_eol;
    wire [1:0]     c_data;
    // the stages' own pixel coordinates: the next stage counts its own (only the last one's
    // leave the block); not used, so synthesis removes their counters
    /* verilator lint_off UNUSEDSIGNAL */
    wire [X_W-1:0] b_x, d_x, c_x;
    wire [Y_W-1:0] b_y, d_y, c_y;
    /* verilator lint_on UNUSEDSIGNAL */

    cam_rx #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(12)) u_cam_rx (
        .clk(clk), .rst(rst), .fval_i(fval_i), .lval_i(lval_i), .data_i(data_i),
        .m_valid(b_valid), .m_sof(b_sof), .m_eol(b_eol), .m_x(b_x), .m_y(b_y), .m_data(b_data),
        .err_o(err_o[0]));

    demosaic #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .DATA_W(12))
        u_demosaic (
        .clk(clk), .rst(rst), .s_valid(b_valid), .s_sof(b_sof), .s_eol(b_eol), .s_data(b_data),
        .m_valid(d_valid), .m_sof(d_sof), .m_eol(d_eol), .m_x(d_x), .m_y(d_y),
        .m_r(d_r), .m_g(d_g), .m_b(d_b), .err_o(err_o[1]));

    colour_disc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) u_colour_disc (
        .clk(clk), .rst(rst), .s_valid(d_valid), .s_sof(d_sof), .s_eol(d_eol),
        .s_data({d_r, d_g, d_b}), .mode_i(mode_i), .green_tol_i(green_tol_i),
        .green_tstar_i(green_tstar_i), .green_skip_b_i(green_skip_b_i),
        .blue_tol_i(blue_tol_i), .blue_tstar_i(blue_tstar_i), .blue_skip_g_i(blue_skip_g_i),
        .m_valid(c_valid), .m_sof(c_sof), .m_eol(c_eol), .m_x(c_x),
        .m_y(c_y), .m_data(c_data), .err_o(err_o[2]));

    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(2)) u_noise_filter (
        .clk(clk), .rst(rst), .s_valid(c_valid), .s_sof(c_sof), .s_eol(c_eol), .s_data(c_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .err_o(err_o[3]));
endmodule
`resetall
