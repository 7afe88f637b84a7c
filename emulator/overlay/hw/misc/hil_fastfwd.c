/* SPDX-License-Identifier: GPL-2.0-or-later */
/*
 * hil-fastfwd: exact fast-forward of polling loops (hypersimulation) for the hil-bridge
 * machine.  At the end of each instruction-count chunk (accel/tcg/cpu-exec.c, patches/0010)
 * the code at the PC is run, one iteration, by a small ARMv6-M Thumb interpreter on a copy
 * of the registers.  It proves a fixed point when the iteration
 *   - comes back to the same PC with the same r0-r15 and NZCV,
 *   - stores nothing that changes memory (a store of the value memory holds is no change),
 *   - loads only from RAM/flash (which nothing but a handler or a DMA, both after an event,
 *     can change while the loop runs) or bridge registers the peripherals library declares
 *     stable until a time (hil_library.peek_stable),
 *   - executes nothing else: no MMIO store, no system register, no WFI/WFE/SVC/BKPT/CPS,
 *     no exception return, nothing the interpreter does not know (it then gives up).
 * Then every further iteration does exactly the same, so whole iterations up to the next
 * timer deadline (the budget) and before the earliest `stable until` are counted as
 * executed without running them: the instruction count, virtual time and CPU state are what
 * running them would give.  The stable reads they contain are reported to the library
 * (reads_skipped) so its counted findings stay exact.
 * Off with -global hil-bridge.fast-forward=off, and whenever a debugger has a breakpoint,
 * a watchpoint or single-steps, or a TCG plugin is loaded (it would miss the instructions).
 */
#include "qemu/osdep.h"
#include "qemu/timer.h"
#include "qemu/rcu.h"
#include "qemu/plugin.h"
#include "hw/core/cpu.h"
#include "exec/exec-all.h"
#include "exec/memory.h"
#include "exec/address-spaces.h"
#include "sysemu/cpu-timers.h"
#include "cpu.h"
#include "exec/hil_fastfwd.h"
#include "hw/misc/hil_bridge.h"
#include "hw/misc/hil_fastfwd.h"

enum {
    kMaxIterationInsns = 1024, /* a longer iteration is not a polling loop worth proving */
    kMaxReads = 16,            /* distinct stable bridge reads in one iteration */
    kFirstChunk = 16,          /* instructions after an event before the first look */
    kMaxChunk = 0xffff,        /* the decrementer's own chunk: the look's cost halves each miss */
};

typedef struct FfRead {
    uint32_t addr, pc;
    unsigned size;
    unsigned times;  /* in one iteration */
} FfRead;

typedef struct FfRun {
    CPUState *cs;
    HilBridgeState *bridge;
    AddressSpace *as;
    uint32_t r[16];
    uint32_t n, z, c, v;
    int64_t stable_until;      /* the earliest end of a stable bridge read's value */
    FfRead reads[kMaxReads];
    int nreads;
} FfRun;

static struct {
    HilBridgeState *bridge;
    int64_t chunk;             /* the next look, in instructions */
    uint64_t skips, skipped, looks;
    char *stats_path;
} ff;

/* ---- memory ---- */

/* Guest RAM or ROM-device (flash) bytes at addr, NULL for anything else (MMIO, unmapped). */
static const uint8_t *ff_ram(FfRun *f, uint32_t addr, unsigned size, bool write)
{
    hwaddr xlat, len = size;
    MemoryRegion *mr = address_space_translate(f->as, addr, &xlat, &len, write, MEMTXATTRS_UNSPECIFIED);
    if (len < size) {
        return NULL;
    }
    if (memory_region_is_ram(mr) && !(write && mr->readonly)) {
        return (const uint8_t *)memory_region_get_ram_ptr(mr) + xlat;
    }
    if (!write && memory_region_is_romd(mr)) {
        return (const uint8_t *)memory_region_get_ram_ptr(mr) + xlat;
    }
    return NULL;
}

static uint32_t ff_le(const uint8_t *p, unsigned size)
{
    return size == 1 ? p[0] : size == 2 ? lduw_le_p(p) : ldl_le_p(p);
}

