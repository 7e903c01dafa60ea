// tb_opc -- bench top of rtl/opc.v on the video harness: the source feeds 36-bit {R, G, B}
// samples straight to the core (CAM_RX 0: the demosaicker's output stream); the harness
// records the per-pixel motion marks, a second stream_monitor the per-frame count of moving
// slots (plusarg +count_out=FILE; one record per frame, the count in its data). The runtime
// setting K (k_i, from the register map on the chip) is bits 4..0 of the harness's settings
// word cfg_o (tb.kit prepare(cfg=...): a value, and another one from a given frame on).
// Python side: tb/test_video.py via tb.kit; the count records are scored by tests/test_opc.py.
`timescale 1ns/1ps
`default_nettype none
module tb_opc #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 8,
    parameter integer SLOT_W    = 32,
    parameter integer LO_R      = 2048,
    parameter integer HI_R      = 4095,
    parameter integer LO_G      = 2048,
    parameter integer HI_G      = 4095,
    parameter integer LO_B      = 2048,
    parameter integer HI_B      = 4095,
    parameter integer MAX_WORDS = 64 * 8 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer X_W     = $clog2(WIDTH);
    localparam integer Y_W     = $clog2(HEIGHT);
    localparam integer COUNT_W = $clog2((WIDTH / SLOT_W) * HEIGHT + 1);
    wire               clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, m_data, err;
    wire               done, count_valid;
    wire [31:0]        cfg;
    wire [31:0]        cycle;
    wire [15:0]        s_x, s_y;
    wire [35:0]        s_data;
    wire [X_W-1:0]     m_x;
    wire [Y_W-1:0]     m_y;
    wire [COUNT_W-1:0] count;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(36), .OUT_W(1),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o(done),
        .cfg_o(cfg));

    opc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .SLOT_W(SLOT_W), .LO_R(LO_R), .HI_R(HI_R),
          .LO_G(LO_G), .HI_G(HI_G), .LO_B(LO_B), .HI_B(HI_B)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .k_i(cfg[4:0]), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .count_valid_o(count_valid), .count_o(count), .err_o(err));

    stream_monitor #(.DATA_W(COUNT_W), .PLUSARG("count_out=%s")) u_count (
        .clk(clk), .cycle(cycle), .valid(count_valid), .sof(1'b1), .eol(1'b1), .x(16'd0),
        .y(16'd0), .data(count), .flush(done), .count());
endmodule
`resetall
