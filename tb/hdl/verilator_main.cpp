// ubibot: the Verilator main loop of every cocotb bench (replaces cocotb's verilator.cpp).
//
// It is cocotb 2.1's share/lib/verilator/verilator.cpp (BSD-3-Clause, cocotb contributors)
// with these changes (docs/harness.md, "Verilator main loop"; figures in docs/bench.md):
//
// * Quiet steps. cocotb's loop services every VPI callback list at every time step
//   (value-change callbacks four times, read-write, read-only and next-sim-time once each).
//   With the clock generated in HDL a full frame is 2.7 M time steps, and that servicing
//   costs about a fifth of the simulation, even while Python sleeps on one value-change
//   callback. Python runs only inside a callback, so the registered callbacks can only change
//   in a step in which some callback was called. After a step in which none was, the next
//   step is "quiet": it evaluates the model, checks the value-change callbacks once, and calls
//   the timed callbacks only when their deadline is reached. As soon as any callback fires
//   (a value change, a timer), the rest of that step and the whole next step follow cocotb's
//   order exactly. tests/test_harness_selftest.py records when edges, ReadOnly, ReadWrite,
//   NextTimeStep, ClockCycles and Timer triggers fire under this loop and under cocotb's and
//   requires the records to be identical.
// * Watched signals. A quiet step calls VerilatedVpi::callValueCbs only if a variable that a
//   value-change callback watches has changed since the last step in which no callback fired
//   (the loop keeps that list itself: see "the watched signals" below; tb/runner.py compiles
//   Verilator's vpi_register_cb / vpi_remove_cb under other names for it).
// * The GIL is handed back while the model runs (see gil_release below).
// * Time is kept in the Verilator context, and the context runs one thread.
// * Only VCD and FST traces (no SAIF) and no coverage options.
// * The clock. Benches built for this loop (tb/runner.py: UBIBOT_VERILATOR_MAIN, no --timing)
//   have clk_gen.v register its `clk` and half period (DPI-C ubibot_clock, at time 0); the
//   loop toggles it at the times the HDL delay loop would (first rising edge at one half
//   period), just before the model is evaluated in that time step, that is after the timed
//   callbacks of the step, where the delay loop's process would resume. Without --timing the
//   model schedules no events of its own.
// * The monitors' records (stream_monitor.v under UBIBOT_VERILATOR_MAIN, DPI-C ubibot_mon_*):
//   each record is put into a memory buffer, byte for byte what $fwrite "%u" writes, and the
//   buffer goes to the monitor's file in large writes, when it is full, when the monitor's
//   `flush` is high and at the end; the files are the same as the file path's.

// Verilator's makefile compiles a user main with -Os after the -O2 the runner gives: the
// functions of the loop, which run once per time step (2.7 M per full frame) or per record,
// are compiled for speed (only they: the rest of the file, start-up, stays small and quick
// to compile).
#define UBIBOT_FAST __attribute__((optimize("O2")))

#include <dlfcn.h>   // dlsym
#include <stdlib.h>  // getenv
#include <time.h>    // clock_gettime
#include <sys/resource.h>  // getrusage (RUSAGE_THREAD)
#include <libgen.h>  // basename
#include <stdio.h>   // stderr, fprintf

#include <algorithm>  // std::min
#include <cstring>  // memcpy
#include <memory>   // std::unique_ptr
#include <string>   // std::string
#include <vector>   // std::vector

#if __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the monitor records are written little-endian with memcpy: a little-endian host"
#endif

#include "svdpi.h"

#include "Vtop.h"
#include "verilated.h"
#include "verilated_syms.h"
#include "verilated_vpi.h"

#ifndef VM_TRACE_FST
#define VM_TRACE_FST 0
#endif

#if VM_TRACE
#if VM_TRACE_FST
#include <verilated_fst_c.h>
using verilated_trace_t = VerilatedFstC;
#else
#include <verilated_vcd_c.h>
using verilated_trace_t = VerilatedVcdC;
#endif
static verilated_trace_t *tfp;
static bool traceFlush = false;
#endif

static vluint64_t main_time = 0;  // current simulation time

double sc_time_stamp() {  // called by $time in Verilog
    return main_time;
}

extern "C" {
void vlog_startup_routines_bootstrap(void);
}

static const vluint64_t NO_EVENTS = static_cast<vluint64_t>(~0ULL);

