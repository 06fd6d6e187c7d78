/* The Cortex-M7's SysTick (0xE000E010), polled, no interrupt: the real-time cycle's period.
 * On the processor clock, 25 MHz on the AN500 (and in qemu's model of it). */
#ifndef DETUNE_SYSTICK_H
#define DETUNE_SYSTICK_H

#include <stdbool.h>
#include <stdint.h>

#define DTN_SYSTICK_HZ 25000000u

/* Counts periods of `period_ticks` processor clocks (1 ... 2^24). */
void dtn_systick_start(uint32_t period_ticks);

/* True once per period elapsed since the last call that returned true (COUNTFLAG). */
bool dtn_systick_elapsed(void);

#endif
