// rc5_tx -- RC-5 infrared transmitter for the Eyebots' SP-URC-81 codes (algorithms §11,
// Yu 2011 3.5, appendices A and B).
//
// Purpose
//   Turns a command index (stop, straight, arc left, arc right, the five speeds, start) into
//   the RC-5 frame of its SP-URC-81 button, Manchester coded and modulated by the carrier, on
//   ir_o (to the IR LED driver); bb_o is the same frame unmodulated (the baseband line).
//
// Frame (14 bits, MSB first)
//   word = {1'b1 start, 1'b1 field, toggle, ADDRESS[4:0], CODES[6*cmd +: 6]}
//   Manchester: bit b is sent as two half bits {~b, b}: a 1 is space then mark, a 0 mark then
//   space. Half bit h (0..27) is level  bb = word[13 - h/2] ^ ~h[0]  for HALF_BIT_CLKS clocks.
//   ir = bb & (carrier phase < MARK_CLKS); the carrier phase counts 0..CARRIER_CLKS-1 from the
//   frame's start. Between frames bb = ir = 0.
//   toggle flips for every new command (a new key press) and stays for a repeat (a held key);
//   after reset the first command is sent with toggle 0 (the codes of Yu 2011 Table A.1).
//
// Schedule
//   send_i high on a clock with cmd_i < N_CMDS makes cmd_i pending (a later one replaces it
//   until it is sent); cmd_i >= N_CMDS is ignored and sets the sticky err_o. A frame starts on
//   a clock that is ready (REPEAT_CLKS or more clocks after the previous start, or any clock
//   after reset) and has a pending command (toggle flipped), or hold_i high and a command sent
//   before (the previous word again). So frames start at least REPEAT_CLKS apart: the repeat
//   interval of a held key and the spacing of new commands.
//
// Parameters (clocks of clk; models/rc5.py Timing.physical derives them)
//   CARRIER_CLKS   clocks per carrier period (>= 2); 2139 = 77 MHz / 36 kHz
//   MARK_CLKS      clocks the carrier is high per period (1..CARRIER_CLKS); 713 = a third
//   HALF_BIT_CLKS  clocks per half bit (>= 2); 68453 = 889 us at 77 MHz
//   REPEAT_CLKS    clocks from a frame's start to the next one's at the earliest
//                  (> 28 * HALF_BIT_CLKS); 8760906 = 113.778 ms at 77 MHz
//   N_CMDS, CMD_W  number of commands, bits of cmd_i
//   ADDRESS        RC-5 system address (0: TV)
//   CODES          6-bit RC-5 command of command i in bits [6i+5:6i]; the default is the
//                  table of models/rc5.py (codes_literal(); tests/test_rc5.py checks it)
//
// Ports
//   clk, rst       clock, synchronous active-high reset
//   send_i, cmd_i  a new command (one clock)
//   hold_i         repeat the last word every REPEAT_CLKS while high
//   ir_o           modulated output (registered)
//   bb_o           baseband Manchester line (registered)
//   frame_o        one-clock pulse written by the edge that starts a frame; word_o its word
//   busy_o         a frame is being sent
//   err_o          sticky: a command index >= N_CMDS was given
//
// Latency
//   send_i sampled by edge e: pending from e + 1; the frame starts on the first ready edge
//   S >= e + 1 (S = e + 1 when idle and ready). frame_o/word_o are written by edge S; bb_o and
//   ir_o hold the frame's value at offset k (clocks from the start) after edge S + 1 + k, so
//   the first visible edge (the start bit's mark) is written by S + 1 + HALF_BIT_CLKS.
//   Frame length 28 * HALF_BIT_CLKS clocks.
`resetall
`timescale 1ns/1ps
`default_nettype none
module rc5_tx #(
    parameter integer CARRIER_CLKS  = 2139,      // clocks per carrier period
    parameter integer MARK_CLKS     = 713,       // carrier high clocks per period
    parameter integer HALF_BIT_CLKS = 68453,     // clocks per half bit
    parameter integer REPEAT_CLKS   = 8760906,   // minimum clocks from frame start to start
    parameter integer N_CMDS        = 10,        // commands in CODES
    parameter integer CMD_W         = 4,         // bits of cmd_i
    parameter [4:0]   ADDRESS       = 5'd0,      // RC-5 system address
    parameter [6*N_CMDS-1:0] CODES  = 60'hC851030815154B6  // models/rc5.py codes_literal()
) (
    input  wire             clk,
    input  wire             rst,
    input  wire             send_i,
    input  wire [CMD_W-1:0] cmd_i,
    input  wire             hold_i,
    output reg              ir_o,
    output reg              bb_o,
    output reg              frame_o,
    output reg  [13:0]      word_o,
    output wire             busy_o,
    output reg              err_o
);
    localparam integer CAR_W = $clog2(CARRIER_CLKS);
    localparam integer HB_W  = $clog2(HALF_BIT_CLKS);
    localparam integer GAP_W = $clog2(REPEAT_CLKS);

    generate
        if (CARRIER_CLKS < 2 || MARK_CLKS < 1 || MARK_CLKS > CARRIER_CLKS)
        begin : g_bad_carrier
            rc5_tx_carrier_needs_2_clocks_and_1_to_CARRIER_CLKS_high u_bad ();
        end
        if (HALF_BIT_CLKS < 2) begin : g_bad_half_bit
            rc5_tx_half_bit_needs_2_clocks u_bad ();
        end
        if (REPEAT_CLKS <= 28 * HALF_BIT_CLKS) begin : g_bad_repeat
            rc5_tx_repeat_must_exceed_frame u_bad ();
        end
        if (N_CMDS < 1 || N_CMDS > (1 << CMD_W)) begin : g_bad_cmds
            rc5_tx_cmd_w_too_narrow u_bad ();
        end
    endgenerate

    reg [GAP_W-1:0] gap_q;       // clocks since the last start, saturating at REPEAT_CLKS - 1
    reg             pend_q;      // a new command waits
    reg [CMD_W-1:0] pcmd_q;      // its index
    reg             have_q;      // a word has been sent (hold may repeat it)
    reg [13:0]      word_q;      // the word being (or last) sent
    reg             send_q;      // sending a frame
    reg [4:0]       half_q;      // half bit 0..27
    reg [HB_W-1:0]  hb_q;        // clock in the half bit
    reg [CAR_W-1:0] car_q;       // carrier phase

    wire ready = (gap_q == REPEAT_CLKS[GAP_W-1:0] - 1'b1);
    wire start = ready && (pend_q || (hold_i && have_q));
    wire [5:0]  pcode    = CODES[6*pcmd_q +: 6];
    wire [13:0] new_word = pend_q ? {2'b11, ~word_q[11], ADDRESS, pcode} : word_q;
    wire [3:0]  bit_idx = 4'd13 - half_q[4:1];              // bit 13 first
    wire        bb_w = send_q & (word_q[bit_idx] ^ ~half_q[0]);
    wire        ir_w = bb_w & ({1'b0, car_q} < MARK_CLKS[CAR_W:0]);
    wire        cmd_ok = ({1'b0, cmd_i} < N_CMDS[CMD_W:0]);

    assign busy_o = send_q;

    always @(posedge clk) begin
        if (rst) begin
            gap_q   <= REPEAT_CLKS[GAP_W-1:0] - 1'b1;
            pend_q  <= 1'b0;
            pcmd_q  <= {CMD_W{1'b0}};
            have_q  <= 1'b0;
            word_q  <= 14'h3800;              // toggle 1: the first command goes out with 0
            send_q  <= 1'b0;
            half_q  <= 5'd0;
            hb_q    <= {HB_W{1'b0}};
            car_q   <= {CAR_W{1'b0}};
            ir_o    <= 1'b0;
            bb_o    <= 1'b0;
            frame_o <= 1'b0;
            word_o  <= 14'd0;
            err_o   <= 1'b0;
        end else begin
            ir_o    <= ir_w;
            bb_o    <= bb_w;
            frame_o <= start;
            if (start) begin
                gap_q  <= {GAP_W{1'b0}};
                word_q <= new_word;
                word_o <= new_word;
                pend_q <= 1'b0;
                have_q <= 1'b1;
                send_q <= 1'b1;
                half_q <= 5'd0;
                hb_q   <= {HB_W{1'b0}};
                car_q  <= {CAR_W{1'b0}};
            end else begin
                if (!ready) gap_q <= gap_q + 1'b1;
                if (send_q) begin
                    car_q <= (car_q == CARRIER_CLKS[CAR_W-1:0] - 1'b1) ? {CAR_W{1'b0}}
                                                                     : car_q + 1'b1;
                    if (hb_q == HALF_BIT_CLKS[HB_W-1:0] - 1'b1) begin
                        hb_q <= {HB_W{1'b0}};
                        if (half_q == 5'd27) send_q <= 1'b0;
                        else                 half_q <= half_q + 5'd1;
                    end else begin
                        hb_q <= hb_q + 1'b1;
                    end
                end
            end
            if (send_i) begin                 // after the start: a press on the start clock
                if (cmd_ok) begin             // stays pending
                    pend_q <= 1'b1;
                    pcmd_q <= cmd_i;
                end else begin
                    err_o <= 1'b1;
                end
            end
        end
    end
endmodule
`resetall
