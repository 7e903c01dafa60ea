`timescale 1ns/1ps
`default_nettype none
module tb_null #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 48,
    parameter integer MAX_WORDS = 64 * 48 * 4 + 16,
    parameter integer CAM_RX    = 1
);
    wire        clk, rst, s_valid, s_sof, s_eol;
    wire [31:0] cycle;
    wire [15:0] s_x, s_y;
    wire [11:0] s_data;
    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(36), .CAM_RX(CAM_RX),
                    .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(s_valid), .m_sof(s_sof), .m_eol(s_eol), .m_x(s_x),
        .m_y(s_y), .m_data({s_data, s_data, s_data}), .err_i(1'b0), .done_o());
endmodule
