/* The PIL image's main (board_main.h): the serial link (detune/link.h) on UART0. Bytes received
 * (UART0's receive interrupt, into the driver's ring; the processor sleeps while none waits) go
 * to dtn_link_receive, its lines go back out; the clock is CMSDK timer 0 (cmsdk_timer.h). Once
 * configured for real time, a cycle is due every dt on that 64-bit clock (next += dt: a late
 * turn of the loop delays a cycle but never loses one), run by dtn_link_tick at the clock's time.
 * The link and the board's state are this function's statics; with the UART driver's receive
 * ring, the board's only mutable memory (the firmware has none; check_map.py's allow-list). */
#include <stdint.h>

#include "board_main.h"
#include "cmsdk_timer.h"
#include "cmsdk_uart.h"
#include "detune/link.h"

#define NS_PER_US 1000u
#define NS_PER_S  1.0e9
/* A real-time period beyond a year is no cycle anyone waits for; the bound keeps the cast defined. */
#define PERIOD_NS_MAX 3.2e16

typedef struct {
    dtn_cmsdk_timer_t clock;
    uint64_t waited_ns; /* spent waiting for the transmitter: not the code's work (END's costs) */
    bool ticking;       /* the real-time schedule started */
    uint64_t period_ns; /* dt to the nearest ns, >= 1 */
    uint64_t next_ns;   /* when the next real-time cycle is due */
} dtn_pil_board_t;

static uint64_t clock_ns(void *context)
{
    dtn_pil_board_t *board = (dtn_pil_board_t *)context;
    return dtn_cmsdk_timer_ns(&board->clock);
}

static uint64_t busy_ns(void *context)
{
    dtn_pil_board_t *board = (dtn_pil_board_t *)context;
    return dtn_cmsdk_timer_ns(&board->clock) - board->waited_ns;
}

/* Each byte into the transmitter; the time spent while it is full is counted as waiting. */
static void write_line(void *context, const char *line, size_t length)
{
    dtn_pil_board_t *board = (dtn_pil_board_t *)context;
    for (size_t i = 0u; i < length; ++i) {
        if (!dtn_cmsdk_uart_try_write(line[i])) {
            const uint64_t start = dtn_cmsdk_timer_ns(&board->clock);
            while (!dtn_cmsdk_uart_try_write(line[i])) {
            }
            board->waited_ns += dtn_cmsdk_timer_ns(&board->clock) - start;
        }
    }
}

/* dt (s) in whole ns of the clock, rounded, within [1, PERIOD_NS_MAX] before the cast (a NaN: 1;
 * dtn_bridge_init has refused a dt that is not finite and positive). */
static uint64_t period_ns_of(double dt_s)
{
    const double ns = dt_s * NS_PER_S + 0.5;
    if (!(ns >= 1.0)) {
        return 1u;
    }
    return ns > PERIOD_NS_MAX ? (uint64_t)PERIOD_NS_MAX : (uint64_t)ns;
}

/* Real time: a cycle each time the clock passes the schedule, stamped with the clock's time. */
static void real_time(dtn_pil_board_t *board, dtn_link_t *link, const dtn_link_io_t *io)
{
    if (link->phase != DTN_LINK_RUNNING || link->config.timing != DTN_LINK_REALTIME) {
        return;
    }
    const uint64_t now = clock_ns(board);
    if (!board->ticking) {
        board->period_ns = period_ns_of((double)link->config.bridge.dt);
        board->next_ns = now + board->period_ns;
        board->ticking = true;
        return;
    }
    if (now >= board->next_ns) {
        board->next_ns += board->period_ns;
        dtn_link_tick(link, io, (int64_t)(now / NS_PER_US)); /* < 2^64 / 1000: fits an int64 */
    }
}

int dtn_board_main(void)
{
    static dtn_pil_board_t board;
    static dtn_link_t link;
    dtn_cmsdk_timer_start(&board.clock);
    const dtn_link_io_t io = {&board, write_line, clock_ns, busy_ns};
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
