// tb_monitor_x -- two stream monitors (12-bit data: the DPI / VPI width; 100-bit: a record
// monitor's) whose every input Python drives per clock (tb/selftest/test_monitor_x.py), so
// that X and Z values reach them (Icarus; tests/test_harness_monitor_x.py). Files +mon_a=F
// (12 bits) and +mon_b=F (100 bits); both flush while `fl` is high.
`timescale 1ns/1ps
`default_nettype none
module tb_monitor_x;
    wire         clk /*verilator public_flat_rw*/;
    wire         rst;
    wire [31:0]  cycle /*verilator public_flat_rw*/;
    reg          v  /*verilator public_flat_rw*/ = 1'b0;
    reg          s  /*verilator public_flat_rw*/ = 1'b0;
    reg          e  /*verilator public_flat_rw*/ = 1'b0;
    reg  [15:0]  x  /*verilator public_flat_rw*/ = 16'd0;
    reg  [15:0]  y  /*verilator public_flat_rw*/ = 16'd0;
    reg  [11:0]  d  /*verilator public_flat_rw*/ = 12'd0;
    reg  [99:0]  dw /*verilator public_flat_rw*/ = 100'd0;
    reg          fl /*verilator public_flat_rw*/ = 1'b0;
    clk_gen u_clk (.clk(clk), .rst(rst), .cycle(cycle));
    stream_monitor #(.DATA_W(12), .PLUSARG("mon_a=%s")) u_a (
        .clk(clk), .cycle(cycle), .valid(v), .sof(s), .eol(e), .x(x), .y(y), .data(d),
        .flush(fl), .count());
    stream_monitor #(.DATA_W(100), .PLUSARG("mon_b=%s")) u_b (
        .clk(clk), .cycle(cycle), .valid(v), .sof(s), .eol(e), .x(x), .y(y), .data(dw),
        .flush(fl), .count());
endmodule
`resetall
