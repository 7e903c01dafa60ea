// tb_ppir_meas -- bench top of rtl/ppir_meas.v on the video harness (issue 13: in the tracking
// chain it sees one geometry a frame, so most of its gap rules and lock states went unseen).
// Its inputs (3 boxes, lock flags, settings: 150 bits at X_W = Y_W = 7) do not fit one
// sample, so they are registers of this top, loaded by the samples, one group a sample:
//     s_data[63]     v: res_valid_i on this sample's clock (with s_valid)
//     s_data[62:61]  sel: 0..2 load robot sel's box {xmin, xmax, ymin, ymax, w, l} from the
//                    low bits; 3 load {ok, locked (3), lost (3), n (3), tri (2), beta}
// A load is written at the sample's edge, so a res_valid sample measures the registers as the
// samples before it left them (and may load the next case's group itself). Idle clocks of the
// stream load nothing and raise no res_valid. The result, as it stands after each sample's
// clock, is {start_o[1], start_o[0], then fol_w_o, fol_l_o, lead_w_o, lead_l_o, gap_d_o,
// gap_s_o (each robot 2's half first), n_o, tri_o, beta_o}, through tb/hdl/unit_stage.v (LAT
// 1, latency 2): every output bit on every sample, the held measurements between res_valid
// clocks too. The measurements have no reset value: they show 0 until the first res_valid.
// Python side: tests/test_ppir_meas.py via tb.kit (model: tb/units/models.py PpirMeasUnit).
`timescale 1ns/1ps
`default_nettype none
module tb_ppir_meas #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 64,
    parameter integer X_W       = 7,
    parameter integer Y_W       = 7,
    parameter integer MEAS_W    = 12,
    parameter integer BETA_W    = 8,
    parameter integer MAX_WORDS = 64 * 64 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = 64;
    localparam integer OUT_W = 2 + 12 * MEAS_W + 5 + BETA_W;
    localparam integer BOX_W = 2 * X_W + 2 * Y_W + (X_W + 1) + (Y_W + 1);
    localparam integer CTL_W = 1 + 3 + 3 + 3 + 2 + BETA_W;
    wire             clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]      cycle;
    wire [15:0]      s_x, s_y, m_x, m_y;
    wire [IN_W-1:0]  s_data;
    wire [OUT_W-1:0] m_data, res;

    generate
        if (BOX_W > 61 || CTL_W > 61) begin : g_bad_width
            tb_ppir_meas_group_wider_than_a_sample u_bad ();
        end
    endgenerate

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(IN_W), .OUT_W(OUT_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .err_i(err), .done_o());

    // the inputs of ppir_meas, as the samples load them
    reg [3*X_W-1:0]     xmin = 0, xmax = 0;
    reg [3*Y_W-1:0]     ymin = 0, ymax = 0;
    reg [3*(X_W+1)-1:0] w = 0;
    reg [3*(Y_W+1)-1:0] l = 0;
    reg                 ok = 1'b0;
    reg [2:0]           locked = 3'd0, lost = 3'd0, n = 3'd0;
    reg [1:0]           tri_q = 2'd0;
    reg [BETA_W-1:0]    beta = 0;
    wire [1:0]          sel = s_data[62:61];
    wire [BOX_W-1:0]    box = s_data[BOX_W-1:0];
    wire [CTL_W-1:0]    ctl = s_data[CTL_W-1:0];
    integer r;
    always @(posedge clk) begin
        if (rst) begin
            {xmin, xmax, ymin, ymax, w, l} <= 0;
            {ok, locked, lost, n, tri_q, beta} <= 0;
        end else if (s_valid && sel == 2'd3) begin
            {ok, locked, lost, n, tri_q, beta} <= ctl;
        end else if (s_valid) begin
            for (r = 0; r < 3; r = r + 1)
                if (sel == r)
                    {xmin[r*X_W +: X_W], xmax[r*X_W +: X_W], ymin[r*Y_W +: Y_W],
                     ymax[r*Y_W +: Y_W], w[r*(X_W+1) +: X_W+1], l[r*(Y_W+1) +: Y_W+1]} <= box;
        end
    end

    wire                res_valid = s_valid & s_data[63];
    wire [1:0]          start;
    wire [2*MEAS_W-1:0] fol_w, fol_l, lead_w, lead_l, gap_d, gap_s;
    wire [2:0]          n_o;
    wire [1:0]          tri_o;
    wire [BETA_W-1:0]   beta_o;
    ppir_meas #(.X_W(X_W), .Y_W(Y_W), .MEAS_W(MEAS_W), .BETA_W(BETA_W)) dut (
        .clk(clk), .rst(rst), .res_valid_i(res_valid), .res_ok_i(ok), .res_locked_i(locked),
        .res_lost_i(lost), .res_xmin_i(xmin), .res_xmax_i(xmax), .res_ymin_i(ymin),
        .res_ymax_i(ymax), .res_w_i(w), .res_l_i(l), .ppir_n_i(n), .ppir_tri_i(tri_q),
        .ppir_beta_i(beta), .start_o(start), .fol_w_o(fol_w), .fol_l_o(fol_l),
        .lead_w_o(lead_w), .lead_l_o(lead_l), .gap_d_o(gap_d), .gap_s_o(gap_s), .n_o(n_o),
        .tri_o(tri_o), .beta_o(beta_o));

    reg primed = 1'b0;           // a res_valid was taken: the measurements hold values
    reg valid_d = 1'b0;          // the unit's result strobe: the sample's clock, one later
    always @(posedge clk) begin
        primed  <= rst ? 1'b0 : (primed | res_valid);
        valid_d <= rst ? 1'b0 : s_valid;
    end
    wire [12*MEAS_W-1:0] meas = {fol_w, fol_l, lead_w, lead_l, gap_d, gap_s};
    assign res = {start, primed ? meas : {12*MEAS_W{1'b0}}, n_o, tri_o, beta_o};

    unit_stage #(.OUT_W(OUT_W), .LAT(1)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(valid_d), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