static bool ff_load(FfRun *f, uint32_t addr, unsigned size, uint32_t pc, uint32_t *value)
{
    if (addr & (size - 1)) {
        return false;  /* ARMv6-M: an unaligned access faults */
    }
    const uint8_t *p = ff_ram(f, addr, size, false);
    if (p) {
        *value = ff_le(p, size);
        return true;
    }
    int64_t until = 0;
    if (!hil_bridge_peek_stable(f->bridge, addr, size, pc, value, &until)) {
        return false;
    }
    f->stable_until = MIN(f->stable_until, until);
    for (int i = 0; i < f->nreads; i++) {
        if (f->reads[i].addr == addr && f->reads[i].pc == pc && f->reads[i].size == size) {
            f->reads[i].times++;
            return true;
        }
    }
    if (f->nreads == kMaxReads) {
        return false;
    }
    f->reads[f->nreads++] = (FfRead){ addr, pc, size, 1 };
    return true;
}

/* A store is no change only to RAM that already holds the value. */
static bool ff_store(FfRun *f, uint32_t addr, unsigned size, uint32_t value)
{
    if (addr & (size - 1)) {
        return false;
    }
    const uint8_t *p = ff_ram(f, addr, size, true);
    uint32_t mask = size == 4 ? 0xffffffffu : (1u << (8 * size)) - 1u;
    return p && ff_le(p, size) == (value & mask);
}

/* ---- the ARMv6-M Thumb subset (ARMv6-M ARM A5, A6.7) ---- */

static uint32_t ff_add(FfRun *f, uint32_t a, uint32_t b, uint32_t carry, bool flags)
{
    uint64_t u = (uint64_t)a + b + carry;
    int64_t s = (int64_t)(int32_t)a + (int32_t)b + carry;
    uint32_t r = (uint32_t)u;
    if (flags) {
        f->n = r >> 31;
        f->z = r == 0;
        f->c = (uint32_t)(u >> 32) & 1u;
        f->v = (int64_t)(int32_t)r != s;
    }
    return r;
}

static uint32_t ff_nz(FfRun *f, uint32_t r)
{
    f->n = r >> 31;
    f->z = r == 0;
    return r;
}

/* Shift by an amount as a register gives it (0..255): kind 0 LSL, 1 LSR, 2 ASR, 3 ROR. */
static uint32_t ff_shift(FfRun *f, unsigned kind, uint32_t v, unsigned amt)
{
    if (amt == 0) {
        return v;
    }
    switch (kind) {
    case 0:
        f->c = amt < 32 ? (v >> (32 - amt)) & 1u : amt == 32 ? v & 1u : 0;
        return amt < 32 ? v << amt : 0;
    case 1:
        f->c = amt < 32 ? (v >> (amt - 1)) & 1u : amt == 32 ? v >> 31 : 0;
        return amt < 32 ? v >> amt : 0;
    case 2:
        if (amt >= 32) {
            f->c = v >> 31;
            return f->c ? 0xffffffffu : 0;
        }
        f->c = (v >> (amt - 1)) & 1u;
        return (uint32_t)((int32_t)v >> amt);
    default: {
        unsigned k = amt & 31u;
        uint32_t r = k ? (v >> k) | (v << (32 - k)) : v;
        f->c = r >> 31;
        return r;
    }
    }
}

static bool ff_cond(FfRun *f, unsigned cond)
{
    bool r;
    switch (cond >> 1) {
    case 0: r = f->z; break;
    case 1: r = f->c; break;
    case 2: r = f->n; break;
    case 3: r = f->v; break;
    case 4: r = f->c && !f->z; break;
    case 5: r = f->n == f->v; break;
    case 6: r = !f->z && f->n == f->v; break;
    default: return false;  /* 14: UDF, 15: SVC (not conditions) */
    }
    return (cond & 1) ? !r : r;
}

/* A branch target from a register (BX, BLX, POP {PC}, MOV/ADD PC): Thumb code only. */
static bool ff_branch_to(FfRun *f, uint32_t target, bool interworking)
{
    if (interworking && !(target & 1u)) {
        return false;  /* would fault: ARMv6-M has no ARM state */
    }
    if (target >= 0xf0000000u) {
        return false;  /* EXC_RETURN: an exception return */
    }
    f->r[15] = target & ~1u;
    return true;
}

static void ff_set(FfRun *f, unsigned rd, uint32_t v)
{
    f->r[rd] = rd == 13 ? v & ~3u : v;
}

