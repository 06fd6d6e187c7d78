/* The CMSDK APB timer 0 of the MPS2 AN500 (0x40000000) as the board's clock: a 32-bit
 * down-counter at the 25 MHz peripheral clock (40 ns a tick), extended to 64 bits in software.
 * Under qemu -icount shift=S its time is the instruction count (2^S ns an instruction), so the
 * ns it reads are the cost of the code between two readings. */
#ifndef DETUNE_CMSDK_TIMER_H
#define DETUNE_CMSDK_TIMER_H

#include <stdint.h>

#define DTN_CMSDK_TIMER_NS_PER_TICK 40u /* 25 MHz */

typedef struct {
    uint32_t last_value; /* the counter at the last reading */
    uint64_t ticks;      /* ticks since the start */
} dtn_cmsdk_timer_t;

/* Starts the counter from its top (reload 0xFFFFFFFF: a wrap every 171.8 s). */
void dtn_cmsdk_timer_start(dtn_cmsdk_timer_t *timer);

/* ns since the start. Must be read at least once a wrap (171 s): each reading adds the ticks
 * since the previous one, modulo 2^32. */
uint64_t dtn_cmsdk_timer_ns(dtn_cmsdk_timer_t *timer);

#endif
