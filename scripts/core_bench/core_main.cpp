// The C++-driven speed bound of cam_rx + demosaic (scripts/bench_demosaic.py --core): a plain
// loop toggles the clock and plays the camera pins from memory, with the harness's timing
// (reset for 4 edges, then frames of fv_pre / lines with hblank / fv_post / vblank clocks).
// No --timing, no file I/O inside the loop, no VPI. The pixels are read from a file of raw
// little-endian uint16 (one frame) before the clock starts.
//
//   Vcore PIXELS.bin WIDTH HEIGHT FRAMES FV_PRE HBLANK FV_POST VBLANK [GAP]
//
// GAP (default 0): clocks with fval low before each frame's fval rises (the chip's frame
// window, models/chip.py GAP); a frame period is GAP + the camera's frame period, and frame
// k's clock 0 is the first of its GAP clocks.
//
// Prints one JSON line: outputs, a checksum of them (sum over outputs of
// (r << 24 | g << 12 | b) + ((y * 65536 + x) << 36), modulo 2**64), the error flags, and the
// wall and CPU seconds of each frame period. Built with -DCORE_RECORDS (a top with r_valid and
// a 64-bit r_data: core_chip.v's tracker record) also the records: their count, the sum of
// their r_data and the sum of their clocks (modulo 2**64). A record's clock is counted from
// frame 0's clock 0 as the video harness's cycle counter counts it: the clock whose rising
// edge a monitor samples it on, one after the edge that set it (the loop samples the outputs
// just after the edge).
#include <chrono>
#include <ctime>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "Vcore.h"
#include "verilated.h"

double sc_time_stamp() { return 0; }

int main(int argc, char** argv) {
    if (argc != 9 && argc != 10) {
        fprintf(stderr, "usage: %s PIXELS.bin W H FRAMES FV_PRE HBLANK FV_POST VBLANK [GAP]\n",
                argv[0]);
        return 2;
    }
    const int w = atoi(argv[2]), h = atoi(argv[3]), nf = atoi(argv[4]);
    const int fv_pre = atoi(argv[5]), hblank = atoi(argv[6]), fv_post = atoi(argv[7]),
              vblank = atoi(argv[8]), gap = argc == 10 ? atoi(argv[9]) : 0;
    std::vector<uint16_t> pix(static_cast<size_t>(w) * h);
    FILE* f = fopen(argv[1], "rb");
    if (!f || fread(pix.data(), 2, pix.size(), f) != pix.size()) {
        fprintf(stderr, "error: cannot read %zu pixels from %s\n", pix.size(), argv[1]);
        return 2;
    }
    fclose(f);
    auto ctx = std::make_unique<VerilatedContext>();
    ctx->threads(1);
    auto top = std::make_unique<Vcore>(ctx.get());
    uint64_t outputs = 0, sum = 0;
    uint64_t records = 0, rec_sum = 0, rec_clocks = 0;
    int64_t now = 0;  // the clock of the next edge, counted from frame 0's clock 0 (reset there)
    auto clock = [&]() {  // one clock: inputs are set; rising edge, sample outputs, falling
        top->clk = 1;
        top->eval();
        if (top->m_valid) {
            ++outputs;
            sum += static_cast<uint64_t>(top->m_data) +
                   ((static_cast<uint64_t>(top->m_y) * 65536 + top->m_x) << 36);
        }
#ifdef CORE_RECORDS
        if (top->r_valid) {
            ++records;
            rec_sum += static_cast<uint64_t>(top->r_data);
            rec_clocks += static_cast<uint64_t>(now + 1);
        }
#endif
        ++now;
        top->clk = 0;
        top->eval();
    };
    top->clk = 0;
    top->rst = 1;
    top->fval = top->lval = 0;
    top->data = 0;
    top->eval();
    for (int i = 0; i < 4; ++i) clock();
    top->rst = 0;
    for (int i = 0; i < 8; ++i) clock();
    now = 0;
    auto cpu = []() {
        timespec ts;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return ts.tv_sec + 1e-9 * ts.tv_nsec;
    };
    std::vector<double> secs, cpus;
    for (int fr = 0; fr < nf; ++fr) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu();
        for (int i = 0; i < gap; ++i) clock();
        top->fval = 1;
        top->lval = 0;
        for (int i = 0; i < fv_pre; ++i) clock();
        for (int r = 0; r < h; ++r) {
            const uint16_t* row = pix.data() + static_cast<size_t>(r) * w;
            top->lval = 1;
            for (int c = 0; c < w; ++c) {
                top->data = row[c];
                clock();
            }
            top->lval = 0;
            top->data = 0;
            if (r + 1 < h)
                for (int i = 0; i < hblank; ++i) clock();
        }
        for (int i = 0; i < fv_post; ++i) clock();
        top->fval = 0;
        for (int i = 0; i < vblank; ++i) clock();
        secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                           .count());
        cpus.push_back(cpu() - c0);
    }
    for (int i = 0; i < 16; ++i) clock();  // the last outputs of the last frame
    printf("{\"outputs\": %llu, \"checksum\": %llu, \"err\": %d, \"frame_s\": [",
           static_cast<unsigned long long>(outputs), static_cast<unsigned long long>(sum),
           static_cast<int>(top->err));
    for (size_t i = 0; i < secs.size(); ++i) printf("%s%.6f", i ? ", " : "", secs[i]);
    printf("], \"frame_cpu_s\": [");
    for (size_t i = 0; i < cpus.size(); ++i) printf("%s%.6f", i ? ", " : "", cpus[i]);
    printf("], \"records\": %llu, \"record_sum\": %llu, \"record_clocks\": %llu}\n",
           static_cast<unsigned long long>(records), static_cast<unsigned long long>(rec_sum),
           static_cast<unsigned long long>(rec_clocks));
    top->final();
    return 0;
}