/* One instruction at r[15]; false: not provably free of effects, give up. */
static bool ff_step(FfRun *f)
{
    uint32_t pc = f->r[15], op, v;
    const uint8_t *code = ff_ram(f, pc, 4, false);
    if (!code || (pc & 1u)) {
        return false;  /* code from anywhere but RAM or flash: no */
    }
    op = lduw_le_p(code);
    uint32_t pcv = pc + 4;  /* PC as an operand */
    uint32_t next = pc + 2;
    unsigned rd = op & 7u, rn = (op >> 3) & 7u, rm = (op >> 6) & 7u;
    switch (op >> 11) {
    case 0x00: case 0x01: case 0x02: {  /* LSLS/LSRS/ASRS #imm5 */
        unsigned imm = (op >> 6) & 31u, kind = op >> 11;
        if (kind && imm == 0) {
            imm = 32;
        }
        ff_set(f, rd, ff_nz(f, ff_shift(f, kind, f->r[rn], imm)));
        break;
    }
    case 0x03: {  /* ADDS/SUBS register or #imm3 */
        uint32_t b = (op & 0x0400) ? rm : f->r[rm];
        bool sub = op & 0x0200;
        ff_set(f, rd, ff_add(f, f->r[rn], sub ? ~b : b, sub, true));
        break;
    }
    case 0x04: ff_set(f, (op >> 8) & 7u, ff_nz(f, op & 0xffu)); break;  /* MOVS #imm8 */
    case 0x05: ff_add(f, f->r[(op >> 8) & 7u], ~(op & 0xffu), 1, true); break;  /* CMP #imm8 */
    case 0x06: case 0x07: {  /* ADDS/SUBS #imm8 */
        unsigned r = (op >> 8) & 7u;
        bool sub = (op >> 11) == 0x07;
        ff_set(f, r, ff_add(f, f->r[r], sub ? ~(op & 0xffu) : (op & 0xffu), sub, true));
        break;
    }
    case 0x08:
        if (!(op & 0x0400)) {  /* data processing, register */
            uint32_t a = f->r[rd], b = f->r[rn];
            switch ((op >> 6) & 15u) {
            case 0: ff_set(f, rd, ff_nz(f, a & b)); break;
            case 1: ff_set(f, rd, ff_nz(f, a ^ b)); break;
            case 2: ff_set(f, rd, ff_nz(f, ff_shift(f, 0, a, b & 0xffu))); break;
            case 3: ff_set(f, rd, ff_nz(f, ff_shift(f, 1, a, b & 0xffu))); break;
            case 4: ff_set(f, rd, ff_nz(f, ff_shift(f, 2, a, b & 0xffu))); break;
            case 5: ff_set(f, rd, ff_add(f, a, b, f->c, true)); break;
            case 6: ff_set(f, rd, ff_add(f, a, ~b, f->c, true)); break;
            case 7: ff_set(f, rd, ff_nz(f, ff_shift(f, 3, a, b & 0xffu))); break;
            case 8: ff_nz(f, a & b); break;
            case 9: ff_set(f, rd, ff_add(f, 0, ~b, 1, true)); break;  /* RSBS #0 */
            case 10: ff_add(f, a, ~b, 1, true); break;
            case 11: ff_add(f, a, b, 0, true); break;
            case 12: ff_set(f, rd, ff_nz(f, a | b)); break;
            case 13: ff_set(f, rd, ff_nz(f, a * b)); break;  /* MULS: C, V unchanged */
            case 14: ff_set(f, rd, ff_nz(f, a & ~b)); break;
            default: ff_set(f, rd, ff_nz(f, ~b)); break;
            }
            break;
        } else {  /* special data processing, BX, BLX */
            unsigned d = (op & 7u) | ((op >> 4) & 8u), m = (op >> 3) & 15u;
            uint32_t mv = m == 15 ? pcv : f->r[m];
            switch ((op >> 8) & 3u) {
            case 0:  /* ADD Rd, Rm */
                v = (d == 15 ? pcv : f->r[d]) + mv;
                if (d == 15) {
                    return ff_branch_to(f, v, false);
                }
                ff_set(f, d, v);
                break;
            case 1: ff_add(f, d == 15 ? pcv : f->r[d], ~mv, 1, true); break;  /* CMP */
            case 2:  /* MOV Rd, Rm */
                if (d == 15) {
                    return ff_branch_to(f, mv, false);
                }
                ff_set(f, d, mv);
                break;
            default:  /* BX / BLX */
                if (op & 0x80u) {
                    f->r[14] = next | 1u;
                }
                return ff_branch_to(f, mv, true);
            }
        }
        break;
    case 0x09:  /* LDR Rt, [PC, #imm8] */
        if (!ff_load(f, (pcv & ~3u) + ((op & 0xffu) << 2), 4, pc, &v)) {
            return false;
        }
        f->r[(op >> 8) & 7u] = v;
        break;
    case 0x0a: case 0x0b: {  /* load/store, register offset */
        uint32_t a = f->r[rn] + f->r[rm];
        static const uint8_t sizes[8] = { 4, 2, 1, 1, 4, 2, 1, 2 };
        unsigned k = (op >> 9) & 7u, sz = sizes[k];
        if (k < 3) {
            if (!ff_store(f, a, sz, f->r[rd])) {
                return false;
            }
            break;
        }
        if (!ff_load(f, a, sz, pc, &v)) {
            return false;
        }
        f->r[rd] = k == 3 ? (uint32_t)(int8_t)v : k == 7 ? (uint32_t)(int16_t)v : v;
        break;
    }
    case 0x0c: case 0x0d: case 0x0e: case 0x0f: case 0x10: case 0x11: {  /* #imm5 forms */
        unsigned k = op >> 11, sz = k <= 0x0d ? 4 : k <= 0x0f ? 1 : 2;
        uint32_t a = f->r[rn] + ((op >> 6) & 31u) * sz;
        if (!(k & 1)) {
            if (!ff_store(f, a, sz, f->r[rd])) {
                return false;
            }
        } else {
            if (!ff_load(f, a, sz, pc, &v)) {
                return false;
            }
            f->r[rd] = v;
        }
        break;
    }
    case 0x12: case 0x13: {  /* STR/LDR Rt, [SP, #imm8] */
        uint32_t a = f->r[13] + ((op & 0xffu) << 2);
        unsigned t = (op >> 8) & 7u;
        if ((op >> 11) == 0x12) {
            if (!ff_store(f, a, 4, f->r[t])) {
                return false;
            }
        } else {
            if (!ff_load(f, a, 4, pc, &v)) {
                return false;
            }
            f->r[t] = v;
        }
        break;
    }
    case 0x14: f->r[(op >> 8) & 7u] = (pcv & ~3u) + ((op & 0xffu) << 2); break;  /* ADR */
    case 0x15: f->r[(op >> 8) & 7u] = f->r[13] + ((op & 0xffu) << 2); break;     /* ADD Rd, SP, #imm */
    case 0x16: case 0x17:
        if ((op & 0xff00u) == 0xb000u) {  /* ADD/SUB SP, #imm7 */
            uint32_t imm = (op & 0x7fu) << 2;
            ff_set(f, 13, (op & 0x80u) ? f->r[13] - imm : f->r[13] + imm);
        } else if ((op & 0xff00u) == 0xb200u) {  /* SXTH, SXTB, UXTH, UXTB */
            uint32_t m = f->r[rn];
            switch ((op >> 6) & 3u) {
            case 0: f->r[rd] = (uint32_t)(int16_t)m; break;
            case 1: f->r[rd] = (uint32_t)(int8_t)m; break;
            case 2: f->r[rd] = m & 0xffffu; break;
            default: f->r[rd] = m & 0xffu; break;
            }
        } else if ((op & 0xfe00u) == 0xb400u) {  /* PUSH {rlist, LR} */
            unsigned list = (op & 0xffu) | ((op & 0x100u) << 6);
            uint32_t a = f->r[13] - 4u * ctpop32(list);
            for (unsigned i = 0; i < 16; i++) {
                if ((list >> i) & 1u) {
                    if (!ff_store(f, a, 4, f->r[i])) {
                        return false;
                    }
                    a += 4;
                }
            }
            f->r[13] -= 4u * ctpop32(list);
        } else if ((op & 0xfe00u) == 0xbc00u) {  /* POP {rlist, PC} */
            unsigned list = op & 0xffu;
            uint32_t a = f->r[13], vals[9];
            unsigned k = 0;
            for (unsigned i = 0; i < 8; i++) {
                if ((list >> i) & 1u) {
                    if (!ff_load(f, a, 4, pc, &vals[k++])) {
                        return false;
                    }
                    a += 4;
                }
            }
            uint32_t newpc = 0;
            if ((op & 0x100u) && !ff_load(f, a, 4, pc, &newpc)) {
                return false;
            }
            k = 0;
            for (unsigned i = 0; i < 8; i++) {
                if ((list >> i) & 1u) {
                    f->r[i] = vals[k++];
                }
            }
            f->r[13] += 4u * (ctpop32(list) + ((op & 0x100u) ? 1u : 0u));
            if (op & 0x100u) {
                return ff_branch_to(f, newpc, true);
            }
        } else if ((op & 0xff00u) == 0xba00u && ((op >> 6) & 3u) != 2u) {  /* REV, REV16, REVSH */
            uint32_t m = f->r[rn];
            switch ((op >> 6) & 3u) {
            case 0: f->r[rd] = bswap32(m); break;
            case 1: f->r[rd] = ((m & 0x00ff00ffu) << 8) | ((m >> 8) & 0x00ff00ffu); break;
            default: f->r[rd] = (uint32_t)(int16_t)(((m & 0xffu) << 8) | ((m >> 8) & 0xffu)); break;
            }
        } else if (op == 0xbf00u || op == 0xbf10u) {  /* NOP, YIELD */
        } else {
            return false;  /* CPS, BKPT, WFE, WFI, SEV, reserved */
        }
        break;
    case 0x18: case 0x19: {  /* STM/LDM Rn!, {rlist} */
        unsigned base = (op >> 8) & 7u, list = op & 0xffu;
        uint32_t a = f->r[base], vals[8];
        unsigned k = 0;
        if (list == 0) {
            return false;
        }
        for (unsigned i = 0; i < 8; i++) {
            if ((list >> i) & 1u) {
                if ((op >> 11) == 0x18) {
                    if (!ff_store(f, a, 4, f->r[i])) {
                        return false;
                    }
                } else if (!ff_load(f, a, 4, pc, &vals[k++])) {
                    return false;
                }
                a += 4;
            }
        }
        if ((op >> 11) == 0x19) {
            k = 0;
            for (unsigned i = 0; i < 8; i++) {
                if ((list >> i) & 1u) {
                    f->r[i] = vals[k++];
                }
            }
            if (!((list >> base) & 1u)) {
                f->r[base] = a;
            }
        } else {
            f->r[base] = a;
        }
        break;
    }
    case 0x1a: case 0x1b: {  /* B<cond>, UDF, SVC */
        unsigned cond = (op >> 8) & 15u;
        if (cond >= 14) {
            return false;
        }
        if (ff_cond(f, cond)) {
            next = pcv + ((uint32_t)(int8_t)(op & 0xffu) << 1);
        }
        break;
    }
    case 0x1c: next = pcv + ((uint32_t)((int32_t)(op << 21) >> 20)); break;  /* B */
    case 0x1e: {  /* BL; the barriers DSB, DMB, ISB */
        uint32_t op2 = lduw_le_p(code + 2);
        if ((op2 & 0xd000u) == 0xd000u) {
            uint32_t s = (op >> 10) & 1u, j1 = (op2 >> 13) & 1u, j2 = (op2 >> 11) & 1u;
            uint32_t i1 = !(j1 ^ s), i2 = !(j2 ^ s);
            uint32_t imm = (s << 24) | (i1 << 23) | (i2 << 22) | ((op & 0x3ffu) << 12) | ((op2 & 0x7ffu) << 1);
            int32_t off = (int32_t)(imm << 7) >> 7;
            f->r[14] = (pc + 4) | 1u;
            next = pc + 4 + (uint32_t)off;
        } else if (op == 0xf3bfu && (op2 & 0xff00u) == 0x8f00u && ((op2 >> 4) & 15u) >= 4 &&
                   ((op2 >> 4) & 15u) <= 6) {
            next = pc + 4;
        } else {
            return false;  /* MSR, MRS, UDF.W */
        }
        break;
    }
    default:
        return false;  /* 0x1d, 0x1f: 32-bit encodings ARMv6-M does not have */
    }
    f->r[15] = next;
    return true;
}

