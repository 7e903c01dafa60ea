// tb_colour_disc -- bench top of rtl/colour_disc.v on the video harness: the source feeds
// 36-bit {R, G, B} samples straight to the discriminator (CAM_RX 0). The settings come from
// models/colour_disc.py (ColourDisc.hdl_params) as this top's parameters, tied to the core's
// settings ports (tb/monitor drives them from rtl/regmap.v); the zeros are placeholders. Python
// side: tb/test_video.py via tb.kit.
`timescale 1ns/1ps
`default_nettype none
module tb_colour_disc #(
    parameter integer  WIDTH        = 32,
    parameter integer  HEIGHT       = 24,
    parameter integer  MODE         = 0,
    parameter [47:0]   GREEN_TOL    = 0,
    parameter [47:0]   GREEN_TSTAR  = 0,
    parameter integer  GREEN_SKIP_B = 0,
    parameter [47:0]   BLUE_TOL     = 0,
    parameter [47:0]   BLUE_TSTAR   = 0,
    parameter integer  BLUE_SKIP_G  = 0,
    parameter integer  MAX_WORDS    = 32 * 24 * 4 + 16,
    parameter integer  CAM_RX       = 0
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire           clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]    cycle;
    wire [15:0]    s_x, s_y;
    wire [35:0]    s_data;
    wire [1:0]     m_data;
    wire [X_W-1:0] m_x;
    wire [Y_W-1:0] m_y;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(36), .OUT_W(2), .CAM_RX(CAM_RX),
                    .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o());

    colour_disc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .mode_i(MODE != 0), .green_tol_i(GREEN_TOL), .green_tstar_i(GREEN_TSTAR),
        .green_skip_b_i(GREEN_SKIP_B != 0), .blue_tol_i(BLUE_TOL), .blue_tstar_i(BLUE_TSTAR),
        .blue_skip_g_i(BLUE_SKIP_G != 0),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .err_o(err));
endmodule
`resetall
