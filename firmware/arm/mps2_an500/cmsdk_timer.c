/* CMSDK APB timer 0 of the MPS2 AN500 as a 64-bit clock (cmsdk_timer.h). */
#include "cmsdk_timer.h"

#define TIMER0_BASE  0x40000000u
#define TIMER_CTRL   (*(volatile uint32_t *)(TIMER0_BASE + 0x000u))
#define TIMER_VALUE  (*(volatile uint32_t *)(TIMER0_BASE + 0x004u))
#define TIMER_RELOAD (*(volatile uint32_t *)(TIMER0_BASE + 0x008u))
#define CTRL_ENABLE  0x1u
#define COUNTER_TOP  0xFFFFFFFFu

void dtn_cmsdk_timer_start(dtn_cmsdk_timer_t *timer)
{
    TIMER_CTRL = 0u;
    TIMER_RELOAD = COUNTER_TOP;
    TIMER_VALUE = COUNTER_TOP;
    TIMER_CTRL = CTRL_ENABLE;
    timer->last_value = TIMER_VALUE;
    timer->ticks = 0u;
}

uint64_t dtn_cmsdk_timer_ns(dtn_cmsdk_timer_t *timer)
{
    const uint32_t value = TIMER_VALUE;
    timer->ticks += (uint32_t)(timer->last_value - value); /* a down-counter: modulo 2^32 across the wrap */
    timer->last_value = value;
    return timer->ticks * DTN_CMSDK_TIMER_NS_PER_TICK;
}
