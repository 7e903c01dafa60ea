// stream_monitor -- records every valid sample of a ubibot video stream to a text file.
//
// Simulation-only harness piece shared by every video bench. One line per sample, fixed width,
// written with $fwrite and read back in bulk by tb/capture.py (numpy):
//
//     CCCCCCCC F YYYY XXXX DDD...D\n
//     clock    flags (bit 0 sof, bit 1 eol)  row  column  data (DW bits, hex)
//
// The clock is clk_gen's `cycle` at the edge on which the sample is taken. The file is named by
// the plusarg given in PLUSARG (e.g. +mon_out=out.txt); without it the monitor only counts.
// `flush` (any clock it is high) flushes the file so Python can read it.
`timescale 1ns/1ps
module stream_monitor #(
    parameter integer DW      = 36,           // data bits per sample
    parameter         PLUSARG = "mon_out=%s"  // plusarg that names the output file
) (
    input  wire          clk,
    input  wire [31:0]   cycle,
    input  wire          valid,
    input  wire          sof,
    input  wire          eol,
    input  wire [15:0]   x,
    input  wire [15:0]   y,
    input  wire [DW-1:0] data,
    input  wire          flush,
    output reg  [31:0]   count
);
    localparam integer DP = 8 * ((DW + 7) / 8);     // data padded to whole bytes
    wire [DP-1:0] data_p = data;                    // zero-extended
    integer fd;
    reg [8*512-1:0] fname;
    initial begin
        count = 32'd0;
        fd = 0;
        if ($value$plusargs(PLUSARG, fname)) begin
            fd = $fopen(fname, "w");
            if (fd == 0) $display("stream_monitor: cannot open %0s", fname);
        end
    end
    always @(posedge clk) begin
        if (valid) begin
            count <= count + 32'd1;
            if (fd != 0) $fwrite(fd, "%h\n", {cycle, 6'd0, eol, sof, y, x, data_p});
        end
        if (flush && fd != 0) $fflush(fd);
    end
endmodule
