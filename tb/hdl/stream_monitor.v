// stream_monitor -- records every valid sample of a ubibot video stream to a binary file.
//
// Simulation-only harness piece shared by every video bench. One fixed-size record per sample,
// written with one $fwrite "%u" (raw binary, the same bytes on Icarus and Verilator: the
// record's bits least significant byte first, padded to whole 32-bit words) and read back in
// bulk by tb/capture.py (a numpy view, no parsing):
//
//     bits  RB-1 .. RB-32   clock (clk_gen's `cycle` at the edge the sample is taken)
//           next 8          flags: bit 0 sof, bit 1 eol, bit 2 some bit was X or Z,
//                           bit 3 stray: sof or eol high while valid is low (see below)
//           next 16, 16     row, column
//           DP low bits     data (DATA_W bits, zero-extended to DP = RB - 72)
//     RB = 32 * ceil((72 + DATA_W) / 32)
//
// "%u" writes X and Z bits as 0, so the monitor flags them itself (flags bit 2) and the reader
// refuses such a record. The file is named by the plusarg given in PLUSARG (e.g.
// +mon_out=out.bin); without it the monitor only counts. `flush` (any clock it is high)
// flushes the file so Python can read it.
//
// The rule "no sof / eol without valid": sof and eol qualify a valid sample, so a clock where
// either is high while valid is low (after the first edge, when every register has been
// clocked at least once) is a protocol error. The monitor writes it as a record of its own
// with flag bit 3 (not counted in `count`), and tb/capture.py refuses the file naming that
// clock, so every bench, on every stream it monitors, fails on it.
//
// The same monitor records per-frame results (tb/records.py): valid = the result strobe, data =
// the result fields concatenated (any width), x = y = sof = eol = 0.
//
// Built for the project's Verilator main loop (UBIBOT_VERILATOR_MAIN, tb/runner.py), a monitor
// of at most 64 data bits hands its records through DPI-C to a memory buffer of the main loop
// (tb/hdl/verilator_main.cpp: ubibot_mon_*), which writes them to the same file, the same
// bytes, in large writes (and at every clock `flush` is high): no formatted $fwrite per sample.
// Wider monitors (per-frame results, a record now and then) keep $fwrite.
//
// Built for Icarus by tb/runner.py (UBIBOT_ICARUS_VPI), every monitor hands its records to
// the project's VPI module (tb/hdl/icarus_vpi.c, loaded by vvp -m: $ubibot_mon_*), which
// buffers them and writes the same bytes to the same file in large writes (and at every
// clock `flush` is high); X and Z are found there from the value's bval. Without the define
// (a bare iverilog build) the monitor writes with $fwrite.
`timescale 1ns/1ps
`default_nettype none
module stream_monitor #(
    parameter integer DATA_W  = 36,           // data bits per sample
    parameter         PLUSARG = "mon_out=%s"  // plusarg that names the output file
) (
    input  wire          clk,
    input  wire [31:0]   cycle,
    input  wire          valid,
    input  wire          sof,
    input  wire          eol,
    input  wire [15:0]   x,
    input  wire [15:0]   y,
    input  wire [DATA_W-1:0] data,
    input  wire          flush,
    output reg  [31:0]   count
);
    localparam integer RB = 32 * ((72 + DATA_W + 31) / 32);   // record bits
    localparam integer DP = RB - 72;                       // data field bits
    // Both fields are functions evaluated in the statements that write a record, not
    // continuous wires: under Icarus a wire on {data, x, y, ...} re-evaluates its concatenation
    // and reduction at every change of every input bit, which cost ~15 % of a chain's run.
    function [DP-1:0] data_p;                              // zero-extended
        input [DATA_W-1:0] d;
        data_p = d;
    endfunction
    function has_x;                                        // an X or Z in the record (Icarus)
        input [DATA_W+33:0] v;
`ifdef VERILATOR
        has_x = 1'b0;                                      // two-state: no X or Z
`else
        has_x = ((^v) === 1'bx);
`endif
    endfunction
    integer fd;
    integer mon;                                           // DPI-C / VPI sink id, or -1
    reg [8*512-1:0] fname;
`ifdef UBIBOT_VERILATOR_MAIN
    localparam integer VIA_DPI = (DATA_W <= 64) ? 1 : 0;
    import "DPI-C" function int ubibot_mon_open(input string path, input int rec_bytes);
    import "DPI-C" function void ubibot_mon_put(input int id, input int clock, input int flags,
                                                input int yx, input longint data);
    import "DPI-C" function void ubibot_mon_flush(input int id);
    wire [63:0] data_64 = data;                            // used when DATA_W <= 64
`endif
    initial begin
        count = 32'd0;
        fd = 0;
        mon = -1;
        if ($value$plusargs(PLUSARG, fname)) begin
`ifdef UBIBOT_ICARUS_VPI
            $ubibot_mon_open(mon, fname, RB / 8);
            if (mon < 0) $display("stream_monitor: cannot open %0s", fname);
`else
`ifdef UBIBOT_VERILATOR_MAIN
            if (VIA_DPI != 0) mon = ubibot_mon_open($sformatf("%0s", fname), RB / 8);
            else
`endif
            fd = $fopen(fname, "wb");
            if (fd == 0 && mon < 0) $display("stream_monitor: cannot open %0s", fname);
`endif
        end
    end
    // Icarus: the clocks with nothing to record (a record monitor's almost every clock,
    // blanking) test one net, which changes only when valid, sof, eol or flush does, instead
    // of loading each of them (and `cycle`) at every edge. An X or Z on valid skips the clock
    // (as `if (valid)` does); an X or Z on sof / eol with valid high is recorded and flagged.
    wire act = valid | sof | eol | flush;
    always @(posedge clk) if (act) begin
        // no continuous wire on `cycle` (it changes every clock: Icarus would evaluate it at
        // every edge of every monitor); the test runs only when sof or eol is up
        if (!valid && (sof || eol)) if (cycle != 32'd0) begin
`ifdef UBIBOT_ICARUS_VPI
            if (mon >= 0) $ubibot_mon_put(mon, 1'b1, cycle, sof, eol, y, x, data);
`endif
`ifdef UBIBOT_VERILATOR_MAIN
            if (mon >= 0) ubibot_mon_put(mon, cycle,
                                         {28'd0, 1'b1, has_x({data, x, y, sof, eol}), eol, sof},
                                         {y, x}, data_64);
`endif
            if (fd != 0) $fwrite(fd, "%u", {cycle, 4'd0, 1'b1, has_x({data, x, y, sof, eol}),
                                        eol, sof, y, x, data_p(data)});
        end
        if (valid) begin
            count <= count + 32'd1;
`ifdef UBIBOT_ICARUS_VPI
            if (mon >= 0) $ubibot_mon_put(mon, 1'b0, cycle, sof, eol, y, x, data);
`endif
`ifdef UBIBOT_VERILATOR_MAIN
            if (mon >= 0) ubibot_mon_put(mon, cycle,
                                         {29'd0, has_x({data, x, y, sof, eol}), eol, sof},
                                         {y, x}, data_64);
`endif
            if (fd != 0) $fwrite(fd, "%u", {cycle, 5'd0, has_x({data, x, y, sof, eol}),
                                        eol, sof, y, x, data_p(data)});
        end
        if (flush) begin
`ifdef UBIBOT_ICARUS_VPI
            if (mon >= 0) $ubibot_mon_flush(mon);
`endif
`ifdef UBIBOT_VERILATOR_MAIN
            if (mon >= 0) ubibot_mon_flush(mon);
`endif
            if (fd != 0) $fflush(fd);
        end
    end
endmodule
`resetall
