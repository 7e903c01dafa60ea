// sbala_div -- sequential signed / unsigned divider, BPC quotient bits per clock (SBALA, algorithms §9).
//
// Purpose: the fixed-latency divisions of the SBALA core (points A, C, D, F and the BD slope).
// Equation: q = trunc(num / den) toward zero, |q| saturated to 2**QUOT_W - 1 (ovf_o = 1) when
//           (|num| >> QUOT_W) >= den, which also covers den = 0.
// Method:   restoring long division of |num| over ITER*BPC bits, the remainder starting at
//           |num| >> (ITER*BPC) (< den whenever the quotient fits QUOT_W bits); sign applied at
//           the output.
// Ports:    start_i loads num_i/den_i on its rising edge; the quotient q_o/ovf_o is valid after
//           ITER more rising edges (combinational from the registers, so a consumer registers it
//           on edge start + ITER + 1) and holds until the next start. busy_o while iterating.
// Parameters: NUM_W numerator width (signed, > ITER*BPC), DEN_W divisor width (unsigned,
//           < NUM_W), QUOT_W quotient magnitude bits, BPC quotient bits resolved per clock.
// Latency:  ITER = ceil(QUOT_W / BPC) clocks after the start edge.
`timescale 1ns/1ps
`default_nettype none
module sbala_div #(
    parameter integer NUM_W  = 46,   // numerator width, signed
    parameter integer DEN_W  = 30,   // divisor width, unsigned
    parameter integer QUOT_W = 20,   // quotient magnitude bits (saturation at 2**QUOT_W - 1)
    parameter integer BPC    = 5     // quotient bits per clock
) (
    input  wire                    clk,
    input  wire                    rst,
    input  wire                    start_i,
    input  wire signed [NUM_W-1:0] num_i,
    input  wire        [DEN_W-1:0] den_i,
    output wire signed [QUOT_W:0]  q_o,
    output wire                    ovf_o,
    output wire                    busy_o
);
    localparam integer ITER  = (QUOT_W + BPC - 1) / BPC;   // clocks per division
    localparam integer QBITS = ITER * BPC;                 // quotient bits actually iterated
    localparam integer CNT_W = 6;                          // iteration counter width

    // elaboration-time sanity checks
    generate
        if (NUM_W <= QBITS || NUM_W <= DEN_W || ITER >= (1 << CNT_W)) begin : g_bad_params
            // no such module: stops elaboration (need NUM_W > ITER*BPC, NUM_W > DEN_W, ITER < 64)
            sbala_div_bad_widths u_param_error ();
        end
    endgenerate

    wire        [NUM_W-1:0] mag     = num_i[NUM_W-1] ? (~num_i + 1'b1) : num_i;
    wire        [NUM_W-1:0] hi_ovf  = mag >> QUOT_W;
    /* verilator lint_off UNUSEDSIGNAL */
    wire        [NUM_W-1:0] hi_rem  = mag >> QBITS;
    /* verilator lint_on UNUSEDSIGNAL */

    reg  [DEN_W:0]     rem_q;
    reg  [QBITS-1:0]   low_q;
    reg  [DEN_W-1:0]   den_q;
    reg                neg_q, ovf_q;
    reg  [CNT_W-1:0]   cnt_q;

    reg  [DEN_W:0]     r;
    reg  [QBITS-1:0]   l;
    integer            j;
    always @* begin
        r = rem_q;
        l = low_q;
        for (j = 0; j < BPC; j = j + 1) begin
            r = {r[DEN_W-1:0], l[QBITS-1]};
            l = {l[QBITS-2:0], 1'b0};
            if (r >= {1'b0, den_q}) begin
                r    = r - {1'b0, den_q};
                l[0] = 1'b1;
            end
        end
    end

    // Simulator speed (Icarus): the counter and the datapath in one clocked block (Icarus
    // wakes every always block on every edge; 25 of these units idle in the chip). The same
    // registers as two blocks: cnt_q reset by rst, the datapath loaded on start_i and
    // stepped while cnt_q != 0, not reset.
    always @(posedge clk) begin
        if (start_i) begin
            cnt_q <= ITER[CNT_W-1:0];
            rem_q <= {1'b0, hi_rem[DEN_W-1:0]};
            low_q <= mag[QBITS-1:0];
            den_q <= den_i;
            neg_q <= num_i[NUM_W-1];
            ovf_q <= hi_ovf >= {{(NUM_W-DEN_W){1'b0}}, den_i};
        end else if (cnt_q != {CNT_W{1'b0}}) begin
            cnt_q <= cnt_q - 1'b1;
            rem_q <= r;
            low_q <= l;
        end
        if (rst)
            cnt_q <= {CNT_W{1'b0}};
    end

    wire [QUOT_W-1:0] qmag = ovf_q ? {QUOT_W{1'b1}} : low_q[QUOT_W-1:0];
    assign q_o    = neg_q ? -$signed({1'b0, qmag}) : $signed({1'b0, qmag});
    assign ovf_o  = ovf_q;
    assign busy_o = cnt_q != {CNT_W{1'b0}};
endmodule
`resetall
