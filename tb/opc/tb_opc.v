// tb_opc -- bench top of rtl/opc.v on the video harness: the source feeds 36-bit {R, G, B}
// samples straight to the core (CAM_RX 0: the demosaicker's output stream); the harness
// records the per-pixel motion marks, a second stream_monitor the per-frame count of moving
// slots (plusarg +count_out=FILE; one record per frame, the count in its data). The runtime
// settings K and the six band bounds come from rtl/regmap.v's active bank (opc_k 0x18,
// opc_lo_r .. opc_hi_b 0x19..0x1E, models/regmap.py), written through the harness's write
// port (tb.kit run_video(reg_writes=...)); the bank loads at the first pixel entering the
// core (s_valid & s_sof).
// Python side: tb/test_video.py via tb.kit; the count records are scored by tests/test_opc.py.
`timescale 1ns/1ps
`default_nettype none
module tb_opc #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 8,
    parameter integer SLOT_W    = 32,
    parameter integer REG_WORDS = 68,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter integer MAX_WORDS = 64 * 8 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer X_W     = $clog2(WIDTH);
    localparam integer Y_W     = $clog2(HEIGHT);
    localparam integer COUNT_W = $clog2((WIDTH / SLOT_W) * HEIGHT + 1);
    wire               clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, m_data, err;
    wire               done, count_valid;
    wire               wr_we;
    wire [7:0]         wr_addr;
    wire [31:0]        wr_data;
    wire [REG_WORDS*32-1:0] regs;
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
        .wr_we_o(wr_we), .wr_addr_o(wr_addr), .wr_data_o(wr_data));

    regmap #(.ADDR_W(8), .DATA_W(32), .N_WORDS(REG_WORDS), .DEFAULTS(REG_DEFAULTS),
             .MASKS(REG_MASKS)) u_regmap (
        .clk(clk), .rst(rst), .wr_we_i(wr_we), .wr_addr_i(wr_addr), .wr_data_i(wr_data),
        .frame_i(s_valid & s_sof), .regs_o(regs), .live_o());

    // register fields (addresses: models/regmap.py TABLE, docs/registers.md)
    opc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .SLOT_W(SLOT_W)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .k_i(regs[8'h18*32 +: 5]), .lo_r_i(regs[8'h19*32 +: 12]), .hi_r_i(regs[8'h1A*32 +: 12]),
        .lo_g_i(regs[8'h1B*32 +: 12]), .hi_g_i(regs[8'h1C*32 +: 12]),
        .lo_b_i(regs[8'h1D*32 +: 12]), .hi_b_i(regs[8'h1E*32 +: 12]), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .count_valid_o(count_valid), .count_o(count), .err_o(err));

    stream_monitor #(.DATA_W(COUNT_W), .PLUSARG("count_out=%s")) u_count (
        .clk(clk), .cycle(cycle), .valid(count_valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data(count), .flush(done), .count());
endmodule
`resetall
