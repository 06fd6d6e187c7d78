/* Detune firmware, Cortex-M7 link-only image: the smallest entry that keeps
 * the whole bridge cycle alive under --gc-sections. Not firmware/ code (it is
 * the board's part): it has the vector table and the reset handler, and runs
 * dtn_bridge_default_params -> dtn_bridge_init -> dtn_bridge_step forever.
 *
 * The inputs would be written by the sensor drivers (DMA from the serial
 * lines); here an empty asm statement with a "memory" clobber tells the
 * compiler that they may have changed before every cycle and that the
 * command and status are read after it, so nothing is constant-folded or
 * discarded. All bridge memory is on the stack of the reset handler; the
 * only start-up work is what the link needs: newlib's libm wrappers set errno
 * through _impure_ptr, initialised data, so .data is copied from flash (and
 * .bss zeroed, empty today). The firmware itself has neither (check_map.py). */
#include <stdint.h>
#include <string.h>

#include "detune/bridge.h"

/* From the linker script: top of the stack; .data in RAM and its image in
 * flash; .bss. */
extern uint32_t _estack;
extern uint32_t _sdata, _edata, _sidata, _sbss, _ebss;

void Reset_Handler(void);

/* The two entries the Cortex-M core reads at reset: initial SP and reset vector. */
typedef struct {
    uint32_t *initial_sp;
    void (*reset)(void);
} dtn_arm_vectors_t;

__attribute__((section(".isr_vector"), used)) const dtn_arm_vectors_t dtn_arm_vectors = {&_estack, Reset_Handler};

/* "The memory behind p may have been read or written by someone else." */
static inline void dtn_arm_touch(const void *p)
{
    __asm__ volatile("" : : "r"(p) : "memory");
}

__attribute__((noreturn)) void Reset_Handler(void)
{
    /* In .bss, not on the stack: the state holds the MPC's solver work memory
     * (~49 KB), and the stack report is to show what bridge_step() itself needs. */
    static dtn_bridge_params_t params;
    static dtn_bridge_state_t state;
    static dtn_bridge_inputs_t inputs;
    static dtn_bridge_command_t command;
    static dtn_bridge_status_t status;

    const uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata; ++dst, ++src) {
        *dst = *src;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss; ++dst) {
        *dst = 0u;
    }

    dtn_bridge_default_params(&params);
    dtn_arm_touch(&params); /* params could come from non-volatile configuration */
    const dtn_status_t st = dtn_bridge_init(&state, &params);
    memset(&inputs, 0, sizeof inputs);
    for (;;) {
        if (st != DTN_OK) {
            continue; /* a real board would raise its fault output here */
        }
        dtn_arm_touch(&inputs); /* new sensor samples */
        (void)dtn_bridge_step(&state, &params, &inputs, &command, &status);
        dtn_arm_touch(&command); /* to the shaft and rudder drives */
        dtn_arm_touch(&status);
    }
}
