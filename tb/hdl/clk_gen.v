// clk_gen -- free-running clock and synchronous reset for every bench (simulation only).
//
// The clock is generated in HDL so that Python is never woken per clock. `cycle` counts
// rising edges from 0; every harness piece (frame source, stream monitor, per-clock Python
// drivers) uses it as the "clock number" of a sample: the value of `cycle` at the rising
// edge on which the sample is taken. Reset is high for RESET_CYCLES edges after time 0.
`timescale 1ns/1ps
`default_nettype none
module clk_gen #(
    parameter integer HALF_PERIOD_PS = 6500,  // 13 ns period: 77 MHz, the D5M pixel clock of Y
    parameter integer RESET_CYCLES   = 4      // rst is high for this many rising edges
) (
    output reg        clk,
    output reg        rst,
    output reg [31:0] cycle
);
    initial begin
        clk = 1'b0;
        rst = 1'b1;
        cycle = 32'd0;
    end
    always #(HALF_PERIOD_PS / 1000.0) clk = ~clk;   // timescale 1ns/1ps
    always @(posedge clk) begin
        cycle <= cycle + 32'd1;
        if (cycle == RESET_CYCLES - 1) rst <= 1'b0;
    end
endmodule
`resetall
