// tb_sbala_turn -- bench top of the turning tables on the video harness: TABLE 1 holds
// rtl/sbala_turn1.v (vector {h_nx, h_ny, h_m[10:0], bd_nx, bd_ny, bd_m[10:0]}), TABLE 2
// rtl/sbala_turn2.v (vector {bd_nx, bd_ny, bd_m[10:0], ad_nx, ad_ny, ad_m[10:0]}): each input
// sample is one vector, decoded here; the result goes through tb/hdl/unit_stage.v (latency 1).
// Python side: tests/test_units.py via tb.kit (models: tb/units/models.py).
`timescale 1ns/1ps
`default_nettype none
module tb_sbala_turn #(
    parameter integer TABLE     = 1,        // 1: sbala_turn1 (first arc), 2: sbala_turn2
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 64,
    parameter integer MAX_WORDS = 64 * 64 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = 26;
    localparam integer OUT_W = 1;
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
    generate
        if (TABLE == 1) begin : g_turn1
            sbala_turn1 dut (.h_nx_i(s_data[25]), .h_ny_i(s_data[24]), .h_m_i(s_data[23:13]),
                             .bd_nx_i(s_data[12]), .bd_ny_i(s_data[11]), .bd_m_i(s_data[10:0]),
                             .left_o(res));
        end else begin : g_turn2
            sbala_turn2 dut (.bd_nx_i(s_data[25]), .bd_ny_i(s_data[24]), .bd_m_i(s_data[23:13]),
                             .ad_nx_i(s_data[12]), .ad_ny_i(s_data[11]), .ad_m_i(s_data[10:0]),
                             .left_o(res));
        end
    endgenerate

    unit_stage #(.OUT_W(OUT_W), .LAT(0)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(res_valid), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
