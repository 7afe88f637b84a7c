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
 * Call paths (the profile's stacks): a shadow call stack driven by how each TB ends.
 *  - BL and BLX Rm (A6.7.13/14) call: the next TB is the callee, the return address is the
 *    TB's end;
 *  - BX Rm and POP {..,PC} (A6.7.15, A6.7.49) may return (MOV PC,Rm is libgcc's jump table,
 *    a jump, not a return): the frame whose
 *    return address the next TB starts at is popped (with the frames above it); a BX that
 *    lands elsewhere (a tail call through a register) changes no frame; a call to a switch
 *    helper (jumps=: GCC's __gnu_thumb1_case_*, which return past their table to a computed
 *    case, not to the return address) is popped by its own return, wherever it lands;
 *  - a TB that starts at an exception handler (handlers=: the vector table's entries, given
 *    by the harness) and is not the static successor of the TB before it is an exception
 *    entry (B1.5.6): a frame of its own that keeps the TB before it; the handler level's
 *    return is the exception return, after which the next TB is judged as the successor of
 *    the interrupted TB (so a call whose callee had not started yet still pushes; tail-chained
 *    handlers each get a frame);
 *  - a TB at the reset handler (reset=) that is not its predecessor's static successor is a reset:
 *    every frame but the reset path's goes, and a focus activation it cuts short is abandoned.
 * Per call path and TB: executions; per call path: the lowest SP-relative store made while it
 * was the innermost (its measured stack depth). With focus=ADDR, each activation of the
 * function at ADDR (from its entry to its return, its callees and the interrupts taken inside
 * included) is counted apart and the one with the most instructions is kept: the worst period.
 *
 * Arguments: out=FILE (required): written at exit, sorted by address, so the same run
 * gives the same file; handlers=HEX:HEX:... (exception entries); reset=HEX; jumps=HEX:... (switch helpers);
 * focus=HEX; until=HEX (with focus:
 * an activation runs from focus's entry to the next entry of the function at until, a period
 * that two calls mark, such as begin_period ... end_period).
 */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qemu-plugin.h>

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

enum tb_end { END_OTHER, END_COND_BRANCH };
enum tb_flow { FLOW_NEXT, FLOW_BRANCH, FLOW_CALL, FLOW_RETURN };  /* how the TB leaves (call paths) */

struct node;
struct path_count;

struct tb_rec {
    uint64_t start, end;           /* guest addresses: [start, end) */
    uint64_t execs;
    enum tb_end kind;
    uint64_t branch, target, next; /* a conditional branch: its address, target, fall-through */
    uint64_t taken, not_taken, unresolved;
    enum tb_flow flow;
    uint64_t static_next;          /* FLOW_NEXT/FLOW_CALL/FLOW_BRANCH: the successor known from the code (0: none) */
    uint64_t n_insns;
    struct path_count *last;       /* the call path this TB ran in last (a cache) */
    struct tb_rec *chain;
};

/* A call path: the frames from the reset entry to one function (or exception handler). */
struct node {
    uint32_t id;
    struct node *parent, *child, *sibling;
    uint64_t entry;
    char kind;                     /* r reset, c call, x exception */
    uint64_t lowest;               /* lowest SP-relative store while innermost; UINT64_MAX: none */
};

/* Executions of one TB in one call path; cur/epoch: in the running focus activation. */
struct path_count {
    struct node *node;
    struct tb_rec *tb;
    uint64_t execs, cur, epoch, worst;
    struct path_count *chain, *all;
};

struct frame {
    struct node *node;
    uint64_t ret;                  /* a call's return address; 0 for an exception */
    int jump;                      /* a call to a switch helper: its return pops it */
    struct tb_rec *interrupted;    /* an exception's: the TB before it */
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

#define MAX_DEPTH 128u
#define MAX_HANDLERS 64u
static uint64_t handlers[MAX_HANDLERS], jumps[MAX_HANDLERS];
static unsigned n_handlers, n_jumps;
static uint64_t focus;             /* 0: none */
static uint64_t reset_entry;       /* the reset vector's handler: a reset starts the call paths anew */
static uint64_t resets, abandoned; /* resets seen; focus activations a reset cut short (not judged) */
static struct frame frames[MAX_DEPTH];
static unsigned depth;             /* frames[0] is the reset path, never popped */
static uint64_t phantom;           /* frames pushed beyond MAX_DEPTH, popped first */
static struct tb_rec *flow_prev;   /* the TB before, for the call paths */
static struct node **node_list;
static uint32_t n_nodes, node_cap;
static struct path_count *counts[BUCKETS];
static struct path_count *counts_all;
static uint64_t unmatched_returns, overflows, exceptions;
static uint64_t until;             /* with focus: an activation ends at this entry, not at focus's return */
static int active;                 /* a focus activation is running */
static unsigned focus_depth;       /* without until: the frames index of the running activation */
static uint64_t epoch, activations, cur_insns, worst_insns, worst_epoch;

/* calloc that ends the run rather than continue with a lost record */
static void *zalloc(size_t size)
{
    void *p = calloc(1, size);
    if (!p) {
        abort();
    }
    return p;
}

static unsigned bucket(uint64_t a) { return (unsigned)((a >> 1) * 2654435761u) % BUCKETS; }

static uint16_t halfword(const void *p)
{
    const uint8_t *b = p;
    return (uint16_t)(b[0] | (b[1] << 8)); /* little-endian instruction stream (A3.3.1) */
}

static int listed(const uint64_t *list, unsigned n, uint64_t a)
{
    unsigned i;
    for (i = 0; i < n; i++) {
        if (list[i] == a) {
            return 1;
        }
    }
    return 0;
}

static struct node *node_new(struct node *parent, uint64_t entry, char kind)
{
    struct node *n = zalloc(sizeof *n);
    n->id = n_nodes++;
    n->parent = parent;
    n->entry = entry;
    n->kind = kind;
    n->lowest = UINT64_MAX;
    if (parent) {
        n->sibling = parent->child;
        parent->child = n;
    }
    if (n_nodes > node_cap) {      /* kept in creation order (the run's order) for the output */
        node_cap = node_cap ? 2 * node_cap : 256;
        node_list = realloc(node_list, node_cap * sizeof *node_list);
        if (!node_list) {
            abort();
        }
    }
    node_list[n->id] = n;
    return n;
}

static struct node *child_of(struct node *parent, uint64_t entry, char kind)
{
    struct node *c;
    for (c = parent->child; c; c = c->sibling) {
        if (c->entry == entry && c->kind == kind) {
            return c;
        }
    }
    return node_new(parent, entry, kind);
}

static void activation_end(void)
{
    struct path_count *p;
    activations++;
    if (cur_insns > worst_insns) {
        worst_insns = cur_insns;
        worst_epoch = epoch;
        for (p = counts_all; p; p = p->all) {
            p->worst = p->epoch == worst_epoch ? p->cur : 0;
        }
    }
    focus_depth = 0;
    active = 0;
}

static void push(uint64_t entry, char kind, uint64_t ret, struct tb_rec *interrupted)
{
    if (depth >= MAX_DEPTH) {
        phantom++;
        overflows++;
        return;
    }
    frames[depth].node = child_of(frames[depth - 1].node, entry, kind);
    frames[depth].ret = ret;
    frames[depth].interrupted = interrupted;
    frames[depth].jump = kind == 'c' && listed(jumps, n_jumps, entry);
    if (focus && entry == focus && !active) {
        active = 1;
        focus_depth = until ? 0 : depth;
        epoch++;
        cur_insns = 0;
    }
    depth++;
}

static void pop_to(unsigned d)     /* keeps frames[0, d) */
{
    if (active && !until && d <= focus_depth) {
        activation_end();
    }
    depth = d;
}

/* The TB that runs after `p`: the frames it pushes or pops. */
static void flow(struct tb_rec *p, struct tb_rec *r)
{
    unsigned d;
    if (!p) {
        return;
    }
    if (phantom) {                 /* beyond the depth kept: only calls and returns are counted */
        if (p->flow == FLOW_CALL) {
            phantom++;
        } else if (p->flow == FLOW_RETURN) {
            phantom--;
        }
        return;
    }
    if (reset_entry && r->start == reset_entry && !(p->flow != FLOW_RETURN && p->static_next == r->start)) {
        resets++;                  /* a reset (NRST, a watchdog, SYSRESETREQ): no frame survives it */
        if (active) {
            abandoned++;
            active = 0;
            focus_depth = 0;
        }
        depth = 1;
        phantom = 0;
        return;
    }
    if (listed(handlers, n_handlers, r->start) && !(p->flow != FLOW_RETURN && p->static_next == r->start)) {
        exceptions++;
        push(r->start, 'x', 0, p);
        return;
    }
    if (p->flow == FLOW_CALL) {
        push(r->start, 'c', p->end, NULL);
        return;
    }
    if (p->flow != FLOW_RETURN) {
        return;
    }
    if (depth > 1 && frames[depth - 1].jump) {
        pop_to(depth - 1);
        return;
    }
    for (d = depth; d > 1; d--) {
        struct frame *f = &frames[d - 1];
        if (f->ret == 0) {         /* an exception frame: its handler level returns from it */
            if (d == depth) {
                struct tb_rec *before = f->interrupted;
                pop_to(d - 1);
                flow(before, r);
                return;
            }
            break;
        }
        if (f->ret == r->start) {
            pop_to(d - 1);
            return;
        }
    }
    unmatched_returns++;
}

static void paths_exec(struct tb_rec *r)
{
    struct path_count *c;
    struct node *n;
    unsigned b;
    if (depth == 0) {              /* the first TB: the reset path */
        frames[0].node = node_new(NULL, r->start, 'r');
        depth = 1;
    } else {
        flow(flow_prev, r);
    }
    flow_prev = r;
    if (active && until && r->start == until) {
        activation_end();
    }
    n = frames[depth - 1].node;
    c = r->last;
    if (!c || c->node != n) {
        b = (unsigned)((r->start >> 1) * 2654435761u + n->id * 40503u) % BUCKETS;
        for (c = counts[b]; c; c = c->chain) {
            if (c->node == n && c->tb == r) {
                break;
            }
        }
        if (!c) {
            c = zalloc(sizeof *c);
            c->node = n;
            c->tb = r;
            c->chain = counts[b];
            counts[b] = c;
            c->all = counts_all;
            counts_all = c;
        }
        r->last = c;
    }
    c->execs++;
    if (active) {
        if (c->epoch != epoch) {
            c->epoch = epoch;
            c->cur = 0;
        }
        c->cur++;
        cur_insns += r->n_insns;
    }
}

/*
 * The run's end: hil's session calls this (in QEMU's process, from the bridge's timer
 * callback at the end's virtual time) before it asks QEMU to shut down. What the guest runs
 * until QEMU's main loop acts on that request depends on wall time; not counting it keeps a
 * case's coverage the same on every run.
 */
static int stopped;
QEMU_PLUGIN_EXPORT void hil_coverage_stop(void);
QEMU_PLUGIN_EXPORT void hil_coverage_stop(void) { stopped = 1; }

static void tb_exec(unsigned int vcpu, void *udata)
{
    struct tb_rec *r = udata;
    struct tb_rec *p = previous;
    (void)vcpu;
    if (stopped) {
        return;
    }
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
    paths_exec(r);
}

static void sp_store(unsigned int vcpu, qemu_plugin_meminfo_t info, uint64_t vaddr, void *udata)
{
    struct store_rec *s = udata;
    (void)vcpu;
    (void)info;
    if (stopped) {
        return;
    }
    s->count++;
    if (vaddr < s->lowest) {
        s->lowest = vaddr;
    }
    if (depth && !phantom && vaddr < frames[depth - 1].node->lowest) {
        frames[depth - 1].node->lowest = vaddr;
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
    r = zalloc(sizeof *r);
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
    s = zalloc(sizeof *s);
    s->insn = insn;
    s->lowest = UINT64_MAX;
    s->chain = stores[b];
    stores[b] = s;
    n_stores++;
    return s;
}

/* How a TB's last instruction leaves it (ARMv6-M ARM A5.2, A6.7). */
static void classify_flow(struct tb_rec *r, struct qemu_plugin_insn *last)
{
    uint64_t at = qemu_plugin_insn_vaddr(last);
    const uint8_t *b = qemu_plugin_insn_data(last);
    uint16_t hw = halfword(b);
    r->flow = FLOW_NEXT;
    r->static_next = r->end;
    if (qemu_plugin_insn_size(last) == 4) {
        uint16_t hw2 = halfword(b + 2);
        if ((hw & 0xF800u) == 0xF000u && (hw2 & 0xD000u) == 0xD000u) {  /* BL T1 */
            uint32_t s = (hw >> 10) & 1u, j1 = (hw2 >> 13) & 1u, j2 = (hw2 >> 11) & 1u;
            uint32_t i1 = !(j1 ^ s), i2 = !(j2 ^ s);
            uint32_t imm = (s << 24) | (i1 << 23) | (i2 << 22) | ((hw & 0x3FFu) << 12) | ((hw2 & 0x7FFu) << 1);
            int32_t off = (int32_t)(imm << 7) >> 7;                         /* sign-extend 25 bits */
            r->flow = FLOW_CALL;
            r->static_next = at + 4 + (uint64_t)(int64_t)off;
        }
        return;
    }
    if ((hw & 0xFF87u) == 0x4780u) {                                       /* BLX Rm */
        r->flow = FLOW_CALL;
        r->static_next = 0;
    } else if ((hw & 0xFF87u) == 0x4700u || (hw & 0xFF00u) == 0xBD00u) {   /* BX Rm, POP {..,PC} */
        r->flow = FLOW_RETURN;
        r->static_next = 0;
    } else if ((hw & 0xFF87u) == 0x4687u) {                                /* MOV PC, Rm: a computed jump */
        r->flow = FLOW_BRANCH;
        r->static_next = 0;
    } else if ((hw & 0xF800u) == 0xE000u) {                                /* B T2 */
        r->flow = FLOW_BRANCH;
        r->static_next = at + 4 + (uint64_t)(int64_t)((int32_t)((uint32_t)(hw & 0x7FFu) << 21) >> 20);
    } else if ((hw & 0xF000u) == 0xD000u && ((hw >> 8) & 0xFu) < 0xEu) {  /* B<cond>: two successors */
        r->flow = FLOW_BRANCH;
        r->static_next = 0;
    }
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
    r->n_insns = n;
    classify_flow(r, last);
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

static int by_count(const void *a, const void *b)
{
    const struct path_count *x = *(struct path_count *const *)a, *y = *(struct path_count *const *)b;
    if (x->node->id != y->node->id) {
        return x->node->id < y->node->id ? -1 : 1;
    }
    if (x->tb->start != y->tb->start) {
        return x->tb->start < y->tb->start ? -1 : 1;
    }
    return x->tb->end < y->tb->end ? -1 : x->tb->end > y->tb->end;
}

/* cn ID PARENT ENTRY KIND LOWEST; cp NODE START END EXECS WORST; cw FOCUS ACTIVATIONS WORST_INSNS;
 * cs UNMATCHED_RETURNS OVERFLOWS EXCEPTIONS RESETS ABANDONED */
static void write_paths(FILE *f)
{
    size_t n = 0, i;
    struct path_count *c, **v;
    if (active) {                  /* an activation still running at exit counts as one */
        activation_end();
    }
    for (i = 0; i < n_nodes; i++) {
        struct node *d = node_list[i];
        fprintf(f, "cn %" PRIu32 " %" PRIu32 " %08" PRIx64 " %c ", d->id, d->parent ? d->parent->id : d->id, d->entry, d->kind);
        if (d->lowest == UINT64_MAX) {
            fprintf(f, "-\n");
        } else {
            fprintf(f, "%08" PRIx64 "\n", d->lowest);
        }
    }
    for (c = counts_all; c; c = c->all) {
        n++;
    }
    v = calloc(n + 1, sizeof *v);
    if (!v) {
        abort();
    }
    n = 0;
    for (c = counts_all; c; c = c->all) {
        v[n++] = c;
    }
    qsort(v, n, sizeof *v, by_count);
    for (i = 0; i < n; i++) {
        fprintf(f, "cp %" PRIu32 " %08" PRIx64 " %08" PRIx64 " %" PRIu64 " %" PRIu64 "\n", v[i]->node->id, v[i]->tb->start,
                v[i]->tb->end, v[i]->execs, v[i]->worst);
    }
    free(v);
    if (focus) {
        fprintf(f, "cw %08" PRIx64 " %" PRIu64 " %" PRIu64 "\n", focus, activations, worst_insns);
    }
    fprintf(f, "cs %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 "\n", unmatched_returns, overflows, exceptions,
            resets, abandoned);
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
    fprintf(f, "hil-coverage 2\n");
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
    write_paths(f);
    fprintf(f, "end\n");
    fclose(f);
    free(t);
    free(s);
}

/* HEX: one non-zero address (the Thumb bit cleared). */
static int address_arg(const char *p, uint64_t *out, const char *what)
{
    char *end;
    *out = strtoull(p, &end, 16) & ~1ull;
    if (end == p || *end || !*out) {
        fprintf(stderr, "hil_coverage: %s= takes a non-zero hex address\n", what);
        return 0;
    }
    return 1;
}

/* HEX:HEX:...: at most MAX_HANDLERS addresses (the Thumb bit cleared). */
static int address_list(const char *p, uint64_t *list, unsigned *n, const char *what)
{
    while (*p) {
        char *end;
        uint64_t a = strtoull(p, &end, 16);
        if (end == p || (*end && *end != ':') || *n == MAX_HANDLERS) {
            fprintf(stderr, "hil_coverage: %s= takes at most %u hex addresses split by ':'\n", what, MAX_HANDLERS);
            return 0;
        }
        list[(*n)++] = a & ~1ull;
        p = *end ? end + 1 : end;
    }
    return 1;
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
        } else if (strncmp(argv[i], "handlers=", 9) == 0) {
            if (!address_list(argv[i] + 9, handlers, &n_handlers, "handlers")) {
                return -1;
            }
        } else if (strncmp(argv[i], "jumps=", 6) == 0) {
            if (!address_list(argv[i] + 6, jumps, &n_jumps, "jumps")) {
                return -1;
            }
        } else if (strncmp(argv[i], "reset=", 6) == 0) {
            if (!address_arg(argv[i] + 6, &reset_entry, "reset")) {
                return -1;
            }
        } else if (strncmp(argv[i], "until=", 6) == 0) {
            if (!address_arg(argv[i] + 6, &until, "until")) {
                return -1;
            }
        } else if (strncmp(argv[i], "focus=", 6) == 0) {
            if (!address_arg(argv[i] + 6, &focus, "focus")) {
                return -1;
            }
        } else {
            fprintf(stderr, "hil_coverage: unknown argument '%s' (takes out=FILE, handlers=HEX:..., reset=HEX, jumps=HEX:..., focus=HEX, until=HEX)\n", argv[i]);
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
