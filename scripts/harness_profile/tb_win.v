`timescale 1ns/1ps
`default_nettype none
module tb_win #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 48,
    parameter integer MAX_WORDS = 64 * 48 * 4 + 16,
    parameter integer CAM_RX    = 1,
    parameter integer K = 3
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire        clk, rst, s_valid, s_sof, s_eol, w_valid, w_sof, w_eol, err;
    wire [31:0] cycle;
    wire [15:0] s_x, s_y;
    wire [11:0] s_data;
    wire [X_W-1:0] xc; wire [Y_W-1:0] yc;
    wire [K*K*12-1:0] w_data;
    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(36), .CAM_RX(CAM_RX),
                    .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(w_valid), .m_sof(w_sof), .m_eol(w_eol), .m_x({{(16 - X_W){1'b0}}, xc}),
        .m_y({{(16 - Y_W){1'b0}}, yc}), .m_data(w_data[35:0]), .err_i(err), .done_o());
    stream_window #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .ROWS(K), .COLS(K), .DATA_W(12), .BORDER(0)) u_win (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .w_valid(w_valid), .w_sof(w_sof), .w_eol(w_eol), .w_x(xc), .w_y(yc), .w_data(w_data), .err_o(err));
endmodule