// cocotb's embedding initialises Python on this thread and never lets go of the GIL, and
// each callback takes it with PyGILState_Ensure. While the model runs (no Python on this
// thread) the loop hands the GIL back, so that Python threads of the bench (the live
// scoreboard, tb/video.py: LiveScore) run on another core meanwhile; callbacks still take it
// through PyGILState_Ensure. Python's symbols are looked up at run time (cocotb loads
// libpython globally), so this file needs no Python headers; without them nothing changes.
static void *py_tstate = nullptr;

static void gil_release() {
    using save_t = void *(*)(void);
    using check_t = int (*)(void);
    const auto save = reinterpret_cast<save_t>(dlsym(RTLD_DEFAULT, "PyEval_SaveThread"));
    const auto check = reinterpret_cast<check_t>(dlsym(RTLD_DEFAULT, "PyGILState_Check"));
    const auto restore = dlsym(RTLD_DEFAULT, "PyEval_RestoreThread");
    if (save && check && restore && !py_tstate && check()) py_tstate = save();
}

static void gil_restore() {
    using restore_t = void (*)(void *);
    using int_t = int (*)(void);
    if (!py_tstate) return;
    const auto restore = reinterpret_cast<restore_t>(dlsym(RTLD_DEFAULT, "PyEval_RestoreThread"));
    const auto initialized = reinterpret_cast<int_t>(dlsym(RTLD_DEFAULT, "Py_IsInitialized"));
    const auto check = reinterpret_cast<int_t>(dlsym(RTLD_DEFAULT, "PyGILState_Check"));
    // Not if cocotb has already finalised Python (from the callback that ended the test), nor
    // if this thread holds the GIL already (an exit from inside a callback).
    if (initialized && initialized() && !(check && check())) restore(py_tstate);
    py_tstate = nullptr;
}

// Value-change callbacks may change signals, so call them until none fires.
UBIBOT_FAST static inline bool settle_value_callbacks() {
    bool called = VerilatedVpi::callValueCbs();
    bool again = called;
    while (again) again = VerilatedVpi::callValueCbs();
    return called;
}

static VerilatedContext *context;

// ---- the watched signals (the value-change callbacks cocotb has registered)
// A quiet step needs VerilatedVpi::callValueCbs only if one of the signals that value-change
// callbacks watch has changed; that call costs about 70 instructions a step even with a single
// callback (cocotb's RisingEdge(done) while a frame plays), a tenth of a frame's simulation.
// Builds for this loop rename Verilator's vpi_register_cb and vpi_remove_cb (tb/runner.py:
// -Dvpi_register_cb=ubibot_vl_vpi_register_cb, the same for vpi_remove_cb, so that
// verilated_vpi.o defines them under those names), and the two functions below, under the
// standard names that cocotb's VPI library binds to, keep the list of what each value-change
// callback watches and hand every call on. For each callback the loop keeps a copy (`shadow`)
// of the bytes Verilator compares (the variable's data, entSize bytes: the holder of the
// callback copies the handle's data pointer and size, and a whole variable's handle has those
// of the variable, tb/hdl/verilator_main.cpp's scope lookup below).
//
// Why the check is exact: Verilator fires a value-change callback when its variable's bytes
// differ from its own copy (`prev`, taken at registration and whenever it fires). At the end
// of a step in which no callback fired, every `prev` equals the variable (the last
// callValueCbs fired nothing), and the shadows are set to the variables then. Until a callback
// fires again, no `prev` changes, so a quiet step in which every watched variable equals its
// shadow is one in which callValueCbs would fire nothing. A callback whose target is not a
// whole variable found by name (an array element, a bit select by index, anything larger than
// 64 bytes) is "untracked": while one is registered, every quiet step calls callValueCbs.
#if defined(vpi_register_cb) && defined(vpi_remove_cb)
#define UBIBOT_WATCH 1
#undef vpi_register_cb
#undef vpi_remove_cb
#else
#define UBIBOT_WATCH 0   // built without the renames: callValueCbs at every quiet step
#endif

struct Watch {
    vpiHandle cb;                 // the callback, as vpi_register_cb returned it
    const unsigned char *data;    // what Verilator compares; nullptr: untracked
    unsigned size;
    unsigned char shadow[64];
};
static std::vector<Watch> watches;
static int watch_untracked = UBIBOT_WATCH ? 0 : 1;
// UBIBOT_MAIN_STATS: value-change callbacks registered (tracked, untracked), and the quiet
// steps that called callValueCbs
static vluint64_t watch_n_tracked = 0, watch_n_untracked = 0, watch_n_calls = 0;

