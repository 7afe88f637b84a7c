/* SPDX-License-Identifier: GPL-2.0-or-later */
/* hil-fastfwd: fast-forward of polling loops, between the hil-bridge and hw/misc/hil_fastfwd.c. */
#ifndef HW_MISC_HIL_FASTFWD_H
#define HW_MISC_HIL_FASTFWD_H

struct HilBridgeState;

/* Turn fast-forward on (or leave it off) for the bridge's CPU; stop at the bridge's end. */
void hil_fastfwd_start(struct HilBridgeState *bridge, bool on);
void hil_fastfwd_stop(void);

/* From the bridge: the value of a read of a bridge address without its effects, and until
 * when (virtual ns) it is sure to stay so; false when the address is not the bridge's or the
 * library cannot say. */
bool hil_bridge_peek_stable(struct HilBridgeState *s, uint32_t addr, unsigned size, uint32_t pc,
                            uint32_t *value, int64_t *stable_until_ns);
/* `count` such reads were run forward: the library counts what they would have reported. */
void hil_bridge_reads_skipped(struct HilBridgeState *s, uint32_t addr, unsigned size, uint32_t pc,
                              uint64_t count);
#endif
