/* The PIL image's main (board_main.h): the serial link (detune/link.h) on UART0. Bytes received
 * (UART0's receive interrupt, into the driver's ring; the processor sleeps while none waits) go
 * to dtn_link_receive, its lines go back out; the clock is CMSDK timer 0
 * (cmsdk_timer.h). Once configured for real time, SysTick counts milliseconds and every dt's
 * worth runs dtn_link_tick at the clock's time. The link, the clock and the period's state are
 * this function's statics: the board's only mutable memory (the firmware has none). */
#include <stdint.h>

#include "board_main.h"
#include "cmsdk_timer.h"
#include "cmsdk_uart.h"
#include "detune/link.h"
#include "systick.h"

#define MS_TICKS  (DTN_SYSTICK_HZ / 1000u) /* SysTick periods of 1 ms: any dt of whole ms fits 24 bits */
#define NS_PER_US 1000u
#define MS_PER_S  1000.0

typedef struct {
    dtn_cmsdk_timer_t clock;
    bool ticking;       /* SysTick started for the real-time cycle */
    uint32_t period_ms; /* dt in ms, >= 1 */
    uint32_t elapsed_ms;
} dtn_pil_board_t;

static void write_line(void *context, const char *line, size_t length)
{
    (void)context;
    dtn_cmsdk_uart_write_bytes(line, length);
}

static uint64_t clock_ns(void *context)
{
    dtn_pil_board_t *board = (dtn_pil_board_t *)context;
    return dtn_cmsdk_timer_ns(&board->clock);
}

/* Real time: a cycle every period_ms of SysTick, stamped with the clock's time. */
static void real_time(dtn_pil_board_t *board, dtn_link_t *link, const dtn_link_io_t *io)
{
    if (link->phase != DTN_LINK_RUNNING || link->config.timing != DTN_LINK_REALTIME) {
        return;
    }
    if (!board->ticking) {
        const double ms = (double)link->config.bridge.dt * MS_PER_S + 0.5;
        board->period_ms = ms < 1.0 ? 1u : (uint32_t)ms;
        board->elapsed_ms = 0u;
        board->ticking = true;
        dtn_systick_start(MS_TICKS);
    }
    if (!dtn_systick_elapsed()) {
        return;
    }
    board->elapsed_ms++;
    if (board->elapsed_ms >= board->period_ms) {
        board->elapsed_ms = 0u;
        dtn_link_tick(link, io, (int64_t)(clock_ns(board) / NS_PER_US));
    }
}

int dtn_board_main(void)
{
    static dtn_pil_board_t board;
    static dtn_link_t link;
    dtn_cmsdk_timer_start(&board.clock);
    const dtn_link_io_t io = {&board, write_line, clock_ns};
    dtn_cmsdk_uart_receive_by_interrupt();
    dtn_link_init(&link, &io);
    for (;;) {
        char byte = '\0';
        while (dtn_cmsdk_uart_read(&byte)) {
            dtn_link_receive(&link, &io, &byte, 1u);
        }
        real_time(&board, &link, &io);
        if (!board.ticking) {
            dtn_cmsdk_uart_wait(); /* lockstep: nothing to do until the host's next byte */
        }
    }
}