// A whole variable's data and size, found from the handle's full name; false if it is not one.
static bool watch_target(vpiHandle obj, const unsigned char *&data, unsigned &size) {
    const char *full = obj ? vpi_get_str(vpiFullName, obj) : nullptr;
    if (!full) return false;
    const std::string name(full);
    const size_t dot = name.rfind('.');
    if (dot == std::string::npos || name.find('[') != std::string::npos) return false;
    const VerilatedScope *scope = context->scopeFind(name.substr(0, dot).c_str());
    VerilatedVar *var = scope ? scope->varFind(name.substr(dot + 1).c_str()) : nullptr;
    if (!var || !var->datap() || var->entSize() == 0 || var->entSize() > sizeof(Watch::shadow))
        return false;
    data = static_cast<const unsigned char *>(var->datap());
    size = var->entSize();
    return true;
}

#if UBIBOT_WATCH
extern "C" vpiHandle vpi_register_cb(p_cb_data cb_data_p) {
    if (!cb_data_p || cb_data_p->reason != cbValueChange) return ubibot_vl_vpi_register_cb(cb_data_p);
    Watch w{nullptr, nullptr, 0, {}};
    // (the look-up's VPI calls come first: the error state cocotb may check is the register's)
    const bool tracked = watch_target(cb_data_p->obj, w.data, w.size);
    w.cb = ubibot_vl_vpi_register_cb(cb_data_p);
    if (!w.cb) return w.cb;
    if (tracked) {
        memcpy(w.shadow, w.data, w.size);
        ++watch_n_tracked;
    } else {
        ++watch_n_untracked;
        w.data = nullptr;
        ++watch_untracked;
    }
    watches.push_back(w);
    return w.cb;
}

extern "C" PLI_INT32 vpi_remove_cb(vpiHandle cb_obj) {
    for (size_t i = 0; i < watches.size(); ++i) {
        if (watches[i].cb == cb_obj) {
            if (!watches[i].data) --watch_untracked;
            watches.erase(watches.begin() + static_cast<long>(i));
            break;
        }
    }
    return ubibot_vl_vpi_remove_cb(cb_obj);
}
#endif

// True if a watched variable differs from its shadow (or a callback is untracked).
UBIBOT_FAST static inline bool watch_changed() {
    if (watch_untracked) return true;
    for (const Watch &w : watches) {
        if (w.size == 1 ? *w.data != w.shadow[0] : memcmp(w.data, w.shadow, w.size) != 0)
            return true;
    }
    return false;
}

// At the end of a step in which no callback fired: every shadow is its variable.
UBIBOT_FAST static inline void watch_refresh() {
    for (Watch &w : watches)
        if (w.data) memcpy(w.shadow, w.data, w.size);
}

// ---- the clock (clk_gen.v under UBIBOT_VERILATOR_MAIN)
static CData *clock_var = nullptr;          // clk_gen's clk
static vluint64_t clock_half = 0;           // half period in time-precision units
static vluint64_t next_clock = NO_EVENTS;   // time of the next toggle

extern "C" void ubibot_clock(int half_period_ps) {
    const auto *scope = static_cast<const VerilatedScope *>(svGetScope());
    VerilatedVar *var = scope ? scope->varFind("clk") : nullptr;
    // time precision 10^prec s; a half period of half_period_ps ps is that many units times
    // 10^(-12 - prec)
    const int prec = context->timeprecision();
    vluint64_t half = static_cast<vluint64_t>(half_period_ps);
    bool exact = half_period_ps > 0;
    for (int e = -12; e > prec; --e) half *= 10;
    for (int e = -12; e < prec; ++e) {
        exact = exact && half % 10 == 0;
        half /= 10;
    }
    if (!var || clock_var || !exact || var->vltype() != VLVT_UINT8) {
        fprintf(stderr, "verilator_main: %s: clk_gen clock not usable (%s)\n",
                scope ? scope->name() : "?",
                clock_var ? "a second clk_gen" : !var ? "no public clk"
                : !exact ? "half period not a whole number of time units" : "clk not 1 bit");
        Verilated::threadContextp()->gotError(true);
        Verilated::threadContextp()->gotFinish(true);
        return;
    }
    clock_var = static_cast<CData *>(var->datap());
    clock_half = half;
    next_clock = context->time() + clock_half;
}

