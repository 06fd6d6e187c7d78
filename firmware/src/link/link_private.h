/* Detune firmware — the serial link's parts (link.h), one concept a file:
 *   link.c          init, bytes into lines (framing), the real-time tick
 *   line_dispatch.c a whole line to the part that takes it
 *   config_phase.c  $PDTN,CFG / CFE, answered $PDTN,CFA
 *   sensor_line.c   TAG block + sensor sentence into the inputs
 *   cycle.c         one bridge cycle, and what it writes
 *   link_write.c    the lines out: a sentence through the firmware's writer, hex
 * Not a public header. */
#ifndef DETUNE_LINK_PRIVATE_H
#define DETUNE_LINK_PRIVATE_H

#include "detune/link.h"
#include "detune/nmea_encode.h"
#include "detune/nmea_sentence.h"

/* line_start_ns once the line's time has been counted (by the cycle it ran). */
#define DTN_LINK_NO_LINE UINT64_MAX
/* Bytes of a record a CFG or OUT line carries (docs/pil.md). */
#define DTN_LINK_HEX_BYTES_PER_LINE 28u

/* The board's clock, 0 without one: arrival stamps. */
uint64_t dtn_link_now_ns(const dtn_link_io_t *io);
/* The board's busy time (its clock if it gives none): END's costs. */
uint64_t dtn_link_busy_ns(const dtn_link_io_t *io);

/* One whole line, LF included (line_dispatch.c). */
void dtn_link_handle_line(dtn_link_t *link, const dtn_link_io_t *io, const char *line, size_t length);

/* $PDTN,CFG and $PDTN,CFE (config_phase.c); `sentence` parsed, field 0 its kind. */
void dtn_link_config_fragment(dtn_link_t *link, const dtn_link_io_t *io, const dtn_nmea_sentence_t *sentence);
void dtn_link_config_end(dtn_link_t *link, const dtn_link_io_t *io, const dtn_nmea_sentence_t *sentence);

/* A line starting with a TAG block (sensor_line.c). */
void dtn_link_sensor_line(dtn_link_t *link, const dtn_link_io_t *io, const char *line, size_t length);

/* Cycle `n` at utime_us: the step, then every line it writes, END last (cycle.c). */
void dtn_link_run_cycle(dtn_link_t *link, const dtn_link_io_t *io, uint32_t n, int64_t utime_us);

/* ---- writing (link_write.c) ---- */

/* Starts $PDTN,<kind> in `buffer` (DTN_NMEA_MAX_LENGTH + 1 characters). */
void dtn_link_begin(dtn_nmea_writer_t *w, char *buffer, size_t capacity, const char *kind);
/* `,` and `count` bytes as upper-case hex (2 count characters). */
void dtn_link_write_hex(dtn_nmea_writer_t *w, const uint8_t *bytes, size_t count);
/* Ends the sentence and hands it to the board; if a writer failed, nothing is sent and
 * link->counters.write_failed counts it (the output record carries the count). */
void dtn_link_send(dtn_link_t *link, const dtn_link_io_t *io, dtn_nmea_writer_t *w);
/* A sentence written by a firmware writer of the (buffer, capacity, &length) shape; counted as
 * above if it failed. */
void dtn_link_send_written(dtn_link_t *link, const dtn_link_io_t *io, const char *buffer, size_t length,
                           dtn_nmea_error_t error);
/* $PDTN,CFA,V,<reason>[,<detail>] (detail may be NULL). */
void dtn_link_refuse_config(dtn_link_t *link, const dtn_link_io_t *io, const char *reason, const char *detail);

#endif
