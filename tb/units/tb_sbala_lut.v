// tb_sbala_lut -- bench top of rtl/sbala_lut.v on the video harness: each input sample is one
// vector {nx, ny, m[10:0]}, decoded here; the result goes through tb/hdl/unit_stage.v (latency
// 1). Python side: tests/test_units.py via tb.kit (models: tb/units/models.py).
`timescale 1ns/1ps
`default_nettype none
module tb_sbala_lut #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 64,
    parameter integer MAX_WORDS = 64 * 64 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = 13;
    localparam integer OUT_W = 7;
    wire             clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]      cycle;
    wire [15:0]      s_x, s_y, m_x, m_y;
    wire [IN_W-1:0]  s_data;
    wire [OUT_W-1:0] m_data, res;
    wire             res_valid;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(IN_W), .OUT_W(OUT_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .err_i(err), .done_o());

    assign res_valid = 1'b0;
    sbala_lut dut (.m_i(s_data[10:0]), .nx_i(s_data[12]), .ny_i(s_data[11]), .ang_o(res));

    unit_stage #(.OUT_W(OUT_W), .LAT(0)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(res_valid), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