// At the start of a time step's evaluation: the clock's toggle, if this is its time.
UBIBOT_FAST static inline void clock_edge() {
    if (context->time() == next_clock) {
        *clock_var ^= 1;
        next_clock += clock_half;
    }
}

// ---- monitor records (stream_monitor.v under UBIBOT_VERILATOR_MAIN)
struct MonSink {
    FILE *file;
    int rec_bytes;
    unsigned char *buf;   // MON_CHUNK bytes and room for one more record
    size_t used;
    std::string path;
    std::vector<double> sof_wall, sof_cpu;   // UBIBOT_MAIN_STATS: when each sof record came
};
static bool stats_on = false;   // UBIBOT_MAIN_STATS is set (checked once, at the first open)

static double wall_now() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double thread_cpu_now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
static std::vector<MonSink> mon_sinks;
static const size_t MON_CHUNK = 1 << 18;   // bytes buffered before a write

static void mon_write(MonSink &m) {
    if (m.used) {
        if (fwrite(m.buf, 1, m.used, m.file) != m.used)
            fprintf(stderr, "verilator_main: a monitor file write failed\n");
        fflush(m.file);
    }
    m.used = 0;
}

static void mon_write_all() {
    for (auto &m : mon_sinks) mon_write(m);
}

// Opens a monitor file; its id, or -1 (then the monitor only counts).
extern "C" int ubibot_mon_open(const char *path, int rec_bytes) {
    if (rec_bytes < 12 || rec_bytes > 20) return -1;   // at most 64 data bits (see below)
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    const char *st = getenv("UBIBOT_MAIN_STATS");
    stats_on = st && *st;
    mon_sinks.push_back(MonSink{f, rec_bytes, new unsigned char[MON_CHUNK + 64], 0, path, {}, {}});
    return static_cast<int>(mon_sinks.size()) - 1;
}

// One record, laid out as stream_monitor.v's {cycle, flags, y, x, data} least significant byte
// first: the data (rec_bytes - 9 bytes, zero-extended), x, y, flags, cycle. Records are 12, 16
// or 20 bytes (at most 64 data bits); every field is stored with a fixed-size store, in an
// order in which each store overwrites what the one before wrote beyond its field: 8 bytes
// of data, 8 zero bytes when the data field is wider than 8 bytes, then x and y, the flags and
// the clock (the buffer has room for a record more than MON_CHUNK).
extern "C" UBIBOT_FAST void ubibot_mon_put(int id, int cycle, int flags, int yx, long long data) {
    MonSink &m = mon_sinks[id];
    unsigned char *rec = m.buf + m.used;
    const int db = m.rec_bytes - 9;
    const unsigned long long d = static_cast<unsigned long long>(data);
    const unsigned long long zero = 0;
    const unsigned int xy = static_cast<unsigned int>(yx);
    const unsigned int c = static_cast<unsigned int>(cycle);
    memcpy(rec, &d, 8);                              // little-endian host (x86, arm64)
    if (db > 8) memcpy(rec + 8, &zero, 8);
    memcpy(rec + db, &xy, 4);
    rec[db + 4] = static_cast<unsigned char>(flags);
    memcpy(rec + db + 5, &c, 4);
    m.used += m.rec_bytes;
    if (m.used >= MON_CHUNK) mon_write(m);
    if ((flags & 1) && stats_on) {   // a frame's first sample: the per-frame figures
        m.sof_wall.push_back(wall_now());
        m.sof_cpu.push_back(thread_cpu_now());
    }
}

extern "C" void ubibot_mon_flush(int id) { mon_write(mon_sinks[id]); }

// ---- the frame source's file (frame_source.v under UBIBOT_VERILATOR_MAIN, DPI-C ubibot_src_*)
// The file is read in one piece; the source takes the header words and the samples from it,
// as $fread would give them (big-endian, each sample ceil(data_w / 8) bytes masked to data_w
// bits), instead of $fread's fgetc per byte (a locked getc, the process having threads).
static std::vector<unsigned char> src_bytes;

