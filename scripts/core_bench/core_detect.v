// core_detect -- the C++-driven speed bound of the longest chain (scripts/bench_demosaic.py
// --core --chain detect): camera pins -> cam_rx -> demosaic -> colour_disc -> noise_filter,
// as tb/detect/tb_detect.v holds them, with the same ports as core_demosaic.v (m_data: the
// noise filter's marks, zero-extended; err[0]: any core's error flag, err[1]: cam_rx's).
// No harness, no monitors, no taps: driven by scripts/core_bench/core_main.cpp.
`timescale 1ns/1ps
`default_nettype none
module core_detect #(
    parameter integer  WIDTH        = 1280,
    parameter integer  HEIGHT       = 1024,
    parameter integer  PATTERN      = 1,
    parameter integer  ALGO         = 1,
    parameter integer  MODE         = 0,
    parameter [47:0]   GREEN_TOL    = 0,
    parameter [47:0]   GREEN_TSTAR  = 0,
    parameter integer  GREEN_SKIP_B = 0,
    parameter [47:0]   BLUE_TOL     = 0,
    parameter [47:0]   BLUE_TSTAR   = 0,
    parameter integer  BLUE_SKIP_G  = 0,
    parameter integer  DATA_W       = 2
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        fval,
    input  wire        lval,
    input  wire [11:0] data,
    output wire        m_valid,
    output wire        m_sof,
    output wire        m_eol,
    output wire [15:0] m_x,
    output wire [15:0] m_y,
    output wire [35:0] m_data,
    output wire [1:0]  err
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire              rx_valid, rx_sof, rx_eol, d_valid, d_sof, d_eol, c_valid, c_sof, c_eol;
    wire [X_W-1:0]    rx_x, d_x, c_x, x;
    wire [Y_W-1:0]    rx_y, d_y, c_y, y;
    wire [11:0]       rx_data, d_r, d_g, d_b;
    wire [DATA_W-1:0] c_data, n_data;
    wire [2:0]        core_err;
    cam_rx #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(12)) u_rx (
        .clk(clk), .rst(rst), .fval_i(fval), .lval_i(lval), .data_i(data),
        .m_valid(rx_valid), .m_sof(rx_sof), .m_eol(rx_eol), .m_x(rx_x), .m_y(rx_y),
        .m_data(rx_data), .err_o(err[1]));
    demosaic #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .DATA_W(12))
        u_demosaic (
        .clk(clk), .rst(rst), .s_valid(rx_valid), .s_sof(rx_sof), .s_eol(rx_eol),
        .s_data(rx_data), .m_valid(d_valid), .m_sof(d_sof), .m_eol(d_eol), .m_x(d_x),
        .m_y(d_y), .m_r(d_r), .m_g(d_g), .m_b(d_b), .err_o(core_err[0]));
    // the settings are ports of the core (the register map's in the chip); tied here to this
    // top's parameters, as tb/detect/detect_front.v ties them
    colour_disc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12))
        u_colour_disc (
        .clk(clk), .rst(rst), .s_valid(d_valid), .s_sof(d_sof), .s_eol(d_eol),
        .s_data({d_r, d_g, d_b}),
        .mode_i(MODE != 0), .green_tol_i(GREEN_TOL), .green_tstar_i(GREEN_TSTAR),
        .green_skip_b_i(GREEN_SKIP_B != 0), .blue_tol_i(BLUE_TOL), .blue_tstar_i(BLUE_TSTAR),
        .blue_skip_g_i(BLUE_SKIP_G != 0), .m_valid(c_valid), .m_sof(c_sof), .m_eol(c_eol),
        .m_x(c_x), .m_y(c_y), .m_data(c_data), .err_o(core_err[1]));
    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(DATA_W)) u_noise_filter (
        .clk(clk), .rst(rst), .s_valid(c_valid), .s_sof(c_sof), .s_eol(c_eol), .s_data(c_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(x), .m_y(y),
        .m_data(n_data), .err_o(core_err[2]));
    assign err[0] = |core_err;
    assign m_x = {{(16 - X_W){1'b0}}, x};
    assign m_y = {{(16 - Y_W){1'b0}}, y};
    assign m_data = {{(36 - DATA_W){1'b0}}, n_data};
endmodule
`resetall
