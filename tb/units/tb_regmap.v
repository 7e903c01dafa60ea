// tb_regmap -- bench top of rtl/regmap.v on the video harness: each input sample is one
// clock's request {we, frame, wr_addr (8), wr_data (32), rd_addr (8)}, decoded here (the
// write and the frame strobe only with s_valid: an idle clock asks for nothing). The result
// {regs_o word rd_addr, live_o word rd_addr} as they stand after that clock's edge (0 for
// rd_addr >= N_WORDS) goes through tb/hdl/unit_stage.v (LAT 1, latency 2), so every word of
// both banks, every bit, is read back as the vectors sweep rd_addr. Python side:
// tests/test_regmap.py via tb.kit (model: tb/units/models.py RegmapUnit).
`timescale 1ns/1ps
`default_nettype none
module tb_regmap #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 64,
    parameter integer N_WORDS   = 4,
    parameter [N_WORDS*32-1:0] DEFAULTS = 0,
    parameter [N_WORDS*32-1:0] MASKS    = 0,
    parameter integer MAX_WORDS = 64 * 64 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = 50;
    localparam integer OUT_W = 64;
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
        .err_i(err), .done_o(), .wr_we_o(), .wr_addr_o(), .wr_data_o());

    wire [N_WORDS*32-1:0] regs, live;
    regmap #(.ADDR_W(8), .DATA_W(32), .N_WORDS(N_WORDS), .DEFAULTS(DEFAULTS), .MASKS(MASKS)) dut (
        .clk(clk), .rst(rst), .wr_we_i(s_valid & s_data[49]), .wr_addr_i(s_data[47:40]),
        .wr_data_i(s_data[39:8]), .frame_i(s_valid & s_data[48]), .regs_o(regs), .live_o(live));

    reg [7:0] rd_q = 8'd0;       // the sample's read address, registered with the edge
    reg       valid_d = 1'b0;    // the unit's result strobe: the sample's clock, one later
    always @(posedge clk) begin
        rd_q    <= s_data[7:0];
        valid_d <= rst ? 1'b0 : s_valid;
    end
    wire       in_map = rd_q < N_WORDS;
    wire [7:0] rd_a   = in_map ? rd_q : 8'd0;     // never an index outside the banks
    assign res = in_map ? {regs[rd_a*32 +: 32], live[rd_a*32 +: 32]} : 64'd0;

    unit_stage #(.OUT_W(OUT_W), .LAT(1)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(valid_d), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
