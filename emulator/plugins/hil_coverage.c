/* SPDX-License-Identifier: MIT */
/*
 * hil_coverage: a QEMU 7.2 TCG plugin that records what an unmodified Cortex-M0 image
 * executes, for `hil run --coverage` (harness/src/coverage.cpp reads what it writes).
 *
 * It only counts: no guest register or memory is touched, no translation is changed
 * beyond the callbacks, and icount advances with the guest's instructions alone, so a
 * run with the plugin is the run without it (a ctest compares the bundles).
 *
 * Per translated block (TB), one execution callback (not one per instruction):
 *  - the TB's execution count; every instruction of a TB [start, end) counts once per
 *    execution of the TB (an exception in the middle of a TB, a bus fault on a load,
 *    still counts the rest of that TB once: the harness reports this as a limit);
 *  - a TB that ends in a conditional branch B<cond> (Thumb encoding T1, ARMv6-M ARM
 *    A6.7.10; the only conditional branch of ARMv6-M: no CBZ/CBNZ, no IT) is resolved by
 *    the TB executed next: its start is the branch target (taken) or the instruction
 *    after the branch (not taken); anything else (an exception taken between the two
 *    TBs) is counted as unresolved.
 * Per SP-relative store (PUSH, A6.7.50; STR Rt,[SP,#imm8], A6.7.59 T2), a memory
 * callback keeps the lowest address it wrote: the deepest stack each store reached.
 *
 * Arguments: out=FILE (required): written at exit, sorted by address, so the same run
 * gives the same file.
 */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qemu-plugin.h>

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

enum tb_end { END_OTHER, END_COND_BRANCH };

struct tb_rec {
    uint64_t start, end;           /* guest addresses: [start, end) */
    uint64_t execs;
    enum tb_end kind;
    uint64_t branch, target, next; /* a conditional branch: its address, target, fall-through */
    uint64_t taken, not_taken, unresolved;
    struct tb_rec *chain;
};

struct store_rec {
    uint64_t insn;
    uint64_t lowest;               /* UINT64_MAX until it stores */
    uint64_t count;
    struct store_rec *chain;
};

#define BUCKETS 4096u
static struct tb_rec *tbs[BUCKETS];
static struct store_rec *stores[BUCKETS];
static size_t n_tbs, n_stores;
static struct tb_rec *previous;    /* the TB executed last (one vCPU: no locking needed) */
static char *out_path;

static unsigned bucket(uint64_t a) { return (unsigned)((a >> 1) * 2654435761u) % BUCKETS; }

static uint16_t halfword(const void *p)
{
    const uint8_t *b = p;
    return (uint16_t)(b[0] | (b[1] << 8)); /* little-endian instruction stream (A3.3.1) */
}

static void tb_exec(unsigned int vcpu, void *udata)
{
    struct tb_rec *r = udata;
    struct tb_rec *p = previous;
    (void)vcpu;
    r->execs++;
    if (p && p->kind == END_COND_BRANCH) {
        if (r->start == p->target) {
            p->taken++;
        } else if (r->start == p->next) {
            p->not_taken++;
        } else {
            p->unresolved++;
        }
    }
    previous = r;
}

static void sp_store(unsigned int vcpu, qemu_plugin_meminfo_t info, uint64_t vaddr, void *udata)
{
    struct store_rec *s = udata;
    (void)vcpu;
    (void)info;
    s->count++;
    if (vaddr < s->lowest) {
        s->lowest = vaddr;
    }
}

static struct tb_rec *tb_record(uint64_t start, uint64_t end)
{
    unsigned b = bucket(start);
    struct tb_rec *r;
    for (r = tbs[b]; r; r = r->chain) {
        if (r->start == start && r->end == end) {
            return r;
        }
    }
    r = calloc(1, sizeof *r);
    if (!r) {
        abort();
    }
    r->start = start;
    r->end = end;
    r->chain = tbs[b];
    tbs[b] = r;
    n_tbs++;
    return r;
}

static struct store_rec *store_record(uint64_t insn)
{
    unsigned b = bucket(insn);
    struct store_rec *s;
    for (s = stores[b]; s; s = s->chain) {
        if (s->insn == insn) {
            return s;
        }
    }
    s = calloc(1, sizeof *s);
    if (!s) {
        abort();
    }
    s->insn = insn;
    s->lowest = UINT64_MAX;
    s->chain = stores[b];
    stores[b] = s;
    n_stores++;
    return s;
}

