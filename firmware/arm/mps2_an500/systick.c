/* The Cortex-M7's SysTick as a polled period (systick.h). */
#include "systick.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

#define CSR_ENABLE    0x1u
#define CSR_CLKSOURCE 0x4u     /* the processor clock */
#define CSR_COUNTFLAG 0x10000u /* set at each wrap to 0, cleared by reading CSR */
#define RVR_MAX       0x00FFFFFFu

void dtn_systick_start(uint32_t period_ticks)
{
    const uint32_t reload = period_ticks == 0u ? 0u : period_ticks - 1u;
    SYST_CSR = 0u;
    SYST_RVR = reload > RVR_MAX ? RVR_MAX : reload;
    SYST_CVR = 0u;
    SYST_CSR = CSR_ENABLE | CSR_CLKSOURCE;
}

bool dtn_systick_elapsed(void)
{
    return (SYST_CSR & CSR_COUNTFLAG) != 0u;
}