// Reads the file; its size in bytes, or -1 if it cannot be opened.
extern "C" int ubibot_src_open(const char *path) {
    src_bytes.clear();
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    // straight into the buffer, sized by the file's length (then to the end, whatever it is)
    size_t have = 0;
    if (fseek(f, 0, SEEK_END) == 0) {
        const long len = ftell(f);
        if (len > 0) src_bytes.resize(static_cast<size_t>(len));
        rewind(f);
    }
    for (;;) {
        if (have == src_bytes.size()) {   // full: more only if the file has more
            const int c = fgetc(f);
            if (c == EOF) break;
            src_bytes.resize(have + (1 << 16));
            src_bytes[have++] = static_cast<unsigned char>(c);
        }
        const size_t n = fread(src_bytes.data() + have, 1, src_bytes.size() - have, f);
        have += n;
        if (n == 0) break;
    }
    src_bytes.resize(have);
    fclose(f);
    return src_bytes.size() > 0x7fffffffu ? 0x7fffffff : static_cast<int>(src_bytes.size());
}

// Header word i (32 bits, big-endian); 0 beyond the end of the file.
extern "C" int ubibot_src_header(int i) {
    const size_t at = 4 * static_cast<size_t>(i);
    if (i < 0 || at + 4 > src_bytes.size()) return 0;
    const unsigned char *b = src_bytes.data() + at;
    return static_cast<int>((static_cast<unsigned>(b[0]) << 24) | (b[1] << 16) | (b[2] << 8) | b[3]);
}

// The samples after the 16 header words into the source's memory (count of them, fewer if
// the file is shorter): the sample bytes taken, as $fread counts them, or -1 if the file has
// bytes after the last sample (what the source's $fgetc check finds).
extern "C" UBIBOT_FAST int ubibot_src_pixels(const svOpenArrayHandle mem, int data_w, int count) {
    const size_t pix = (static_cast<size_t>(data_w) + 7) / 8;
    const size_t avail = src_bytes.size() > 64 ? src_bytes.size() - 64 : 0;
    const size_t want = pix * static_cast<size_t>(count);
    // the source's memory as Verilator keeps it (a 4-state array, so not the DPI's standard
    // layout, which svGetArrayPtr asks for): elements of 1, 2, 4 or 8 bytes, in order
    const auto *var = static_cast<const VerilatedDpiOpenVar *>(mem);
    void *dst = var->datap();
    const VerilatedVarType t = var->vltype();
    const size_t el = t == VLVT_UINT8 ? 1 : t == VLVT_UINT16 ? 2 : t == VLVT_UINT32 ? 4
                      : t == VLVT_UINT64 ? 8 : 0;
    const size_t need_el = data_w <= 8 ? 1 : data_w <= 16 ? 2 : data_w <= 32 ? 4 : 8;
    if (count > 0 && (!dst || data_w < 1 || data_w > 64 || el != need_el || var->udims() != 1
                      || var->elements(1) < count || var->left(1) != 0)) {
        fprintf(stderr, "verilator_main: ubibot_src_pixels: unusable source memory\n");
        return 0;
    }
    const unsigned long long mask = data_w == 64 ? ~0ULL : (1ULL << data_w) - 1;
    const unsigned char *b = src_bytes.data() + 64;
    const size_t whole = std::min(avail, want) / pix;   // samples read in full
    if (pix == 2 && el == 2) {   // 9..16-bit samples (the camera's 12): two bytes each
        auto *out = static_cast<unsigned short *>(dst);
        for (size_t k = 0; k < whole; ++k, b += 2)
            out[k] = static_cast<unsigned short>(((b[0] << 8) | b[1]) & mask);
    } else
    for (size_t k = 0; k < whole; ++k, b += pix) {
        unsigned long long v = 0;
        for (size_t j = 0; j < pix; ++j) v = (v << 8) | b[j];
        v &= mask;
        switch (el) {
        case 1: static_cast<unsigned char *>(dst)[k] = static_cast<unsigned char>(v); break;
        case 2: static_cast<unsigned short *>(dst)[k] = static_cast<unsigned short>(v); break;
        case 4: static_cast<unsigned int *>(dst)[k] = static_cast<unsigned int>(v); break;
        default: static_cast<unsigned long long *>(dst)[k] = v;
        }
    }
    if (avail > want) return -1;
    return static_cast<int>(std::min(avail, want));
}

// UBIBOT_MAIN_STATS=FILE (scripts/bench_demosaic.py): the CPU seconds of this thread (the
// model, the loop and Python's callbacks, not Python's other threads) and the time steps, as
// JSON; a figure a loaded machine disturbs less than wall time.
static vluint64_t steps = 0;

