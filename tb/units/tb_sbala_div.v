// tb_sbala_div -- bench top of rtl/sbala_div.v on the video harness: each input sample is one
// vector {num (signed), den}, decoded here and started on the next of ITER + 2 dividers in
// turn (one division takes ITER clocks, the harness plays one vector a clock); the result
// goes through tb/hdl/unit_stage.v (latency ITER + 2). The result must also hold one clock
// longer (sbala_div's contract: until the next start): err_i bit 1 if it changes. Python side: tests/test_units.py via tb.kit (models: tb/units/models.py).
`timescale 1ns/1ps
`default_nettype none
module tb_sbala_div #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 64,
    parameter integer NUM_W     = 30,
    parameter integer DEN_W     = 15,
    parameter integer QUOT_W    = 14,
    parameter integer BPC       = 5,
    parameter integer MAX_WORDS = 64 * 64 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = NUM_W + DEN_W;
    localparam integer OUT_W = QUOT_W + 2;           // {ovf, q (QUOT_W + 1 signed)}
    localparam integer ITER  = (QUOT_W + BPC - 1) / BPC;
    localparam integer P     = ITER + 2;              // dividers in turn
    localparam integer LAT   = ITER + 1;
    wire             clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]      cycle;
    wire [15:0]      s_x, s_y, m_x, m_y;
    wire [IN_W-1:0]  s_data;
    wire [OUT_W-1:0] m_data, res;
    wire             res_valid;
    reg              hold_err = 1'b0;     // a result that did not hold (below)

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(IN_W), .OUT_W(OUT_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(2)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .err_i({hold_err, err}), .done_o());

    // sample k starts divider k mod P; its result is registered LAT clocks later and must
    // still be there one clock after (the divider is restarted P = LAT + 1 samples later)
    reg [OUT_W-1:0] res_prev;
    reg [7:0]       t_prev;
    reg             v_prev = 1'b0;
    reg  [7:0] turn = 8'd0;
    reg  [7:0] turn_d [0:LAT-1];
    reg        vld_d  [0:LAT-1];
    wire [QUOT_W:0] q [0:P-1];
    wire [P-1:0]    ovf, busy;
    genvar g;
    generate
        for (g = 0; g < P; g = g + 1) begin : g_div
            sbala_div #(.NUM_W(NUM_W), .DEN_W(DEN_W), .QUOT_W(QUOT_W), .BPC(BPC)) dut (
                .clk(clk), .rst(rst), .start_i(s_valid && turn == g),
                .num_i(s_data[NUM_W+DEN_W-1:DEN_W]), .den_i(s_data[DEN_W-1:0]),
                .q_o(q[g]), .ovf_o(ovf[g]), .busy_o(busy[g]));
        end
    endgenerate
    integer i;
    always @(posedge clk) begin
        if (rst)
            turn <= 8'd0;
        else if (s_valid)
            turn <= (turn == P - 1) ? 8'd0 : turn + 8'd1;
        turn_d[0] <= turn;
        vld_d[0]  <= !rst && s_valid;
        for (i = 1; i < LAT; i = i + 1) begin
            turn_d[i] <= turn_d[i - 1];
            vld_d[i]  <= vld_d[i - 1];
        end
    end
    wire [7:0] t_late = turn_d[LAT-1];
    assign res       = {ovf[t_late], q[t_late]};
    always @(posedge clk) begin
        res_prev <= res;
        t_prev   <= t_late;
        v_prev   <= !rst && vld_d[LAT-1];
        if (rst)
            hold_err <= 1'b0;
        else if (v_prev && {ovf[t_prev], q[t_prev]} != res_prev)
            hold_err <= 1'b1;
    end
    // the result is due: the divider it came from must have finished
    assign res_valid = vld_d[LAT-1] && !busy[t_late];

    unit_stage #(.OUT_W(OUT_W), .LAT(LAT)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(res_valid), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
