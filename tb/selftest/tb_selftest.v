`timescale 1ns/1ps
`default_nettype none
module tb_selftest;
    wire clk /*verilator public_flat_rw*/;
    wire rst;
    wire [31:0] cycle /*verilator public_flat_rw*/;
    reg  [7:0] a /*verilator public_flat_rw*/ = 8'd0;
    reg  [7:0] q /*verilator public_flat_rw*/;
    wire slow /*verilator public_flat_rw*/;     // toggles every 64 clocks
    assign slow = cycle[6];
    clk_gen u_clk (.clk(clk), .rst(rst), .cycle(cycle));
    always @(posedge clk) q <= a + 8'd1;
endmodule
`resetall
