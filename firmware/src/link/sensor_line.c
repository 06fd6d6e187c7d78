/* Detune firmware — the serial link's sensor lines: `\s:<SFI>,c:<utime us>*hh\`
 * and a sensor sentence, read by the firmware's 61162-450 TAG block reader and
 * then its input path (dtn_nmea_read_sentence) into the cycle's inputs. */
#include "link_private.h"

#include "detune/nmea_decode.h"
#include "detune/nmea_tag_block.h"

#define DTN_LINK_NS_PER_US 1000u

void dtn_link_sensor_line(dtn_link_t *link, const dtn_link_io_t *io, const char *line, size_t length)
{
    if (link->phase != DTN_LINK_RUNNING) {
        link->counters.unexpected++;
        return;
    }
    size_t offset = 0u;
    dtn_nmea450_line_t tagged;
    dtn_nmea_error_t error = DTN_NMEA_OK;
    const bool read = dtn_nmea450_next_line(line, length, &offset, &tagged, &error);
    /* lockstep: the sample's time is its c:, so a line without one cannot be placed */
    const bool lockstep = link->config.timing == DTN_LINK_LOCKSTEP;
    if (!read || error != DTN_NMEA_OK || (lockstep && !tagged.has_time)) {
        link->counters.framing++;
        return;
    }
    /* real time: stamped on arrival with the target's clock, the one its ticks are on */
    int64_t utime_us = tagged.time;
    if (!lockstep) {
        const uint64_t arrival_us = dtn_link_now_ns(io) / DTN_LINK_NS_PER_US;
        utime_us = (int64_t)arrival_us;
    }
    const dtn_nmea_error_t e = dtn_nmea_read_sentence(&link->decode, &link->config.decode, tagged.sentence,
                                                      tagged.sentence_length, utime_us, &link->inputs, &link->nmea);
    if (e == DTN_NMEA_OK) {
        link->counters.sensor_accepted++;
    } else {
        link->counters.sensor_refused++;
    }
}
