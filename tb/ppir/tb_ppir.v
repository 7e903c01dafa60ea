// tb_ppir -- bench top for rtl/ppir.v: HDL clock + the DUT; Python drives the inputs per clock.
// +waves (tb.runner.run(..., waves=True) or WAVES=1) dumps the waves (the latency claim is read
// from them, tb/claims.py); +vectors=<file> is used by the CLI's rtl engine (read by
// tb/ppir/test_ppir.py, not here).
`timescale 1ns/1ps
`default_nettype none
module tb_ppir;
    wire clk /*verilator public_flat_rw*/;
    wire rst /*verilator public_flat_rw*/;
    wire [31:0] cycle /*verilator public_flat_rw*/;
    clk_gen u_clk (.clk(clk), .rst(rst), .cycle(cycle));

    reg         start    /*verilator public_flat_rw*/ = 1'b0;
    reg  [11:0] fol_w    /*verilator public_flat_rw*/ = 12'd0;
    reg  [11:0] fol_l    /*verilator public_flat_rw*/ = 12'd0;
    reg  [11:0] lead_w   /*verilator public_flat_rw*/ = 12'd0;
    reg  [11:0] lead_l   /*verilator public_flat_rw*/ = 12'd0;
    reg  [11:0] gap_d    /*verilator public_flat_rw*/ = 12'd0;
    reg  [11:0] gap_s    /*verilator public_flat_rw*/ = 12'd0;
    reg  [2:0]  n        /*verilator public_flat_rw*/ = 3'd3;
    reg         triangle /*verilator public_flat_rw*/ = 1'b0;
    reg  [7:0]  beta     /*verilator public_flat_rw*/ = 8'd95;
    wire        ratio_valid /*verilator public_flat_rw*/;
    wire [15:0] rv /*verilator public_flat_rw*/;
    wire [15:0] rh /*verilator public_flat_rw*/;
    wire        dist_valid /*verilator public_flat_rw*/;
    wire [15:0] rs /*verilator public_flat_rw*/;
    wire [15:0] rc /*verilator public_flat_rw*/;

    ppir #(.MW(12), .BW(8), .RW(16), .SCALE(100)) dut (
        .clk(clk), .rst(rst),
        .start_i(start), .fol_w_i(fol_w), .fol_l_i(fol_l), .lead_w_i(lead_w),
        .lead_l_i(lead_l), .gap_d_i(gap_d), .gap_s_i(gap_s), .n_i(n),
        .triangle_i(triangle), .beta_i(beta),
        .ratio_valid_o(ratio_valid), .rv_o(rv), .rh_o(rh),
        .dist_valid_o(dist_valid), .rs_o(rs), .rc_o(rc));

    // Icarus: the HDL writes dump.fst (cocotb's runner passes -fst to vvp when waves are on).
    // For Verilator, cocotb's own main already traces the whole design to dump.vcd (--trace); a
    // second writer here would corrupt it. tb.claims.Dump.find reads either.
`ifndef VERILATOR
    initial if ($test$plusargs("waves")) begin
        $dumpfile("dump.fst");
        $dumpvars(0, tb_ppir);
    end
`endif
endmodule
`resetall