// Also, per monitor file, the wall (monotonic) and thread CPU seconds at which each record
// flagged sof (a frame's first sample) was put: the bench's per-frame figures, start-up excluded.
static void write_stats() {
    const char *path = getenv("UBIBOT_MAIN_STATS");
    if (!path || !*path) return;
    // the thread's system time (the kernel's share: mostly the monitor files' writes)
    double sys_s = -1;
#ifdef RUSAGE_THREAD
    rusage ru;
    if (getrusage(RUSAGE_THREAD, &ru) == 0) sys_s = ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
#endif
    if (FILE *f = fopen(path, "w")) {
        fprintf(f, "{\"thread_cpu_s\": %.6f, \"thread_sys_s\": %.6f, \"steps\": %llu, "
                "\"value_cbs\": {\"watch\": %d, "
                "\"tracked\": %llu, \"untracked\": %llu, \"live\": %zu, \"quiet_calls\": %llu}, "
                "\"sof\": {",
                thread_cpu_now(), sys_s, static_cast<unsigned long long>(steps), UBIBOT_WATCH,
                static_cast<unsigned long long>(watch_n_tracked),
                static_cast<unsigned long long>(watch_n_untracked), watches.size(),
                static_cast<unsigned long long>(watch_n_calls));
        for (size_t i = 0; i < mon_sinks.size(); ++i) {
            const MonSink &m = mon_sinks[i];
            const std::string name = m.path.substr(m.path.find_last_of('/') + 1);
            fprintf(f, "%s\"%s\": {\"wall_s\": [", i ? ", " : "", name.c_str());
            for (size_t k = 0; k < m.sof_wall.size(); ++k) fprintf(f, "%s%.6f", k ? ", " : "", m.sof_wall[k]);
            fprintf(f, "], \"cpu_s\": [");
            for (size_t k = 0; k < m.sof_cpu.size(); ++k) fprintf(f, "%s%.6f", k ? ", " : "", m.sof_cpu[k]);
            fprintf(f, "]}");
        }
        fprintf(f, "}}\n");
        fclose(f);
    }
}

static void wrap_up() {
    mon_write_all();
    write_stats();
    gil_restore();  // cocotb's end of simulation runs with the GIL held, as it expects
    VerilatedVpi::callCbs(cbEndOfSimulation);
#if VM_TRACE
    if (tfp) tfp->close();
#endif
}

static vluint64_t next_cocotb = NO_EVENTS;  // cocotb's next timed callback, as of advance()

// Trace, then move time to the next event of the model, of the clock or of cocotb. False:
// nothing is left. `quiet`: no callback has run since the last advance(), so cocotb's timed
// callbacks are those it saw and their deadline (next_cocotb) is still right.
UBIBOT_FAST static inline bool advance(Vtop *top, bool quiet = false) {
#if VM_TRACE
    if (tfp) {
        tfp->dump(main_time);
        if (traceFlush) tfp->flush();
    }
#endif
    if (!quiet) next_cocotb = VerilatedVpi::cbNextDeadline();
    const vluint64_t next_timing = top->eventsPending() ? top->nextTimeSlot() : NO_EVENTS;
    const vluint64_t next = std::min(std::min(next_cocotb, next_timing), next_clock);
    if (next == NO_EVENTS) return false;
    main_time = next;
    // Time lives in the context (as in Verilator's own main), so the runtime and the VPI read
    // it inline instead of through sc_time_stamp(); both give main_time.
    context->time(main_time);
    return true;
}

// The evaluation regions of one time step in cocotb's order, given that the model has been
// evaluated once and the value callbacks settled (`fired` says whether any was called).
UBIBOT_FAST static bool finish_step(Vtop *top, bool fired, bool &more) {
    for (;;) {
        while (VerilatedVpi::evalNeeded()) {
            top->eval_step();
            VerilatedVpi::clearEvalNeeded();
            VerilatedVpi::doInertialPuts();
            fired |= settle_value_callbacks();
        }
        // read-write callbacks: the evaluation of this step is done
        fired |= VerilatedVpi::callCbs(cbReadWriteSynch);
        VerilatedVpi::doInertialPuts();
        fired |= settle_value_callbacks();
        if (!VerilatedVpi::evalNeeded()) break;
    }
    top->eval_end_step();
    fired |= VerilatedVpi::callCbs(cbReadOnlySynch);
    more = advance(top);
    if (!more) return fired;
    // next-sim-time, then timed callbacks, at the start of the new step
    fired |= VerilatedVpi::callCbs(cbNextSimTime);
    fired |= settle_value_callbacks();
    if (VerilatedVpi::cbNextDeadline() <= main_time) fired = true;
    VerilatedVpi::callTimedCbs();
    fired |= settle_value_callbacks();
    return fired;
}

