/* Reset and fault entries of the PIL image on the MPS2 AN500 (board code, not firmware/): the
 * vector table at address 0, .data copied and .bss zeroed from the linker script's symbols, the
 * FPU enabled (CPACR: full access to CP10/CP11; the image is built -mfloat-abi=hard, so the first
 * FPU instruction would fault without it), UART0 on, then the image's main (board_main.h), whose
 * status ends the emulation through semihosting. A fault says so on the UART and ends it with
 * status 1. */
#include <stdint.h>

#include "board_main.h"
#include "cmsdk_uart.h"
#include "semihosting.h"

extern uint32_t _estack;
extern uint32_t _sdata, _edata, _sidata, _sbss, _ebss;

void Reset_Handler(void);
void Fault_Handler(void);

#define SCB_CPACR            (*(volatile uint32_t *)0xE000ED88u)
#define CPACR_CP10_CP11_FULL (0xFu << 20)
#define VECTORS              16u /* the Cortex-M7's own exceptions */
#define IRQS                 1u  /* the AN500's interrupts used: IRQ 0, UART0 receive */

typedef void (*dtn_vector_t)(void);

typedef struct {
    uint32_t *initial_sp;
    dtn_vector_t handlers[VECTORS - 1u];
    dtn_vector_t irqs[IRQS];
} dtn_mps2_vectors_t;

__attribute__((section(".isr_vector"), used)) const dtn_mps2_vectors_t dtn_mps2_vectors = {
    &_estack,
    {Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
     Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
     Fault_Handler},
    {dtn_cmsdk_uart0_rx_isr}};

void Fault_Handler(void)
{
    dtn_cmsdk_uart_write("fault: an exception other than reset was taken\n");
    dtn_semihosting_exit(1);
}

__attribute__((noreturn)) void Reset_Handler(void)
{
    const uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata; ++dst, ++src) {
        *dst = *src;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss; ++dst) {
        *dst = 0u;
    }
    SCB_CPACR |= CPACR_CP10_CP11_FULL;
    __asm__ volatile("dsb\n\tisb" : : : "memory");
    dtn_cmsdk_uart_init();
    dtn_semihosting_exit(dtn_board_main());
}
