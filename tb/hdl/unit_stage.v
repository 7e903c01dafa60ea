// unit_stage -- puts an arithmetic unit (a combinational block or a fixed-latency pipeline) on
// the video harness, so the kit (tb/kit.py run_video) streams a whole table of input vectors
// through it in one run and scores every result and its clock against a model.
//
// Simulation-only harness piece (tests/test_units.py, the bench tops in tb/units/). The top
// decodes s_data into the unit's inputs and hands the unit's result back as `res`; this stage
// delays the stream's valid / sof / eol / x / y by LAT clocks (the unit's latency) and
// registers them with `res`, so the output is the result of the sample taken LAT + 1 clocks
// earlier. For a pipelined unit (LAT > 0) `res_valid` is the unit's own output valid: a
// result strobe that differs from the delayed input valid raises `err` (sticky), which the
// harness's clean-run check turns into a failure.
//
// Parameters: OUT_W result bits, LAT unit latency in clocks (0: combinational).
// Latency: LAT + 1 (models: tb/units/models.py).
`timescale 1ns/1ps
`default_nettype none
module unit_stage #(
    parameter integer OUT_W = 8,
    parameter integer LAT   = 0
) (
    input  wire             clk,
    input  wire             rst,
    input  wire             s_valid,
    input  wire             s_sof,
    input  wire             s_eol,
    input  wire [15:0]      s_x,
    input  wire [15:0]      s_y,
    input  wire [OUT_W-1:0] res,
    input  wire             res_valid,
    output reg              m_valid,
    output reg              m_sof,
    output reg              m_eol,
    output reg  [15:0]      m_x,
    output reg  [15:0]      m_y,
    output reg  [OUT_W-1:0] m_data,
    output reg              err
);
    localparam integer D = (LAT > 0) ? LAT : 1;
    reg  [34:0] line [0:D-1];        // {valid, sof, eol, x, y} per clock of latency
    wire [34:0] now = {s_valid, s_sof, s_eol, s_x, s_y};
    wire [34:0] late = (LAT > 0) ? line[D-1] : now;
    integer i;
    always @(posedge clk) begin
        line[0] <= rst ? 35'd0 : now;
        for (i = 1; i < D; i = i + 1)
            line[i] <= rst ? 35'd0 : line[i - 1];
        m_valid <= rst ? 1'b0 : late[34];
        m_sof   <= late[33];
        m_eol   <= late[32];
        m_x     <= late[31:16];
        m_y     <= late[15:0];
        m_data  <= res;
        if (rst)
            err <= 1'b0;
        else if (LAT > 0 && res_valid != late[34])
            err <= 1'b1;
    end
endmodule
`resetall
