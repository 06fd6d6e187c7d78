/* Detune firmware — the serial link (link.h): its start, the bytes received
 * made into lines, the real-time tick. */
#include "link_private.h"

#include <string.h>

static void write_hello(dtn_link_t *link, const dtn_link_io_t *io)
{
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    uint8_t layout[4];
    const uint32_t id = dtn_link_config_layout_id();
    for (size_t i = 0u; i < 4u; ++i) {
        layout[i] = (uint8_t)((id >> (24u - 8u * i)) & 0xFFu); /* most significant first: the id as a number */
    }
    dtn_nmea_writer_t w;
    dtn_link_begin(&w, buffer, sizeof buffer, "HEL");
    dtn_nmea_write_uint(&w, DTN_LINK_CONFIG_VERSION, 0);
    dtn_link_write_hex(&w, layout, sizeof layout);
    dtn_link_send(link, io, &w);
}

void dtn_link_init(dtn_link_t *link, const dtn_link_io_t *io)
{
    if (link == NULL) {
        return;
    }
    (void)memset(link, 0, sizeof *link);
    link->phase = DTN_LINK_AWAITING_CONFIG;
    link->line_start_ns = DTN_LINK_NO_LINE;
    write_hello(link, io);
}

/* A whole line, timed: its cost counts into the cycle's (unless it ran the cycle, which counted it). */
static void handle_timed(dtn_link_t *link, const dtn_link_io_t *io, size_t length)
{
    link->line_start_ns = dtn_link_busy_ns(io);
    dtn_link_handle_line(link, io, link->line, length);
    if (link->line_start_ns != DTN_LINK_NO_LINE) {
        link->cycle_busy_ns += dtn_link_busy_ns(io) - link->line_start_ns;
    }
}

/* One byte into the line being assembled; a whole line is handled at its LF. A line longer
 * than DTN_LINK_LINE_MAX is dropped whole, up to and with its LF, and counted once. */
static void receive_byte(dtn_link_t *link, const dtn_link_io_t *io, char c)
{
    if (link->line_overflow) {
        link->line_overflow = c != '\n';
        return;
    }
    if (link->line_length == DTN_LINK_LINE_MAX) {
        link->counters.framing++;
        link->line_length = 0u;
        link->line_overflow = c != '\n';
        return;
    }
    link->line[link->line_length] = c;
    link->line_length++;
    if (c == '\n') {
        const size_t length = link->line_length;
        link->line_length = 0u;
        handle_timed(link, io, length);
    }
}

void dtn_link_receive(dtn_link_t *link, const dtn_link_io_t *io, const char *bytes, size_t count)
{
    if (link == NULL || bytes == NULL) {
        return;
    }
    for (size_t i = 0u; i < count; ++i) {
        receive_byte(link, io, bytes[i]);
    }
}

void dtn_link_tick(dtn_link_t *link, const dtn_link_io_t *io, int64_t now_us)
{
    if (link == NULL || link->phase != DTN_LINK_RUNNING || link->config.timing != DTN_LINK_REALTIME) {
        return;
    }
    link->line_start_ns = dtn_link_busy_ns(io); /* the tick's own work counts from here */
    dtn_link_run_cycle(link, io, link->cycles, now_us);
}
