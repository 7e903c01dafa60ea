// ppir_div -- fixed-latency pipelined restoring divider with saturation (PPIR, SPEC 8).
//
// Purpose
//   q = min(floor(num / den), 2^QW - 1), exactly, in STAGES clocks; den == 0 gives 2^QW - 1.
//   Used by rtl/ppir.v for the two PPIR ratios (one instance per ratio).
//
// Method
//   Restoring long division, one quotient bit per trial subtraction, the QW quotient bits
//   split over STAGES register stages of BPS = ceil(QW / STAGES) bits each (MSB first; the
//   last stage may hold fewer). Stage 0 also decides saturation: ovf = (num >= den << QW),
//   which covers den == 0; when ovf is clear the quotient fits in QW bits and the restoring
//   steps are exact. The last stage writes q_o already saturated.
//
// Parameters
//   NW      numerator width (bits)
//   DW      denominator width (bits)
//   QW      quotient (result) width; results saturate at 2^QW - 1
//   STAGES  number of register stages = latency in clocks (>= 1, <= QW)
//
// Ports
//   clk         clock (rising edge)
//   rst         synchronous, active-high reset of the valid pipeline only
//   in_valid_i  num_i/den_i are sampled on this clock
//   num_i       numerator (unsigned)
//   den_i       denominator (unsigned)
//   out_valid_o pulse: q_o holds the quotient of the operands sampled STAGES clocks earlier
//   q_o         saturated quotient; holds its value until the next result
//
// Latency
//   Operands sampled by rising edge e are written to q_o by rising edge e + STAGES.
//   Throughput: one division per clock.
`resetall
`timescale 1ns/1ps
`default_nettype none
module ppir_div #(
    parameter integer NW     = 52,  // numerator width
    parameter integer DW     = 44,  // denominator width
    parameter integer QW     = 16,  // quotient width (saturating)
    parameter integer STAGES = 6    // pipeline stages = latency in clocks
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          in_valid_i,
    input  wire [NW-1:0] num_i,
    input  wire [DW-1:0] den_i,
    output wire          out_valid_o,
    output wire [QW-1:0] q_o
);
    localparam integer BPS = (QW + STAGES - 1) / STAGES;  // quotient bits per stage
    localparam integer CW  = NW + DW + QW + 1;            // compare width (never overflows)

    // elaboration-time parameter check (an unknown module name stops the build)
    generate
        if (STAGES < 1 || STAGES > QW || NW < 1 || DW < 1) begin : g_bad_params
            ppir_div_bad_parameters u_bad ();
        end
    endgenerate

    // per-stage registers, flattened: stage g occupies [g*W +: W]
    // (the last stage's rem/den/ovf registers are unused and optimised away)
    /* verilator lint_off UNUSEDSIGNAL */
    reg [STAGES*NW-1:0] rem_q;   // partial remainder (<= num, so NW bits)
    reg [STAGES*DW-1:0] den_q;   // denominator, carried along
    reg [STAGES-1:0]    ovf_q;   // saturate: num >= den << QW
    /* verilator lint_on UNUSEDSIGNAL */
    reg [STAGES*QW-1:0] quo_q;   // quotient bits found so far
    reg [STAGES-1:0]    vld_q;   // valid pipeline (the only reset registers)

    genvar g;
    generate
        for (g = 0; g < STAGES; g = g + 1) begin : g_stage
            wire [NW-1:0] rem_in;
            wire [DW-1:0] den_in;
            wire [QW-1:0] quo_in;
            wire          ovf_in;
            wire          vld_in;
            if (g == 0) begin : g_first
                assign rem_in = num_i;
                assign den_in = den_i;
                assign quo_in = {QW{1'b0}};
                // the quotient does not fit in QW bits (this includes den == 0)
                assign ovf_in = ({{(CW-DW){1'b0}}, den_i} << QW) <= {{(CW-NW){1'b0}}, num_i};
                assign vld_in = in_valid_i;
            end else begin : g_next
                assign rem_in = rem_q[(g-1)*NW +: NW];
                assign den_in = den_q[(g-1)*DW +: DW];
                assign quo_in = quo_q[(g-1)*QW +: QW];
                assign ovf_in = ovf_q[g-1];
                assign vld_in = vld_q[g-1];
            end

            // BPS restoring steps for quotient bits QW-1-g*BPS down to QW-(g+1)*BPS (>= 0)
            reg [NW-1:0] rem_d;
            reg [QW-1:0] quo_d;
            reg [CW-1:0] trial;
            integer k;
            always @* begin
                rem_d = rem_in;
                quo_d = quo_in;
                trial = {CW{1'b0}};
                for (k = QW - 1 - g * BPS; k > QW - 1 - (g + 1) * BPS; k = k - 1) begin
                    if (k >= 0) begin
                        trial = {{(CW-DW){1'b0}}, den_in} << k;
                        if ({{(CW-NW){1'b0}}, rem_d} >= trial) begin
                            rem_d = rem_d - trial[NW-1:0];
                            quo_d[k] = 1'b1;
                        end
                    end
                end
            end

            always @(posedge clk) begin
                rem_q[g*NW +: NW] <= rem_d;
                den_q[g*DW +: DW] <= den_in;
                ovf_q[g]          <= ovf_in;
                quo_q[g*QW +: QW] <= (g == STAGES - 1 && ovf_in) ? {QW{1'b1}} : quo_d;
            end

            always @(posedge clk) begin
                if (rst) begin
                    vld_q[g] <= 1'b0;
                end else begin
                    vld_q[g] <= vld_in;
                end
            end
        end
    endgenerate

    assign out_valid_o = vld_q[STAGES-1];
    assign q_o         = quo_q[(STAGES-1)*QW +: QW];
endmodule
`resetall
