/* Detune firmware — the serial link: a whole line to the part that takes it
 * (a TAG block: a sensor; $PDTN,CFG/CFE: the configuration; $PDTN,CYC: a
 * lockstep cycle). */
#include "link_private.h"

#include "../nmea/nmea_private.h"

#define DTN_LINK_KIND_LENGTH 3u /* CFG, CFE, CYC */

/* $PDTN,<kind>,...: proprietary, maker code DTN, its first field `kind`. */
static bool is_link_sentence(const dtn_nmea_sentence_t *s, const char *kind)
{
    if (!s->proprietary || !dtn_nmea_text_equal(s->formatter, "DTN") || s->field_count < 1 ||
        s->field[0].length != DTN_LINK_KIND_LENGTH) {
        return false;
    }
    const char *text = s->field[0].text;
    bool same = true;
    for (size_t i = 0u; i < DTN_LINK_KIND_LENGTH; ++i) {
        same = same && text[i] == kind[i];
    }
    return same;
}

/* $PDTN,CYC,<n>,<utime us>: lockstep only, once configured, and n must be the link's own count
 * (the heartbeat is timed from it, the record carries n: a skipped or repeated n is refused). */
static void cycle_line(dtn_link_t *link, const dtn_link_io_t *io, const dtn_nmea_sentence_t *s)
{
    uint32_t n = 0u;
    dtn_nmea_decimal_t utime;
    const bool fields_ok = s->field_count == 3 && dtn_nmea_field_uint(s, 1, UINT32_MAX, &n) == DTN_NMEA_OK &&
                           dtn_nmea_field_decimal(s->field[2], &utime) == DTN_NMEA_OK && !utime.negative &&
                           utime.scale == 0;
    if (link->phase != DTN_LINK_RUNNING || link->config.timing != DTN_LINK_LOCKSTEP || !fields_ok ||
        n != link->cycles) {
        link->counters.unexpected++;
        return;
    }
    dtn_link_run_cycle(link, io, n, utime.digits);
}

void dtn_link_handle_line(dtn_link_t *link, const dtn_link_io_t *io, const char *line, size_t length)
{
    if (line[0] == '\\') {
        dtn_link_sensor_line(link, io, line, length);
        return;
    }
    dtn_nmea_sentence_t sentence;
    if (dtn_nmea_parse(line, length, &sentence) != DTN_NMEA_OK) {
        link->counters.framing++;
        return;
    }
    if (is_link_sentence(&sentence, "CFG")) {
        dtn_link_config_fragment(link, io, &sentence);
    } else if (is_link_sentence(&sentence, "CFE")) {
        dtn_link_config_end(link, io, &sentence);
    } else if (is_link_sentence(&sentence, "CYC")) {
        cycle_line(link, io, &sentence);
    } else {
        link->counters.unexpected++;
    }
}
