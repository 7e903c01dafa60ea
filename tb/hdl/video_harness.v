// video_harness -- everything generic about a video bench top (simulation only).
//
// A core's bench top is this harness plus the device under test (or a chain of them) and
// optional tap monitors at stage boundaries:
//
//   clk_gen --clk/rst/cycle--> everything
//   frame_source --camera pins--> cam_rx --+                    (CAM_RX = 1)
//   frame_source --stream pins-------------+--> s_* (to the DUT) (CAM_RX = 0)
//                 py_mode 1: Python drives the camera pins per clock (PY_DRIVE 1)
//                 py_mode 2: Python drives the stream pins per clock (PY_DRIVE 1)
//   u_mon_in  records s_* (what the DUT took), file +mon_in=F
//   u_mon_out records m_* (what the DUT gave), file +mon_out=F
//   done / watchdog: done when out_count reaches expect_n or cycle reaches deadline
//   rst:   clk_gen's reset, and, when py_rst_at (input sample number, from 0, as counted by
//          u_mon_in since time 0) is not 0, a reset of the cores in the middle of the stream:
//          high while in_count == py_rst_at, i.e. from the clock after sample py_rst_at - 1
//          up to and including the clock of sample py_rst_at, which the cores lose. The
//          source (and cam_rx) keep running: the rest of the frame arrives after the reset.
//
// Python (tb/video.py: VideoBench, through the instance, which bench tops name `h`) acts per
// frame: it writes the source file, sets `expect_n` (output count to wait for) and `deadline`
// (clock at which to give up), pulses `start`, and awaits `done`. `err` collects the DUT's
// error flags (`err_i`) and cam_rx's (bit ERR_N); a clean run must end with err == 0.
// Register writes (tops with rtl/regmap.v connect wr_*_o): Python sets py_wr_addr,
// py_wr_data and py_wr_at, the number of the clock on which the regmap takes the write.
//
// With +bare the harness runs one source file by itself and finishes (the no-Python speed
// bound): +bare +frame=F +mon_out=O +expect_n=N [+deadline=C]. With +waves the whole design
// is dumped (Icarus: dump.fst here; Verilator: cocotb's --trace writes dump.vcd).
//
// Parameters
//   WIDTH, HEIGHT  frame size of the cores
//   IN_W           bits per input sample (source and cam_rx), 1..64
//   OUT_W          bits per output sample (output monitor)
//   CAM_RX         1: the source plays camera pins into cam_rx; 0: the source drives s_*
//   DUT_CAM        1 (with CAM_RX 1): the device under test holds its own cam_rx (a chain top
//                  from the camera pins, rtl/security.v): the harness has none, gives the
//                  camera pins out (cam_fval_o, cam_lval_o, cam_data_o) and takes that
//                  cam_rx's stream (dut_rx_*, which the top reads inside the DUT) and error
//                  flag (dut_rx_err_i) in place of its own: u_mon_in records it and err's
//                  bit ERR_N is it. 0: the dut_rx_* inputs are unused (leave them open)
//   MAX_WORDS      source capacity in words (16 header words + pixels)
//   ERR_N          number of DUT error flags on err_i
//   PY_DRIVE       1: py_mode 1 / 2 hand the camera / stream pins to Python's py_* (per-clock
//                  driving, tb/video.py: VideoBench.run_driven); 0 (default): the pins come
//                  from the source alone and py_mode, py_* are unused: then no logic depends
//                  on signals Python writes, whose logic a Verilator model evaluates afresh
//                  at every evaluation
`timescale 1ns/1ps
`default_nettype none
module video_harness #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 48,
    parameter integer IN_W      = 12,
    parameter integer OUT_W     = 36,
    parameter integer CAM_RX    = 1,
    parameter integer MAX_WORDS = 64 * 48 * 4 + 16,
    parameter integer ERR_N     = 1,
    parameter integer DUT_CAM   = 0,
    parameter integer PY_DRIVE  = 0
) (
    output wire             clk,
    output wire             rst,
    output wire [31:0]      cycle,
    // stream into the device under test
    output wire             s_valid,
    output wire             s_sof,
    output wire             s_eol,
    output wire [15:0]      s_x,
    output wire [15:0]      s_y,
    output wire [IN_W-1:0]  s_data,
    // stream out of the device under test
    input  wire             m_valid,
    input  wire             m_sof,
    input  wire             m_eol,
    input  wire [15:0]      m_x,
    input  wire [15:0]      m_y,
    input  wire [OUT_W-1:0] m_data,
    input  wire [ERR_N-1:0] err_i,
    output wire             done_o,     // tap monitors flush on it
    // camera pins, and the DUT's own cam_rx (DUT_CAM = 1; see Parameters)
    output wire             cam_fval_o,
    output wire             cam_lval_o,
    output wire [IN_W-1:0]  cam_data_o,
    input  wire             dut_rx_valid_i,
    input  wire             dut_rx_sof_i,
    input  wire             dut_rx_eol_i,
    input  wire [15:0]      dut_rx_x_i,
    input  wire [15:0]      dut_rx_y_i,
    input  wire [IN_W-1:0]  dut_rx_data_i,
    input  wire             dut_rx_err_i,
    // register write port (to rtl/regmap.v; unconnected in tops without one)
    output reg              wr_we_o,
    output reg  [7:0]       wr_addr_o,
    output reg  [31:0]      wr_data_o
);
    localparam integer X_W = (WIDTH  > 1) ? $clog2(WIDTH)  : 1;
    localparam integer Y_W = (HEIGHT > 1) ? $clog2(HEIGHT) : 1;

    wire clk_w /*verilator public_flat_rd*/;
    wire rst_w /*verilator public_flat_rd*/;
    wire [31:0] cycle_w /*verilator public_flat_rd*/;
    clk_gen u_clk (.clk(clk_w), .rst(rst_w), .cycle(cycle_w));
    wire rst_mid;                      // the mid-stream reset (py_rst_at)
    assign clk = clk_w;
    assign rst = rst_w | rst_mid;
    assign cycle = cycle_w;

    // ---- controls written by Python
    reg            start    /*verilator public_flat_rw*/ = 1'b0;
    reg  [31:0]    expect_n /*verilator public_flat_rw*/ = 32'd0;
    reg  [31:0]    deadline /*verilator public_flat_rw*/ = 32'd0;
    reg  [1:0]     py_mode  /*verilator public_flat_rw*/ = 2'd0;
    reg            py_fval  /*verilator public_flat_rw*/ = 1'b0;
    reg            py_lval  /*verilator public_flat_rw*/ = 1'b0;
    reg            py_valid /*verilator public_flat_rw*/ = 1'b0;
    reg            py_sof   /*verilator public_flat_rw*/ = 1'b0;
    reg            py_eol   /*verilator public_flat_rw*/ = 1'b0;
    reg [IN_W-1:0] py_data  /*verilator public_flat_rw*/ = {IN_W{1'b0}};
    // register writes: wr_*_o carry (py_wr_addr, py_wr_data) for the one clock whose number
    // is py_wr_at (0: none); set by tb/video.py VideoBench.write_reg / schedule_write
    reg [31:0]     py_wr_at   /*verilator public_flat_rw*/ = 32'd0;
    reg [7:0]      py_wr_addr /*verilator public_flat_rw*/ = 8'd0;
    reg [31:0]     py_wr_data /*verilator public_flat_rw*/ = 32'd0;
    reg  [31:0]    py_rst_at    /*verilator public_flat_rw*/ = 32'd0;

    // ---- status read by Python (read only: public_flat_rd, so that Verilator need not
    // re-evaluate their logic at every evaluation as it does for signals VPI may write)
    reg            done        /*verilator public_flat_rd*/ = 1'b0;
    reg            timed_out   /*verilator public_flat_rd*/ = 1'b0;
    wire [31:0]    first_cycle /*verilator public_flat_rd*/;
    wire [31:0]    out_count   /*verilator public_flat_rd*/;
    wire [31:0]    in_count    /*verilator public_flat_rd*/;
    wire           src_busy    /*verilator public_flat_rd*/;
    wire           src_bad     /*verilator public_flat_rd*/;
    wire           rx_err      /*verilator public_flat_rd*/;
    wire [ERR_N:0] err         /*verilator public_flat_rd*/;
    wire           py_drive    /*verilator public_flat_rd*/ = (PY_DRIVE != 0);
    assign err = {rx_err, err_i};
    assign done_o = done;
    assign rst_mid = (py_rst_at != 32'd0) && (in_count == py_rst_at);

    // ---- source
    wire            src_fval, src_lval, src_valid, src_sof, src_eol;
    wire [IN_W-1:0] src_data, src_sdata;
    wire [15:0]     src_x, src_y;
    frame_source #(.DATA_W(IN_W), .MAX_WORDS(MAX_WORDS)) u_src (
        .clk(clk_w), .start(start), .cycle(cycle_w), .fval(src_fval), .lval(src_lval),
        .data(src_data), .s_valid(src_valid), .s_sof(src_sof), .s_eol(src_eol), .s_x(src_x),
        .s_y(src_y), .s_data(src_sdata), .busy(src_busy), .first_cycle(first_cycle),
        .frames_done(), .bad_file(src_bad));

    // ---- camera capture (optional: the harness's cam_rx, the DUT's, or none)
    generate
        if (PY_DRIVE != 0) begin : g_py_cam
            assign cam_fval_o = (py_mode == 2'd1) ? py_fval : src_fval;
            assign cam_lval_o = (py_mode == 2'd1) ? py_lval : src_lval;
            assign cam_data_o = (py_mode == 2'd1) ? py_data : src_data;
        end else begin : g_src_cam
            assign cam_fval_o = src_fval;
            assign cam_lval_o = src_lval;
            assign cam_data_o = src_data;
        end
    endgenerate
    wire            rx_valid, rx_sof, rx_eol;
    wire [15:0]     rx_x, rx_y;
    wire [IN_W-1:0] rx_data;
    generate
        if (DUT_CAM != 0 && CAM_RX == 0) begin : g_bad_cam
            // no such module: a DUT holding cam_rx is fed camera pins (CAM_RX 1)
            video_harness_dut_cam_needs_cam_rx u_param_error ();
        end
        if (CAM_RX != 0 && DUT_CAM == 0) begin : g_cam
            wire [X_W-1:0]  x;
            wire [Y_W-1:0]  y;
            cam_rx #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(IN_W)) u_rx (
                .clk(clk_w), .rst(rst_w), .fval_i(cam_fval_o), .lval_i(cam_lval_o),
                .data_i(cam_data_o), .m_valid(rx_valid), .m_sof(rx_sof), .m_eol(rx_eol),
                .m_x(x), .m_y(y), .m_data(rx_data), .err_o(rx_err));
            assign rx_x = {{(16 - X_W){1'b0}}, x};
            assign rx_y = {{(16 - Y_W){1'b0}}, y};
        end else if (CAM_RX != 0) begin : g_dut_cam
            assign rx_valid = dut_rx_valid_i;
            assign rx_sof   = dut_rx_sof_i;
            assign rx_eol   = dut_rx_eol_i;
            assign rx_x     = dut_rx_x_i;
            assign rx_y     = dut_rx_y_i;
            assign rx_data  = dut_rx_data_i;
            assign rx_err   = dut_rx_err_i;
        end else begin : g_direct
            assign rx_valid = src_valid;
            assign rx_sof   = src_sof;
            assign rx_eol   = src_eol;
            assign rx_x     = src_x;
            assign rx_y     = src_y;
            assign rx_data  = src_sdata;
            assign rx_err   = 1'b0;
        end
    endgenerate

    generate
        if (PY_DRIVE != 0) begin : g_py_stream
            assign s_valid = (py_mode == 2'd2) ? py_valid : rx_valid;
            assign s_sof   = (py_mode == 2'd2) ? py_sof   : rx_sof;
            assign s_eol   = (py_mode == 2'd2) ? py_eol   : rx_eol;
            assign s_x     = (py_mode == 2'd2) ? 16'd0    : rx_x;
            assign s_y     = (py_mode == 2'd2) ? 16'd0    : rx_y;
            assign s_data  = (py_mode == 2'd2) ? py_data  : rx_data;
        end else begin : g_src_stream
            assign s_valid = rx_valid;
            assign s_sof   = rx_sof;
            assign s_eol   = rx_eol;
            assign s_x     = rx_x;
            assign s_y     = rx_y;
            assign s_data  = rx_data;
        end
    endgenerate

    // ---- monitors
    stream_monitor #(.DATA_W(IN_W), .PLUSARG("mon_in=%s")) u_mon_in (
        .clk(clk_w), .cycle(cycle_w), .valid(s_valid), .sof(s_sof), .eol(s_eol),
        .x(s_x), .y(s_y), .data(s_data), .flush(done), .count(in_count));
    stream_monitor #(.DATA_W(OUT_W), .PLUSARG("mon_out=%s")) u_mon_out (
        .clk(clk_w), .cycle(cycle_w), .valid(m_valid), .sof(m_sof), .eol(m_eol),
        .x(m_x), .y(m_y), .data(m_data), .flush(done), .count(out_count));

    // ---- register write port: the write is taken by the regmap on clock py_wr_at
    initial begin
        wr_we_o   = 1'b0;
        wr_addr_o = 8'd0;
        wr_data_o = 32'd0;
    end
    always @(posedge clk_w) begin
        wr_we_o   <= (py_wr_at != 32'd0) && (cycle_w + 32'd1 == py_wr_at);
        wr_addr_o <= py_wr_addr;
        wr_data_o <= py_wr_data;
    end

    // ---- done / watchdog (levels: a new expect_n or deadline from Python re-arms them)
    always @(posedge clk_w) begin
        timed_out <= (deadline != 0) && (cycle_w >= deadline);
        done      <= ((expect_n != 0) && (out_count >= expect_n))
                  || ((deadline != 0) && (cycle_w >= deadline));
    end

    // ---- waves (WAVES=1): Verilator traces through cocotb's --trace into dump.vcd; Icarus
    // dumps here, FST (cocotb runs vvp with -fst when waves are on), into dump.fst
`ifndef VERILATOR
    initial begin
        if ($test$plusargs("waves")) begin
            $dumpfile("dump.fst");
            $dumpvars;
        end
    end
`endif

    // ---- the bare (no Python) mode: the harness starts the source itself, finishes at done
    reg        bare = 1'b0;
    reg [31:0] arg;
    initial begin
        if ($test$plusargs("bare")) begin
            bare = 1'b1;
            if ($value$plusargs("expect_n=%d", arg)) expect_n = arg;
            if ($value$plusargs("deadline=%d", arg)) deadline = arg;
        end
    end
    always @(posedge clk_w) begin
        if (bare) begin
            start <= (cycle_w == 32'd8);                // one pulse, after reset
            if (done && cycle_w > 32'd16) begin
                if (timed_out) $display("video_harness: TIMEOUT after %0d outputs", out_count);
                else $display("video_harness: done, %0d outputs, last clock %0d", out_count,
                              cycle_w);
                $finish;
            end
        end
    end
endmodule
`resetall
