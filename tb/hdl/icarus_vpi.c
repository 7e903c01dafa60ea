/* icarus_vpi -- the stream monitors' record sink for Icarus (vvp -m; simulation only).
 *
 * stream_monitor.v built with UBIBOT_ICARUS_VPI (tb/runner.py sets it for every Icarus build;
 * tb/icarus_vpi.py builds this file once per tree with iverilog-vpi into build/icarus/vpi/)
 * hands each record to these system tasks instead of a $fwrite "%u" per sample:
 *
 *   $ubibot_mon_open(mon, fname, rec_bytes)   opens fname ("wb"); mon (an integer variable)
 *                                             gets the sink's id, or -1
 *   $ubibot_mon_put(mon, stray, cycle, sof, eol, y, x, data)
 *                                             one record: the same bytes $fwrite "%u" writes
 *                                             for {cycle, 4'd0, stray, has_x, eol, sof, y, x,
 *                                             data zero-extended} (stream_monitor.v), X and Z
 *                                             bits written as 0 and flag bit 2 set when any
 *                                             bit of data, x, y, sof or eol is X or Z
 *   $ubibot_mon_flush(mon)                    writes the sink's buffer to its file and flushes
 *
 * Each call site's argument handles are looked up once (compiletf, vpi_put_userdata); the
 * records go to a memory buffer per sink, written in large writes when it is full, at every
 * flush and at the end of the simulation (cbEndOfSimulation, and at exit).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vpi_user.h"

#define CHUNK (1 << 20)
#define MAX_ARGS 8

typedef struct {
    FILE *f;
    int rec_bytes;
    size_t used;
    unsigned char *buf;
} sink_t;

static sink_t *sinks;
static int n_sinks;

typedef struct {
    vpiHandle arg[MAX_ARGS];
    int width[MAX_ARGS];
    int n;
    int id;          /* the sink, once known (put, flush) */
    int stray;       /* put's constant `stray` argument, once read (-1 before) */
} site_t;

/* a failed allocation or write (a full disk): the run stops with an error, so that no
 * truncated record file is taken for a whole one */
static void fail(const char *what) {
    vpi_printf("ERROR: ubibot record sink: %s: %s\n", what, strerror(errno));
    vpi_control(vpiFinish, 1);
}

static void put_out(sink_t *s) {
    if (s->used && fwrite(s->buf, 1, s->used, s->f) != s->used) fail("write");
    s->used = 0;
}

static void sink_write(sink_t *s) {
    if (s->f == NULL) return;
    put_out(s);
    if (fflush(s->f) != 0) fail("write");
}

static void close_all(void) {
    for (int i = 0; i < n_sinks; i++) {
        if (sinks[i].f) {
            sink_write(&sinks[i]);
            fclose(sinks[i].f);
            sinks[i].f = NULL;
        }
    }
}

static PLI_INT32 end_of_sim(p_cb_data cb) {
    (void)cb;
    close_all();
    return 0;
}

static site_t *site_of(vpiHandle call) {
    return (site_t *)vpi_get_userdata(call);
}

static PLI_INT32 compiletf(PLI_BYTE8 *want) {
    vpiHandle call = vpi_handle(vpiSysTfCall, NULL);
    vpiHandle it = vpi_iterate(vpiArgument, call);
    site_t *s = (site_t *)calloc(1, sizeof *s);
    s->id = -1;
    s->stray = -1;
    if (it) {
        vpiHandle a;
        while ((a = vpi_scan(it)) != NULL) {
            if (s->n < MAX_ARGS) {
                s->arg[s->n] = a;
                s->width[s->n] = vpi_get(vpiSize, a);
            }
            s->n++;
        }
    }
    if (s->n != atoi(want)) {
        vpi_printf("ERROR: %s: %d arguments, expected %s\n",
                   vpi_get_str(vpiName, call), s->n, want);
        vpi_control(vpiFinish, 1);
    }
    vpi_put_userdata(call, s);
    return 0;
}

static int get_int(vpiHandle h) {
    s_vpi_value v;
    v.format = vpiIntVal;
    vpi_get_value(h, &v);
    return v.value.integer;
}

static int sink_id(site_t *s) {
    if (s->id < 0) {
        int id = get_int(s->arg[0]);
        if (id < 0 || id >= n_sinks) return -1;
        s->id = id;
    }
    return s->id;
}

