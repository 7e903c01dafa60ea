// detect_front -- the detection front shared by the bench tops that hold it (tb_detect,
// tb_track): demosaic -> colour_disc -> noise_filter, with tap monitors after demosaic
// ({R, G, B}, +tap_demosaic) and after colour_disc ({green, blue}, +tap_colour_disc). The
// colour_disc settings are the top's parameters (from models/colour_disc.py), tied to the
// core's settings ports. err_o: bit 0 demosaic, 1 colour_disc, 2 noise_filter.
`timescale 1ns/1ps
`default_nettype none
module detect_front #(
    parameter integer  WIDTH        = 64,
    parameter integer  HEIGHT       = 48,
    parameter integer  PATTERN      = 1,
    parameter integer  ALGO         = 1,
    parameter integer  MODE         = 0,
    parameter [47:0]   GREEN_TOL    = 0,
    parameter [47:0]   GREEN_TSTAR  = 0,
    parameter integer  GREEN_SKIP_B = 0,
    parameter [47:0]   BLUE_TOL     = 0,
    parameter [47:0]   BLUE_TSTAR   = 0,
    parameter integer  BLUE_SKIP_G  = 0,
    parameter integer  DATA_W       = 2,     // noise filter: mark bits (green, blue)
    parameter integer  X_W          = $clog2(WIDTH),
    parameter integer  Y_W          = $clog2(HEIGHT)
) (
    input  wire              clk,
    input  wire              rst,
    input  wire [31:0]       cycle,
    input  wire              done,           // the tap monitors flush on it
    input  wire              s_valid,
    input  wire              s_sof,
    input  wire              s_eol,
    input  wire [11:0]       s_data,
    output wire              m_valid,
    output wire              m_sof,
    output wire              m_eol,
    output wire [X_W-1:0]    m_x,
    output wire [Y_W-1:0]    m_y,
    output wire [DATA_W-1:0] m_data,
    output wire [2:0]        err_o
);
    // demosaic -> colour_disc
    wire              d_valid, d_sof, d_eol;
    wire [X_W-1:0]    d_x;
    wire [Y_W-1:0]    d_y;
    wire [11:0]       d_r, d_g, d_b;
    // colour_disc -> noise_filter
    wire              c_valid, c_sof, c_eol;
    wire [X_W-1:0]    c_x;
    wire [Y_W-1:0]    c_y;
    wire [DATA_W-1:0] c_data;

    demosaic #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .DATA_W(12))
        u_demosaic (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .m_valid(d_valid), .m_sof(d_sof), .m_eol(d_eol), .m_x(d_x), .m_y(d_y),
        .m_r(d_r), .m_g(d_g), .m_b(d_b), .err_o(err_o[0]));
    stream_monitor #(.DATA_W(36), .PLUSARG("tap_demosaic=%s")) u_tap_demosaic (
        .clk(clk), .cycle(cycle), .valid(d_valid), .sof(d_sof), .eol(d_eol),
        .x({{(16 - X_W){1'b0}}, d_x}), .y({{(16 - Y_W){1'b0}}, d_y}), .data({d_r, d_g, d_b}),
        .flush(done), .count());

    colour_disc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12))
        u_colour_disc (
        .clk(clk), .rst(rst), .s_valid(d_valid), .s_sof(d_sof), .s_eol(d_eol),
        .s_data({d_r, d_g, d_b}),
        .mode_i(MODE != 0), .green_tol_i(GREEN_TOL), .green_tstar_i(GREEN_TSTAR),
        .green_skip_b_i(GREEN_SKIP_B != 0), .blue_tol_i(BLUE_TOL), .blue_tstar_i(BLUE_TSTAR),
        .blue_skip_g_i(BLUE_SKIP_G != 0), .m_valid(c_valid), .m_sof(c_sof), .m_eol(c_eol),
        .m_x(c_x), .m_y(c_y), .m_data(c_data), .err_o(err_o[1]));
    stream_monitor #(.DATA_W(DATA_W), .PLUSARG("tap_colour_disc=%s")) u_tap_colour_disc (
        .clk(clk), .cycle(cycle), .valid(c_valid), .sof(c_sof), .eol(c_eol),
        .x({{(16 - X_W){1'b0}}, c_x}), .y({{(16 - Y_W){1'b0}}, c_y}), .data(c_data),
        .flush(done), .count());

    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(DATA_W)) u_noise_filter (
        .clk(clk), .rst(rst), .s_valid(c_valid), .s_sof(c_sof), .s_eol(c_eol), .s_data(c_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .err_o(err_o[2]));
endmodule
`resetall
