// nf_chain -- two noise filters in series (a five-row vertical filter), the kit's chain test
// (tb/nf_chain/tb_nf_chain.v, tests/test_noise_filter.py) as one synthesizable block:
//
//   s_* --> noise_filter --> noise_filter --> m_*
//
// The same cores and wiring as the bench top (which adds the harness and a tap monitor
// between the two); this top exists so that `make synth` / `make pnr` measure the chain as
// one netlist (tb/cores.py entry "nf_chain"). err_o: bit 0 the first filter, bit 1 the second.
`default_nettype none
module nf_chain #(
    parameter integer WIDTH  = 1280,
    parameter integer HEIGHT = 1024,
    parameter integer DATA_W = 2,          // mark bits per sample, one per colour
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              s_valid,
    input  wire              s_sof,
    input  wire              s_eol,
    input  wire [DATA_W-1:0] s_data,
    output wire              m_valid,
    output wire              m_sof,
    output wire              m_eol,
    output wire [X_W-1:0]    m_x,
    output wire [Y_W-1:0]    m_y,
    output wire [DATA_W-1:0] m_data,
    output wire [1:0]        err_o
);
    wire              a_valid, a_sof, a_eol;
    wire [DATA_W-1:0] a_data;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [X_W-1:0]    a_x;        // the second filter counts its own coordinates
    wire [Y_W-1:0]    a_y;
    /* verilator lint_on UNUSEDSIGNAL */

    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(DATA_W)) u_nf1 (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .m_valid(a_valid), .m_sof(a_sof), .m_eol(a_eol), .m_x(a_x), .m_y(a_y),
        .m_data(a_data), .err_o(err_o[0]));

    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(DATA_W)) u_nf2 (
        .clk(clk), .rst(rst), .s_valid(a_valid), .s_sof(a_sof), .s_eol(a_eol), .s_data(a_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .err_o(err_o[1]));
endmodule
`resetall