/* Instructions in one iteration from the CPU's PC back to it with nothing changed (the first
 * return to the same PC and registers); 0: not a fixed point, or not provable. */
static int64_t ff_prove(FfRun *f, CPUARMState *env)
{
    memcpy(f->r, env->regs, sizeof(f->r));
    f->n = env->NF >> 31;
    f->z = env->ZF == 0;
    f->c = env->CF & 1u;
    f->v = env->VF >> 31;
    const uint32_t start = f->r[15];
    for (int64_t k = 1; k <= kMaxIterationInsns; k++) {
        if (!ff_step(f)) {
            return 0;
        }
        /* Back at the start with other registers: an inner loop; the outer iteration may
         * still come back to the start state. */
        if (f->r[15] == start && memcmp(f->r, env->regs, sizeof(f->r)) == 0 && f->n == (env->NF >> 31) &&
            f->z == (env->ZF == 0) && f->c == (env->CF & 1u) && f->v == (env->VF >> 31)) {
            return k;
        }
    }
    return 0;
}

static bool ff_blocked(CPUState *cs)
{
    ARMCPU *cpu = ARM_CPU(cs);
    CPUARMState *env = &cpu->env;
    bool plugins = false;
#ifdef CONFIG_PLUGIN
    plugins = !bitmap_empty(cs->plugin_mask, QEMU_PLUGIN_EV_MAX);
#endif
    return cs->singlestep_enabled || !QTAILQ_EMPTY(&cs->breakpoints) || !QTAILQ_EMPTY(&cs->watchpoints) ||
           plugins || cs->interrupt_request || qatomic_read(&cs->exit_request) || !env->thumb ||
           env->condexec_bits;
}