static PLI_INT32 open_calltf(PLI_BYTE8 *unused) {
    (void)unused;
    site_t *s = site_of(vpi_handle(vpiSysTfCall, NULL));
    s_vpi_value v;
    v.format = vpiStringVal;
    vpi_get_value(s->arg[1], &v);
    const char *path = v.value.str;
    while (*path == ' ') path++;                 /* a reg string is padded on the left */
    int rec_bytes = get_int(s->arg[2]);
    int id = -1;
    FILE *f = (rec_bytes >= 12 && rec_bytes % 4 == 0) ? fopen(path, "wb") : NULL;
    if (f) {
        sink_t *grown = (sink_t *)realloc(sinks, (n_sinks + 1) * sizeof *sinks);
        unsigned char *buf = (unsigned char *)malloc(CHUNK + (size_t)rec_bytes);
        if (grown == NULL || buf == NULL) {
            if (grown) sinks = grown;
            free(buf);
            fclose(f);
            fail("out of memory");
            f = NULL;
        } else {
            sinks = grown;
            sinks[n_sinks].f = f;
            sinks[n_sinks].rec_bytes = rec_bytes;
            sinks[n_sinks].used = 0;
            sinks[n_sinks].buf = buf;
            id = n_sinks++;
        }
    }
    s_vpi_value out;
    out.format = vpiIntVal;
    out.value.integer = id;
    vpi_put_value(s->arg[0], &out, NULL, vpiNoDelay);
    return 0;
}

/* the value of a vector argument: its bits (X and Z as 0) into out[0..bytes), little-endian
 * (bits beyond the argument's width 0); returns whether any bit was X or Z */
static int get_bits(vpiHandle h, int width, unsigned char *out, int bytes) {
    s_vpi_value v;
    v.format = vpiVectorVal;
    vpi_get_value(h, &v);
    int words = (width + 31) / 32;
    int bad = 0;
    memset(out, 0, (size_t)bytes);
    for (int w = 0; w < words; w++) {
        unsigned a = (unsigned)v.value.vector[w].aval, b = (unsigned)v.value.vector[w].bval;
        if (w == words - 1 && width % 32) {
            unsigned m = (1u << (width % 32)) - 1u;
            a &= m;
            b &= m;
        }
        bad |= (b != 0);
        a &= ~b;
        for (int k = 0; k < 4 && 4 * w + k < bytes; k++) out[4 * w + k] = (unsigned char)(a >> (8 * k));
    }
    return bad;
}

static PLI_INT32 put_calltf(PLI_BYTE8 *unused) {
    (void)unused;
    site_t *s = site_of(vpi_handle(vpiSysTfCall, NULL));
    int id = sink_id(s);
    if (id < 0) return 0;
    sink_t *k = &sinks[id];
    unsigned char *rec = k->buf + k->used;
    const int db = k->rec_bytes - 9;              /* data field bytes */
    unsigned char one[4];
    int bad = get_bits(s->arg[7], s->width[7], rec, db);       /* data */
    bad |= get_bits(s->arg[6], s->width[6], rec + db, 2);      /* x */
    bad |= get_bits(s->arg[5], s->width[5], rec + db + 2, 2);  /* y */
    int sof, eol;
    if (s->stray < 0) {                           /* a constant: read once */
        get_bits(s->arg[1], s->width[1], one, 1);
        s->stray = one[0] & 1;
    }
    bad |= get_bits(s->arg[3], s->width[3], one, 1);
    sof = one[0] & 1;
    bad |= get_bits(s->arg[4], s->width[4], one, 1);
    eol = one[0] & 1;
    rec[db + 4] = (unsigned char)(sof | (eol << 1) | (bad << 2) | (s->stray << 3));
    get_bits(s->arg[2], s->width[2], rec + db + 5, 4);         /* cycle */
    k->used += (size_t)k->rec_bytes;
    if (k->used >= CHUNK) put_out(k);
    return 0;
}

static PLI_INT32 flush_calltf(PLI_BYTE8 *unused) {
    (void)unused;
    site_t *s = site_of(vpi_handle(vpiSysTfCall, NULL));
    int id = sink_id(s);
    if (id >= 0) sink_write(&sinks[id]);
    return 0;
}

static void reg(const char *name, PLI_INT32 (*calltf)(PLI_BYTE8 *), const char *nargs) {
    s_vpi_systf_data tf;
    memset(&tf, 0, sizeof tf);
    tf.type = vpiSysTask;
    tf.tfname = (PLI_BYTE8 *)name;
    tf.calltf = calltf;
    tf.compiletf = compiletf;
    tf.user_data = (PLI_BYTE8 *)nargs;
    vpi_register_systf(&tf);
}

static void register_all(void) {
    reg("$ubibot_mon_open", open_calltf, "3");
    reg("$ubibot_mon_put", put_calltf, "8");
    reg("$ubibot_mon_flush", flush_calltf, "1");
    s_cb_data cb;
    memset(&cb, 0, sizeof cb);
    cb.reason = cbEndOfSimulation;
    cb.cb_rtn = end_of_sim;
    vpi_register_cb(&cb);
    atexit(close_all);
}

void (*vlog_startup_routines[])(void) = {register_all, 0};
