/* Detune firmware — the serial link's lines out: every one through the
 * firmware's NMEA writer (nmea_encode.h), CR LF and checksum included. */
#include "link_private.h"

#include "detune/nmea_hex.h"

uint64_t dtn_link_now_ns(const dtn_link_io_t *io)
{
    return (io != NULL && io->clock_ns != NULL) ? io->clock_ns(io->context) : 0u;
}

uint64_t dtn_link_busy_ns(const dtn_link_io_t *io)
{
    return (io != NULL && io->busy_ns != NULL) ? io->busy_ns(io->context) : dtn_link_now_ns(io);
}

void dtn_link_begin(dtn_nmea_writer_t *w, char *buffer, size_t capacity, const char *kind)
{
    dtn_nmea_write_begin(w, buffer, capacity, '$', "PDTN");
    dtn_nmea_write_text(w, kind);
}

void dtn_link_write_hex(dtn_nmea_writer_t *w, const uint8_t *bytes, size_t count)
{
    char text[2u * DTN_LINK_HEX_BYTES_PER_LINE + 1u];
    if (!dtn_hex_encode(bytes, count, text, sizeof text)) {
        w->error = (w->error == DTN_NMEA_OK) ? DTN_NMEA_ERR_BUFFER : w->error; /* counted by dtn_link_send */
        return;
    }
    dtn_nmea_write_text(w, text);
}

void dtn_link_send(dtn_link_t *link, const dtn_link_io_t *io, dtn_nmea_writer_t *w)
{
    const dtn_nmea_error_t e = dtn_nmea_write_end(w);
    dtn_link_send_written(link, io, w->buffer, w->length, e);
}

void dtn_link_send_written(dtn_link_t *link, const dtn_link_io_t *io, const char *buffer, size_t length,
                           dtn_nmea_error_t error)
{
    if (error != DTN_NMEA_OK) {
        link->counters.write_failed++; /* the host sees the count in the next output record */
        return;
    }
    if (io != NULL && io->write_line != NULL) {
        io->write_line(io->context, buffer, length);
    }
}

static dtn_nmea_error_t refusal(char *buffer, size_t capacity, size_t *length, const char *reason, const char *detail)
{
    dtn_nmea_writer_t w;
    dtn_link_begin(&w, buffer, capacity, "CFA");
    dtn_nmea_write_text(&w, "V");
    dtn_nmea_write_text(&w, reason);
    if (detail != NULL) {
        dtn_nmea_write_text(&w, detail);
    }
    const dtn_nmea_error_t e = dtn_nmea_write_end(&w);
    *length = w.length;
    return e;
}

/* A group's name "a/b/c" is cut to its first name "a" when the whole would make the
 * sentence longer than 82 characters. */
static void first_name(const char *detail, char *out, size_t capacity)
{
    size_t n = 0u;
    while (n + 1u < capacity && detail[n] != '\0' && detail[n] != '/') {
        out[n] = detail[n];
        ++n;
    }
    out[n] = '\0';
}

void dtn_link_refuse_config(dtn_link_t *link, const dtn_link_io_t *io, const char *reason, const char *detail)
{
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    size_t length = 0u;
    dtn_nmea_error_t e = refusal(buffer, sizeof buffer, &length, reason, detail);
    if (e == DTN_NMEA_ERR_BUFFER && detail != NULL) {
        char cut[DTN_NMEA_MAX_LENGTH + 1];
        first_name(detail, cut, sizeof cut);
        e = refusal(buffer, sizeof buffer, &length, reason, cut);
    }
    dtn_link_send_written(link, io, buffer, length, e);
}