static int64_t ff_hook(CPUState *cs, int64_t budget, int64_t *next_chunk)
{
    if (!ff.bridge || budget <= 0 || ff_blocked(cs)) {  /* budget 0: the timer is due first */
        *next_chunk = kMaxChunk;
        return 0;
    }
    FfRun f = { .cs = cs, .bridge = ff.bridge, .as = cs->as, .stable_until = INT64_MAX };
    int64_t k = 0, n = 0;
    ff.looks++;
    RCU_READ_LOCK_GUARD();
    k = ff_prove(&f, &ARM_CPU(cs)->env);
    if (k > 0) {
        n = budget / k;
        if (f.stable_until != INT64_MAX) {
            /* Every skipped read falls before the earliest end of a read's stable value:
             * the last skipped iteration ends by then, an iteration early to be safe. */
            int64_t now = qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL);
            int64_t per = icount_to_ns(k);
            int64_t span = f.stable_until > now ? (f.stable_until - now) / per - 1 : 0;
            n = MIN(n, MAX(span, 0));
        }
    }
    if (n <= 0) {
        /* Not a loop here: look again later, twice as late each time. A loop with less than
         * an iteration left before the event: look again soon after it. */
        ff.chunk = k > 0 ? kFirstChunk : MIN(ff.chunk * 2, (int64_t)kMaxChunk);
        *next_chunk = ff.chunk;
        return 0;
    }
    for (int i = 0; i < f.nreads; i++) {
        hil_bridge_reads_skipped(ff.bridge, f.reads[i].addr, f.reads[i].size, f.reads[i].pc,
                                 (uint64_t)n * f.reads[i].times);
    }
    ff.skips++;
    ff.skipped += (uint64_t)(n * k);
    ff.chunk = kFirstChunk;
    *next_chunk = kFirstChunk;
    return n * k;
}

static void ff_write_stats(void)
{
    if (!ff.stats_path) {
        return;
    }
    FILE *out = fopen(ff.stats_path, "w");
    if (out) {
        fprintf(out, "fast_forward skips=%" PRIu64 " skipped_instructions=%" PRIu64
                " instructions=%" PRIu64 " looks=%" PRIu64 "\n",
                ff.skips, ff.skipped, icount_enabled() ? (uint64_t)icount_get_raw() : 0, ff.looks);
        fclose(out);
    }
}

void hil_fastfwd_start(HilBridgeState *bridge, bool on)
{
    const char *path = getenv("HIL_FFWD_STATS");
    if (path && *path && !ff.stats_path) {
        ff.stats_path = g_strdup(path);
        atexit(ff_write_stats);
    }
    if (!on || !icount_enabled()) {
        return;
    }
    ff.bridge = bridge;
    ff.chunk = kFirstChunk;
    hil_fast_forward_first_chunk = kFirstChunk;
    hil_fast_forward_hook = ff_hook;
}

void hil_fastfwd_stop(void)
{
    hil_fast_forward_hook = NULL;
    hil_fast_forward_first_chunk = 0xffff;
    ff.bridge = NULL;
}
