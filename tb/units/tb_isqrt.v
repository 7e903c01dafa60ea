// tb_isqrt -- bench top of rtl/isqrt.v on the video harness: each input sample is one
// vector x (SQ_W bits, also carried as the tag), decoded here; the result goes through tb/hdl/unit_stage.v (latency
// ceil(SQ_W / 2) + 1). Python side: tests/test_units.py via tb.kit (models: tb/units/models.py).
`timescale 1ns/1ps
`default_nettype none
module tb_isqrt #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 64,
    parameter integer SQ_W      = 21,
    parameter integer MAX_WORDS = 64 * 64 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = SQ_W;
    localparam integer OUT_W = (SQ_W + 1) / 2 + SQ_W;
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

    wire [(SQ_W + 1) / 2 - 1:0] root;
    wire [SQ_W-1:0]             tag;
    assign res = {root, tag};
    isqrt #(.IN_W(SQ_W), .TAG_W(SQ_W)) dut (
        .clk(clk), .rst(rst), .in_valid_i(s_valid), .x_i(s_data), .tag_i(s_data),
        .out_valid_o(res_valid), .root_o(root), .tag_o(tag));

    unit_stage #(.OUT_W(OUT_W), .LAT((SQ_W + 1) / 2)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(res_valid), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
