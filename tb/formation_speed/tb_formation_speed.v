// tb_formation_speed -- bench top for rtl/formation_speed.v: HDL clock, the DUT and one record
// monitor (+mon_level=FILE: {level} per valid_o); Python drives the inputs per clock
// (tb/formation_speed/test_formation_speed.py) and raises `mon_flush` at the end.
`timescale 1ns/1ps
`default_nettype none
module tb_formation_speed;
    wire clk /*verilator public_flat_rw*/;
    wire rst /*verilator public_flat_rw*/;
    wire [31:0] cycle /*verilator public_flat_rw*/;
    clk_gen u_clk (.clk(clk), .rst(rst), .cycle(cycle));

    reg         start     /*verilator public_flat_rw*/ = 1'b0;
    reg  [17:0] ax        /*verilator public_flat_rw*/ = 18'd0;
    reg  [17:0] ay        /*verilator public_flat_rw*/ = 18'd0;
    reg  [17:0] bx        /*verilator public_flat_rw*/ = 18'd0;
    reg  [17:0] by        /*verilator public_flat_rw*/ = 18'd0;
    reg  [10:0] m         /*verilator public_flat_rw*/ = 11'd5;
    reg         nx        /*verilator public_flat_rw*/ = 1'b0;
    reg         ny        /*verilator public_flat_rw*/ = 1'b0;
    reg  [13:0] ac        /*verilator public_flat_rw*/ = 14'd0;
    reg         mon_flush /*verilator public_flat_rw*/ = 1'b0;
    wire        valid;
    wire [2:0]  level;

    formation_speed dut (
        .clk(clk), .rst(rst), .start_i(start), .ax_i(ax), .ay_i(ay), .bx_i(bx), .by_i(by),
        .m_i(m), .nx_i(nx), .ny_i(ny), .ac_i(ac), .valid_o(valid), .level_o(level));

    /* verilator lint_off UNUSEDSIGNAL */
    wire [31:0] level_count;
    /* verilator lint_on UNUSEDSIGNAL */
    stream_monitor #(.DATA_W(3), .PLUSARG("mon_level=%s")) u_mon_level (
        .clk(clk), .cycle(cycle), .valid(valid), .sof(1'b0), .eol(1'b0),
        .x(16'd0), .y(16'd0), .data(level), .flush(mon_flush), .count(level_count));
endmodule
`resetall
