// tb_pixel_fifo -- bench top of rtl/pixel_fifo.v on the video harness: each input sample is one
// clock's request {push, pop, data (DATA_W)}, decoded here (push = s_valid & bit DATA_W + 1,
// pop = s_valid & bit DATA_W; an idle clock of the stream asks for nothing). The result
// {err_o, rd_data_o} as it stands after that clock's edge goes through tb/hdl/unit_stage.v
// (LAT 1, latency 2), so rd_data_o is scored on every sample, between pops as well (the
// header's "until the next pop"). rd_data_o has no reset value: the result shows 0 until
// the first pop request (the vectors' first pop finds a sample). Python side:
// tests/test_pixel_fifo.py via tb.kit (model: tb/units/models.py PixelFifoUnit).
`timescale 1ns/1ps
`default_nettype none
module tb_pixel_fifo #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 64,
    parameter integer DATA_W    = 36,
    parameter integer DEPTH_W   = 8,
    parameter integer MAX_WORDS = 64 * 64 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = DATA_W + 2;
    localparam integer OUT_W = DATA_W + 1;
    wire             clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]      cycle;
    wire [15:0]      s_x, s_y, m_x, m_y;
    wire [IN_W-1:0]  s_data;
    wire [OUT_W-1:0] m_data, res;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(IN_W), .OUT_W(OUT_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .err_i(err), .done_o());

    wire              push_req = s_valid & s_data[DATA_W + 1];
    wire              pop_req  = s_valid & s_data[DATA_W];
    wire [DATA_W-1:0] rd_data;
    wire              fifo_err;
    pixel_fifo #(.DATA_W(DATA_W), .DEPTH_W(DEPTH_W)) dut (
        .clk(clk), .rst(rst), .s_valid(push_req), .s_data(s_data[DATA_W-1:0]), .rd_i(pop_req),
        .rd_data_o(rd_data), .err_o(fifo_err));

    reg primed = 1'b0;           // a pop was asked for: rd_data_o holds a sample
    reg valid_d = 1'b0;          // the unit's result strobe: the sample's clock, one later
    always @(posedge clk) begin
        primed  <= rst ? 1'b0 : (primed | pop_req);
        valid_d <= rst ? 1'b0 : s_valid;
    end
    assign res = {fifo_err, primed ? rd_data : {DATA_W{1'b0}}};

    unit_stage #(.OUT_W(OUT_W), .LAT(1)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(valid_d), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
