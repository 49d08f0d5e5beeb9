/*
 * fxcount.c — a QEMU TCG plugin (API version 1) that counts, exactly, the guest
 * instructions executed between two marker functions of a bare-metal image, per frame,
 * with a per-PC profile and the cost of every call into a given set of functions
 * (the libgcc/libc helpers), attributed to the call site.
 *
 *   qemu-system-arm ... -plugin libfxcount.so,out=FILE,begin=0xADDR,end=0xADDR[,calls=RANGES]
 *
 *   begin, end  entry addresses of the two marker functions (arm-none-eabi-nm; the Thumb
 *               bit is ignored). A frame is every instruction executed from the first
 *               instruction of `begin` up to, not including, the first of `end`.
 *   out         the report, written as each frame ends (format below).
 *   calls       a text file of address ranges "LO HI" (hex, HI exclusive), one per line:
 *               the helper functions. An execution inside them that was entered from
 *               outside them belongs to the instruction executed just before the entry
 *               (the caller's bl, or a tail call's b) until control leaves the ranges.
 *
 * How it counts: every translated instruction gets an inline counter
 * (QEMU_PLUGIN_INLINE_ADD_U64 into a per-PC slot, no call into the plugin), so the
 * per-PC counts, and their sum, are exact. At `begin` the plugin snapshots every slot,
 * at `end` it writes the differences. Call sites need the execution order, so with
 * `calls` every translation block also gets an execution callback that remembers the last
 * instruction of the last block outside the helper ranges (a block ends at a branch, so
 * that is the call) and adds the block's instruction count to the current call site.
 *
 * Report (text, one record a line):
 *   fxcount 1
 *   frame N insns TOTAL                   N = 0, 1, ... in execution order
 *   pc ADDR COUNT                         every PC executed in the frame (hex ADDR)
 *   call SITE ENTRY CALLS INSNS           helper entered at ENTRY from SITE, CALLS times,
 *                                         INSNS instructions inside the helpers
 *   endframe N
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fx_qemu_plugin.h"

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

/* One slot per guest PC. Slots never move: their address is baked into translated code. */
typedef struct pc_slot {
    uint64_t pc, count, start;
    struct pc_slot *hash_next, *all_next;
} pc_slot;

/* One call site: (the instruction before the entry, the helper entry). */
typedef struct site_slot {
    uint64_t site, entry, calls, insns;
    struct site_slot *hash_next, *all_next;
} site_slot;

/* What a translation block's execution callback needs. */
typedef struct tb_info {
    uint64_t first, last;
    uint64_t n;
    int in_helper;
} tb_info;

#define HASH_BITS 16
static pc_slot *pc_hash[1u << HASH_BITS], *pc_all;
static site_slot *site_hash[1u << HASH_BITS], *site_all;
static uint64_t begin_pc = UINT64_MAX, end_pc = UINT64_MAX;
static FILE *out;
static unsigned frames;
static int in_frame;

static uint64_t (*ranges)[2];
static size_t n_ranges;
static uint64_t last_pc;       /* last instruction of the last block outside the helpers */
static site_slot *current;     /* the helper call in progress, or NULL */

static unsigned hash(uint64_t a, uint64_t b)
{
    uint64_t h = (a ^ (b * 0x9E3779B97F4A7C15ull)) * 0x9E3779B97F4A7C15ull;
    return (unsigned)(h >> (64 - HASH_BITS));
}

static void *alloc(size_t n)
{
    void *p = calloc(1, n);
    if (!p) {
        fputs("fxcount: out of memory\n", stderr);
        abort();
    }
    return p;
}

static pc_slot *pc_get(uint64_t pc)
{
    unsigned h = hash(pc, 0);
    pc_slot *s;
    for (s = pc_hash[h]; s; s = s->hash_next)
        if (s->pc == pc)
            return s;
    s = alloc(sizeof *s);
    s->pc = pc;
    s->hash_next = pc_hash[h];
    pc_hash[h] = s;
    s->all_next = pc_all;
    pc_all = s;
    return s;
}

static site_slot *site_get(uint64_t site, uint64_t entry)
{
    unsigned h = hash(site, entry);
    site_slot *s;
    for (s = site_hash[h]; s; s = s->hash_next)
        if (s->site == site && s->entry == entry)
            return s;
    s = alloc(sizeof *s);
    s->site = site;
    s->entry = entry;
    s->hash_next = site_hash[h];
    site_hash[h] = s;
    s->all_next = site_all;
    site_all = s;
    return s;
}

static int in_ranges(uint64_t pc)
{
    size_t i;
    for (i = 0; i < n_ranges; i++)
        if (pc >= ranges[i][0] && pc < ranges[i][1])
            return 1;
    return 0;
}