/* PUSH (T1: 1011 010M rrrrrrrr) and STR Rt,[SP,#imm8] (T2: 1001 0ttt iiiiiiii). */
static int is_sp_store(uint16_t hw) { return (hw & 0xFE00u) == 0xB400u || (hw & 0xF800u) == 0x9000u; }

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    size_t n = qemu_plugin_tb_n_insns(tb), i;
    struct qemu_plugin_insn *last;
    struct tb_rec *r;
    (void)id;
    if (n == 0) {
        return;
    }
    last = qemu_plugin_tb_get_insn(tb, n - 1);
    r = tb_record(qemu_plugin_tb_vaddr(tb), qemu_plugin_insn_vaddr(last) + qemu_plugin_insn_size(last));
    if (qemu_plugin_insn_size(last) == 2) {
        uint16_t hw = halfword(qemu_plugin_insn_data(last));
        unsigned cond = (hw >> 8) & 0xFu;
        /* B<cond> T1: 1101 cccc iiiiiiii; cond 1110 is UDF and 1111 is SVC (A5.2.6). */
        if ((hw & 0xF000u) == 0xD000u && cond < 0xEu) {
            uint64_t at = qemu_plugin_insn_vaddr(last);
            r->kind = END_COND_BRANCH;
            r->branch = at;
            r->target = at + 4 + (uint64_t)(int64_t)((int8_t)(hw & 0xFFu) * 2);
            r->next = at + 2;
        }
    }
    for (i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        if (qemu_plugin_insn_size(insn) == 2 && is_sp_store(halfword(qemu_plugin_insn_data(insn)))) {
            qemu_plugin_register_vcpu_mem_cb(insn, sp_store, QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_MEM_W,
                                             store_record(qemu_plugin_insn_vaddr(insn)));
        }
    }
    qemu_plugin_register_vcpu_tb_exec_cb(tb, tb_exec, QEMU_PLUGIN_CB_NO_REGS, r);
}

static int by_tb(const void *a, const void *b)
{
    const struct tb_rec *x = *(struct tb_rec *const *)a, *y = *(struct tb_rec *const *)b;
    if (x->start != y->start) {
        return x->start < y->start ? -1 : 1;
    }
    return x->end < y->end ? -1 : x->end > y->end;
}

static int by_store(const void *a, const void *b)
{
    const struct store_rec *x = *(struct store_rec *const *)a, *y = *(struct store_rec *const *)b;
    return x->insn < y->insn ? -1 : x->insn > y->insn;
}

static void at_exit(qemu_plugin_id_t id, void *udata)
{
    struct tb_rec **t = calloc(n_tbs + 1, sizeof *t);
    struct store_rec **s = calloc(n_stores + 1, sizeof *s);
    size_t k = 0, m = 0, i;
    unsigned b;
    FILE *f;
    (void)id;
    (void)udata;
    if (!t || !s) {
        abort();
    }
    for (b = 0; b < BUCKETS; b++) {
        struct tb_rec *r;
        struct store_rec *st;
        for (r = tbs[b]; r; r = r->chain) {
            t[k++] = r;
        }
        for (st = stores[b]; st; st = st->chain) {
            s[m++] = st;
        }
    }
    qsort(t, k, sizeof *t, by_tb);
    qsort(s, m, sizeof *s, by_store);
    f = fopen(out_path, "w");
    if (!f) {
        fprintf(stderr, "hil_coverage: cannot write %s\n", out_path);
        return;
    }
    /* tb START END EXECS; br ADDR TARGET TAKEN NOT_TAKEN UNRESOLVED; sp INSN LOWEST COUNT */
    fprintf(f, "hil-coverage 1\n");
    for (i = 0; i < k; i++) {
        if (t[i]->execs) {
            fprintf(f, "tb %08" PRIx64 " %08" PRIx64 " %" PRIu64 "\n", t[i]->start, t[i]->end, t[i]->execs);
        }
        if (t[i]->kind == END_COND_BRANCH && t[i]->execs) {
            fprintf(f, "br %08" PRIx64 " %08" PRIx64 " %" PRIu64 " %" PRIu64 " %" PRIu64 "\n", t[i]->branch,
                    t[i]->target, t[i]->taken, t[i]->not_taken, t[i]->unresolved);
        }
    }
    for (i = 0; i < m; i++) {
        if (s[i]->count) {
            fprintf(f, "sp %08" PRIx64 " %08" PRIx64 " %" PRIu64 "\n", s[i]->insn, s[i]->lowest, s[i]->count);
        }
    }
    fprintf(f, "end\n");
    fclose(f);
    free(t);
    free(s);
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    int i;
    if (strcmp(info->target_name, "arm") != 0) {
        fprintf(stderr, "hil_coverage: built for the arm target, not %s\n", info->target_name);
        return -1;
    }
    for (i = 0; i < argc; i++) {
        if (strncmp(argv[i], "out=", 4) == 0 && argv[i][4]) {
            free(out_path);
            out_path = strdup(argv[i] + 4);
        } else {
            fprintf(stderr, "hil_coverage: unknown argument '%s' (takes out=FILE)\n", argv[i]);
            return -1;
        }
    }
    if (!out_path) {
        fprintf(stderr, "hil_coverage: needs out=FILE\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