// One full step, exactly cocotb's loop body.
UBIBOT_FAST static bool full_step(Vtop *top, bool &more) {
    clock_edge();
    top->eval_step();
    VerilatedVpi::clearEvalNeeded();
    VerilatedVpi::doInertialPuts();
    const bool fired = finish_step(top, settle_value_callbacks(), more);
    if (!fired) watch_refresh();
    return fired;
}

// Steps after one in which no callback was called, until one is (true) or the simulation
// ends: no read-write, read-only or next-sim-time callback can be registered and no VPI
// write is pending (they are made by callbacks; so VerilatedVpi::clearEvalNeeded, which only
// such a write can make necessary, is not called); the value-change callbacks are called only
// if a watched signal has changed (watch_changed), the timed ones when their deadline is
// reached. One loop, so that the state of a step stays in registers.
UBIBOT_FAST static bool quiet_steps(Vtop *top, bool &more) {
    for (;;) {
        clock_edge();
        top->eval_step();
        ++steps;
        if (watch_changed()) {
            ++watch_n_calls;
            if (VerilatedVpi::callValueCbs()) {
                settle_value_callbacks();
                return finish_step(top, true, more);
            }
            watch_refresh();
        }
        top->eval_end_step();
        more = advance(top, true);
        if (!more) return false;
        if (next_cocotb <= main_time) {  // no callback ran since advance() read the deadline
            VerilatedVpi::callTimedCbs();
            settle_value_callbacks();
            return true;
        }
        if (context->gotFinish()) return false;
    }
}

int main(int argc, char **argv) {
#if VM_TRACE_FST
    const char *traceFile = "dump.fst";
#else
    const char *traceFile = "dump.vcd";
#endif
    bool traceOn = false;
    for (int i = 1; i < argc; i++) {
        std::string arg = std::string(argv[i]);
        if (arg == "--trace") {
#if VM_TRACE
            traceOn = true;
#else
            fprintf(stderr, "Error: --trace requires the design to be built with trace support\n");
            return -1;
#endif
        } else if (arg == "--trace-flush") {
#if VM_TRACE
            traceFlush = true;
#endif
        } else if (arg == "--trace-file") {
            if (++i < argc) {
                traceFile = argv[i];
            } else {
                fprintf(stderr, "Error: --trace-file requires a parameter\n");
                return -1;
            }
        } else if (arg == "--help") {
            fprintf(stderr, "usage: %s [--trace] [--trace-flush] [--trace-file TRACEFILE]\n",
                    basename(argv[0]));
            return 0;
        }
    }
    (void)traceFile;

    Verilated::commandArgs(argc, argv);
    context = Verilated::threadContextp();
    // The model is single-threaded; without this the context starts an idle worker thread
    // per extra core, and a multi-threaded process makes glibc lock every getc of $fread.
    context->threads(1);
    std::unique_ptr<Vtop> top(new Vtop(""));
    Verilated::fatalOnVpiError(false);  // otherwise it will fail on systemtf

#if VM_TRACE
    Verilated::traceEverOn(true);
    if (traceOn) {
        tfp = new verilated_trace_t;
        top->trace(tfp, 99);
        tfp->open(traceFile);
    }
#endif

    vlog_startup_routines_bootstrap();
    Verilated::addExitCb([](void *) { wrap_up(); }, nullptr);
    VerilatedVpi::callCbs(cbStartOfSimulation);
    settle_value_callbacks();

    gil_release();
    bool fired = true;  // cocotb registered its first callbacks at start of simulation
    bool more = true;
    while (more && !context->gotFinish()) {
        if (fired) {
            fired = full_step(top.get(), more);
            ++steps;
        } else {
            fired = quiet_steps(top.get(), more);
        }
    }

    gil_restore();
    top->final();
    wrap_up();
#if VM_TRACE
    if (tfp) {
        delete tfp;
        tfp = nullptr;
    }
#endif
    if (Verilated::threadContextp()->errorCount() > 0) return 1;
    return 0;
}