static void on_begin(unsigned int vcpu, void *ud)
{
    pc_slot *s;
    site_slot *c;
    (void)vcpu;
    (void)ud;
    for (s = pc_all; s; s = s->all_next)
        s->start = s->count;
    for (c = site_all; c; c = c->all_next)
        c->calls = c->insns = 0;
    in_frame = 1;
}

static void on_end(unsigned int vcpu, void *ud)
{
    pc_slot *s;
    site_slot *c;
    uint64_t total = 0;
    (void)vcpu;
    (void)ud;
    if (!in_frame) {
        fprintf(out, "error end-without-begin\n");
        fflush(out);
        return;
    }
    in_frame = 0;
    for (s = pc_all; s; s = s->all_next)
        total += s->count - s->start;
    fprintf(out, "frame %u insns %" PRIu64 "\n", frames, total);
    for (s = pc_all; s; s = s->all_next)
        if (s->count != s->start)
            fprintf(out, "pc %" PRIx64 " %" PRIu64 "\n", s->pc, s->count - s->start);
    for (c = site_all; c; c = c->all_next)
        if (c->calls)
            fprintf(out, "call %" PRIx64 " %" PRIx64 " %" PRIu64 " %" PRIu64 "\n", c->site, c->entry,
                    c->calls, c->insns);
    fprintf(out, "endframe %u\n", frames);
    fflush(out);
    frames++;
}

static void on_tb(unsigned int vcpu, void *ud)
{
    const tb_info *t = ud;
    (void)vcpu;
    if (!t->in_helper) {
        last_pc = t->last;
        current = NULL;
        return;
    }
    if (!in_frame)
        return;
    if (!current) {
        current = site_get(last_pc, t->first);
        current->calls++;
    }
    current->insns += t->n;
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    size_t i, n = qemu_plugin_tb_n_insns(tb);
    (void)id;
    for (i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        uint64_t pc = qemu_plugin_insn_vaddr(insn);
        if (pc == begin_pc)
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
        if (pc == end_pc)
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &pc_get(pc)->count, 1);
    }
    if (n_ranges && n) {
        /* Leaked on purpose: QEMU may run this block until it exits. */
        tb_info *t = alloc(sizeof *t);
        t->first = qemu_plugin_tb_vaddr(tb);
        t->last = qemu_plugin_insn_vaddr(qemu_plugin_tb_get_insn(tb, n - 1));
        t->n = n;
        t->in_helper = in_ranges(t->first);
        qemu_plugin_register_vcpu_tb_exec_cb(tb, on_tb, QEMU_PLUGIN_CB_NO_REGS, t);
    }
}

static void on_qemu_exit(qemu_plugin_id_t id, void *ud)
{
    (void)id;
    (void)ud;
    if (out) {
        if (in_frame)
            fprintf(out, "error exit-inside-frame\n");
        fprintf(out, "end %u\n", frames);
        fclose(out);
        out = NULL;
    }
}

static int fail(const char *what, const char *arg)
{
    char msg[512];
    snprintf(msg, sizeof msg, "fxcount: %s%s\n", what, arg ? arg : "");
    fputs(msg, stderr); /* qemu_plugin_outs() is only shown with -d plugin */
    return -1;
}

static int load_ranges(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[256];
    size_t cap = 0;
    if (!f)
        return fail("cannot read the calls file ", path);
    while (fgets(line, sizeof line, f)) {
        unsigned long long lo, hi;
        if (line[0] == '#' || sscanf(line, "%llx %llx", &lo, &hi) != 2)
            continue;
        if (n_ranges == cap) {
            void *p;
            cap = cap ? cap * 2 : 64;
            p = realloc(ranges, cap * sizeof *ranges);
            if (!p) {
                fclose(f);
                return fail("out of memory", NULL);
            }
            ranges = p;
        }
        ranges[n_ranges][0] = lo & ~1ull;
        ranges[n_ranges][1] = hi;
        n_ranges++;
    }
    fclose(f);
    return 0;
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                                           char **argv)
{
    const char *out_path = NULL;
    int i;
    (void)info;
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strncmp(a, "out=", 4))
            out_path = a + 4;
        else if (!strncmp(a, "begin=", 6))
            begin_pc = strtoull(a + 6, NULL, 0) & ~1ull;
        else if (!strncmp(a, "end=", 4))
            end_pc = strtoull(a + 4, NULL, 0) & ~1ull;
        else if (!strncmp(a, "calls=", 6)) {
            if (load_ranges(a + 6) != 0)
                return -1;
        } else
            return fail("unknown argument ", a);
    }
    if (!out_path || begin_pc == UINT64_MAX || end_pc == UINT64_MAX)
        return fail("needs out=FILE, begin=ADDR and end=ADDR", NULL);
    out = fopen(out_path, "w");
    if (!out)
        return fail("cannot write ", out_path);
    fprintf(out, "fxcount 1\n");
    fflush(out);
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, on_qemu_exit, NULL);
    return 0;
}
