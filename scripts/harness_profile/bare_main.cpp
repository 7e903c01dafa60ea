// profiling only: the project's loop without cocotb (clock toggled here, monitor records buffered)
#include <cstdio>
#include <cstring>
#include <vector>
#include <algorithm>
#include <memory>
#include <ctime>
#include "svdpi.h"
#include "Vtop.h"
#include "verilated.h"
#include "verilated_syms.h"
static VerilatedContext *context;
static CData *clock_var = nullptr; static uint64_t half = 0, next_clock = ~0ULL;
extern "C" void ubibot_clock(int half_period_ps) {
    const auto *scope = static_cast<const VerilatedScope *>(svGetScope());
    VerilatedVar *var = scope->varFind("clk");
    clock_var = static_cast<CData *>(var->datap()); half = half_period_ps; next_clock = half;
}
struct MonSink { FILE *file; int rec_bytes; unsigned char *buf; size_t used; };
static std::vector<MonSink> sinks; static const size_t CH = 1 << 18;
static void mw(MonSink &m) { if (m.used) fwrite(m.buf, 1, m.used, m.file); m.used = 0; }
extern "C" int ubibot_mon_open(const char *path, int rb) { FILE *f = fopen(path, "wb"); sinks.push_back(MonSink{f, rb, new unsigned char[CH + 64], 0}); return sinks.size() - 1; }
extern "C" void ubibot_mon_put(int id, int cycle, int flags, int yx, long long data) {
    MonSink &m = sinks[id]; unsigned char *rec = m.buf + m.used; const int db = m.rec_bytes - 9;
    unsigned long long d = data; unsigned xy = yx, c = cycle;
    if (db >= 8) { memcpy(rec, &d, 8); memset(rec + 8, 0, db - 8); } else memcpy(rec, &d, db);
    memcpy(rec + db, &xy, 4); rec[db + 4] = flags; memcpy(rec + db + 5, &c, 4);
    m.used += m.rec_bytes; if (m.used >= CH) mw(m);
}
extern "C" void ubibot_mon_flush(int id) { mw(sinks[id]); }
// the frame source's file (frame_source.v: ubibot_src_*), as tb/hdl/verilator_main.cpp
static std::vector<unsigned char> src;
extern "C" int ubibot_src_open(const char *path) {
    src.clear(); FILE *f = fopen(path, "rb"); if (!f) return -1;
    unsigned char b[1 << 16]; size_t n; while ((n = fread(b, 1, sizeof b, f)) > 0) src.insert(src.end(), b, b + n);
    fclose(f); return static_cast<int>(src.size());
}
extern "C" int ubibot_src_header(int i) {
    if (i < 0 || 4 * size_t(i) + 4 > src.size()) return 0; const unsigned char *b = &src[4 * i];
    return int((unsigned(b[0]) << 24) | (b[1] << 16) | (b[2] << 8) | b[3]);
}
extern "C" int ubibot_src_pixels(const svOpenArrayHandle mem, int data_w, int count) {
    const size_t pix = (data_w + 7) / 8, avail = src.size() > 64 ? src.size() - 64 : 0, want = pix * count;
    auto *dst = static_cast<unsigned short *>(static_cast<const VerilatedDpiOpenVar *>(mem)->datap());
    for (size_t k = 0; k < std::min(avail, want) / pix; ++k) dst[k] = ((src[64 + 2 * k] << 8) | src[65 + 2 * k]) & ((1 << data_w) - 1);
    return avail > want ? -1 : int(std::min(avail, want));   // (12-bit samples only)
}
int main(int argc, char **argv) {
    context = new VerilatedContext; context->commandArgs(argc, argv); context->threads(1);
    std::unique_ptr<Vtop> top(new Vtop(context, ""));
    top->eval();
    while (!context->gotFinish()) {
        context->time(next_clock); *clock_var ^= 1; next_clock += half; top->eval();
    }
    top->final(); for (auto &m : sinks) mw(m);
    timespec ts; clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    fprintf(stderr, "cpu %.3f\n", ts.tv_sec + 1e-9 * ts.tv_nsec);
    return 0;
}
