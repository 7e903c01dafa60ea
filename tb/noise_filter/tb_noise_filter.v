// tb_noise_filter -- bench top of rtl/noise_filter.v on the video harness: the source feeds
// the marks straight to the filter (CAM_RX 0; 1 routes them through cam_rx). Python side:
// tb/test_video.py via tb.kit.
`timescale 1ns/1ps
`default_nettype none
module tb_noise_filter #(
    parameter integer WIDTH     = 32,
    parameter integer HEIGHT    = 24,
    parameter integer DATA_W    = 2,
    parameter integer SUPPORT   = 0,   // rtl/noise_filter.v SUPPORT (mark support colours)
    parameter integer MAX_WORDS = 32 * 24 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam [DATA_W-1:0] SUP = SUPPORT;   // zero-extended: DATA_W may exceed 32
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire              clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire [DATA_W-1:0] s_data, m_data;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(DATA_W), .OUT_W(DATA_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o());

    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(DATA_W),
                   .SUPPORT(SUP)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .err_o(err));
endmodule
`resetall
