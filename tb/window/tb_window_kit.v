// tb_window_kit -- rtl/stream_window.v alone on the kit's video harness: the source plays
// 1-bit samples straight to the window (CAM_RX 0) and the harness's output monitor records
// every element of every window (w_data, 25 bits) with w_valid / w_sof / w_eol / w_x / w_y,
// on the clock the consuming register would take them, and err_o. One configuration, the
// erosion's (5 x 5, constant border 1, 1-bit data), so that make mutate's stream_window
// target (mutated at the erosion's parameters) sees the corners the erosion's diamond does
// not read. Python side: tests/test_window.py via tb.kit (model: models.window_stage.Window).
`timescale 1ns/1ps
`default_nettype none
module tb_window_kit #(
    parameter integer WIDTH     = 16,
    parameter integer HEIGHT    = 12,
    parameter integer MAX_WORDS = 16 * 12 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    localparam integer NE  = 25;
    wire           clk, rst, s_valid, s_sof, s_eol, s_data, w_valid, w_sof, w_eol, err;
    wire [31:0]    cycle;
    wire [15:0]    s_x, s_y;
    wire [X_W-1:0] w_x;
    wire [Y_W-1:0] w_y;
    wire [NE-1:0]  w_data;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(1), .OUT_W(NE),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(w_valid), .m_sof(w_sof), .m_eol(w_eol), .m_x({{(16 - X_W){1'b0}}, w_x}),
        .m_y({{(16 - Y_W){1'b0}}, w_y}), .m_data(w_data), .err_i(err), .done_o());

    stream_window #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .ROWS(5), .COLS(5), .DATA_W(1),
                    .BORDER(1), .BORDER_VALUE(1'b1), .X_W(X_W), .Y_W(Y_W)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_data(s_data), .w_valid(w_valid), .w_sof(w_sof), .w_eol(w_eol), .w_x(w_x),
        .w_y(w_y), .w_data(w_data), .err_o(err));
endmodule
`resetall
