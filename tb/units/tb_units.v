// tb_units -- the default run's one bench top for the arithmetic units (tests/test_units.py):
// every input sample (39 bits) is a vector for all of them at once, so ONE build streams every
// table and the model predicts every unit on every vector. The low 13 bits run through every
// value (all inputs of the LUT, of isqrt at 13 bits, of hypot at 6 and of ppir_div at 8 / 4):
//   sbala_lut {nx, ny, m} = s_data[12:0]        isqrt (IN_W 13, tag = x) s_data[12:0]
//   sbala_hypot (IN_W 6) {x, y} = s_data[11:0]  ppir_div (8 / 4 / 5 bits, 2 stages) s_data[11:0]
//   sbala_turn1 / sbala_turn2: the turn-table vector s_data[38:13]
// Results {ang, left1, left2, h, root, tag, q} (41 bits), each delayed to isqrt's latency (7)
// and registered by tb/hdl/unit_stage.v (latency 8 in all). err_i bit 0: isqrt's result
// strobe on the wrong clock; bit 1: ppir_div's strobe disagrees with isqrt's.
`timescale 1ns/1ps
`default_nettype none
module tb_units #(
    parameter integer WIDTH     = 128,
    parameter integer HEIGHT    = 64,
    parameter integer MAX_WORDS = 128 * 64 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W  = 39;
    localparam integer OUT_W = 41;
    localparam integer L     = 7;     // isqrt's latency at IN_W 13
    wire             clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]      cycle;
    wire [15:0]      s_x, s_y, m_x, m_y;
    wire [IN_W-1:0]  s_data;
    wire [OUT_W-1:0] m_data, res;
    reg              err_v = 1'b0;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(IN_W), .OUT_W(OUT_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(2)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .err_i({err_v, err}), .done_o());

    // combinational units, delayed L clocks
    wire [6:0] ang, hyp;
    wire       left1, left2;
    sbala_lut u_lut (.m_i(s_data[10:0]), .nx_i(s_data[12]), .ny_i(s_data[11]), .ang_o(ang));
    wire [25:0] tv = s_data[38:13];
    sbala_turn1 u_t1 (.h_nx_i(tv[25]), .h_ny_i(tv[24]), .h_m_i(tv[23:13]),
                      .bd_nx_i(tv[12]), .bd_ny_i(tv[11]), .bd_m_i(tv[10:0]), .left_o(left1));
    sbala_turn2 u_t2 (.bd_nx_i(tv[25]), .bd_ny_i(tv[24]), .bd_m_i(tv[23:13]),
                      .ad_nx_i(tv[12]), .ad_ny_i(tv[11]), .ad_m_i(tv[10:0]), .left_o(left2));
    sbala_hypot #(.IN_W(6)) u_hyp (.x_i(s_data[11:6]), .y_i(s_data[5:0]), .h_o(hyp));
    reg [15:0] comb_d [0:L-1];         // {ang, left1, left2, hyp}
    // pipelined units
    wire       sq_v, dv_v;
    wire [6:0] root;
    wire [12:0] tag;
    wire [4:0] q;
    isqrt #(.IN_W(13), .TAG_W(13)) u_sq (
        .clk(clk), .rst(rst), .in_valid_i(s_valid), .x_i(s_data[12:0]), .tag_i(s_data[12:0]),
        .out_valid_o(sq_v), .root_o(root), .tag_o(tag));
    ppir_div #(.NUM_W(8), .DEN_W(4), .QUOT_W(5), .STAGES(2)) u_div (
        .clk(clk), .rst(rst), .in_valid_i(s_valid), .num_i(s_data[11:4]), .den_i(s_data[3:0]),
        .out_valid_o(dv_v), .q_o(q));
    reg [5:0] div_d [0:L-3];           // {valid, q}, 5 more clocks
    integer i;
    always @(posedge clk) begin
        comb_d[0] <= {ang, left1, left2, hyp};
        for (i = 1; i < L; i = i + 1)
            comb_d[i] <= comb_d[i - 1];
        div_d[0] <= rst ? 6'd0 : {dv_v, q};
        for (i = 1; i < L - 2; i = i + 1)
            div_d[i] <= rst ? 6'd0 : div_d[i - 1];
        if (rst)
            err_v <= 1'b0;
        else if (div_d[L-3][5] != sq_v)
            err_v <= 1'b1;
    end
    assign res = {comb_d[L-1], root, tag, div_d[L-3][4:0]};

    unit_stage #(.OUT_W(OUT_W), .LAT(L)) u_stage (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x),
        .s_y(s_y), .res(res), .res_valid(sq_v), .m_valid(m_valid), .m_sof(m_sof),
        .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data), .err(err));
endmodule
`resetall
