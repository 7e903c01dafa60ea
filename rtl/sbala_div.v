// sbala_div -- sequential signed / unsigned divider, BPC quotient bits per clock (SBALA, SPEC 9).
//
// Purpose: the fixed-latency divisions of the SBALA core (points A, C, D, F and the BD slope).
// Equation: q = trunc(num / den) toward zero, |q| saturated to 2**WQ - 1 (ovf_o = 1) when
//           (|num| >> WQ) >= den, which also covers den = 0.
// Method:   restoring long division of |num| over ITER*BPC bits, the remainder starting at
//           |num| >> (ITER*BPC) (< den whenever the quotient fits WQ bits); sign applied at the
//           output.
// Ports:    start_i loads num_i/den_i on its rising edge; the quotient q_o/ovf_o is valid after
//           ITER more rising edges (combinational from the registers, so a consumer registers it
//           on edge start + ITER + 1) and holds until the next start. busy_o while iterating.
// Parameters: WN numerator width (signed, > ITER*BPC), WD divisor width (unsigned, < WN),
//           WQ quotient magnitude bits, BPC quotient bits resolved per clock.
// Latency:  ITER = ceil(WQ / BPC) clocks after the start edge.
`timescale 1ns/1ps
`default_nettype none
module sbala_div #(
    parameter integer WN  = 46,   // numerator width, signed
    parameter integer WD  = 30,   // divisor width, unsigned
    parameter integer WQ  = 20,   // quotient magnitude bits (saturation at 2**WQ - 1)
    parameter integer BPC = 5     // quotient bits per clock
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 start_i,
    input  wire signed [WN-1:0] num_i,
    input  wire        [WD-1:0] den_i,
    output wire signed [WQ:0]   q_o,
    output wire                 ovf_o,
    output wire                 busy_o
);
    localparam integer ITER = (WQ + BPC - 1) / BPC;   // clocks per division
    localparam integer WQP  = ITER * BPC;             // quotient bits actually iterated
    localparam integer WC   = 6;                      // iteration counter width

    // elaboration-time sanity checks
    generate
        if (WN <= WQP || WN <= WD || ITER >= (1 << WC)) begin : g_bad_params
            // no such module: stops elaboration (need WN > ITER*BPC, WN > WD, ITER < 64)
            sbala_div_bad_widths u_param_error ();
        end
    endgenerate

    wire        [WN-1:0] mag     = num_i[WN-1] ? (~num_i + 1'b1) : num_i;
    wire        [WN-1:0] hi_ovf  = mag >> WQ;
    /* verilator lint_off UNUSEDSIGNAL */
    wire        [WN-1:0] hi_rem  = mag >> WQP;
    /* verilator lint_on UNUSEDSIGNAL */

    reg  [WD:0]     rem_q;
    reg  [WQP-1:0]  low_q;
    reg  [WD-1:0]   den_q;
    reg             neg_q, ovf_q;
    reg  [WC-1:0]   cnt_q;

    reg  [WD:0]     r;
    reg  [WQP-1:0]  l;
    integer         j;
    always @* begin
        r = rem_q;
        l = low_q;
        for (j = 0; j < BPC; j = j + 1) begin
            r = {r[WD-1:0], l[WQP-1]};
            l = {l[WQP-2:0], 1'b0};
            if (r >= {1'b0, den_q}) begin
                r    = r - {1'b0, den_q};
                l[0] = 1'b1;
            end
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            cnt_q <= {WC{1'b0}};
        end else if (start_i) begin
            cnt_q <= ITER[WC-1:0];
        end else if (cnt_q != {WC{1'b0}}) begin
            cnt_q <= cnt_q - 1'b1;
        end
    end

    always @(posedge clk) begin
        if (start_i) begin
            rem_q <= {1'b0, hi_rem[WD-1:0]};
            low_q <= mag[WQP-1:0];
            den_q <= den_i;
            neg_q <= num_i[WN-1];
            ovf_q <= hi_ovf >= {{(WN-WD){1'b0}}, den_i};
        end else if (cnt_q != {WC{1'b0}}) begin
            rem_q <= r;
            low_q <= l;
        end
    end

    wire [WQ-1:0] qmag = ovf_q ? {WQ{1'b1}} : low_q[WQ-1:0];
    assign q_o    = neg_q ? -$signed({1'b0, qmag}) : $signed({1'b0, qmag});
    assign ovf_o  = ovf_q;
    assign busy_o = cnt_q != {WC{1'b0}};
endmodule
`resetall
