/* Detune firmware — a cycle's alert sentences (nmea_alert.h): ALF on a change, ALC pages and
 * HBT on heartbeat cycles. One function for the target's link (firmware/src/link/cycle.c) and
 * the SIL's command gateway (sil/nmea450/command_gateway.cpp), so they cannot drift apart. */
#include "detune/nmea_alert.h"

#define HBT_INTERVAL_MAX_S 999.0 /* HBT's interval field: three digits */

uint32_t dtn_nmea_heartbeat_interval_s(uint32_t cycles, double dt_s)
{
    const double interval = (double)cycles * dt_s + 0.5;
    if (!(interval >= 1.0)) {
        return 1u; /* also a NaN dt */
    }
    return interval > HBT_INTERVAL_MAX_S ? (uint32_t)HBT_INTERVAL_MAX_S : (uint32_t)interval;
}

/* The next line's slot, counted if its writer succeeded. */
static void keep(dtn_nmea_alert_lines_t *lines, dtn_nmea_error_t e, size_t length)
{
    if (e != DTN_NMEA_OK) {
        lines->failed++;
        return;
    }
    lines->length[lines->count] = length;
    lines->count++;
}

static void heartbeat_lines(dtn_nmea_alerts_t *alerts, uint32_t interval_s, const char *talker,
                            dtn_nmea_alert_lines_t *lines)
{
    int pages = 1;
    for (int page = 0; page < pages && page < DTN_NMEA_ALC_PAGES_MAX; ++page) {
        size_t length = 0u;
        const dtn_nmea_error_t e =
            dtn_nmea_write_alc(alerts, page, talker, lines->text[lines->count], sizeof lines->text[0], &length, &pages);
        keep(lines, e, length);
    }
    size_t length = 0u;
    const dtn_nmea_error_t e =
        dtn_nmea_write_hbt(alerts, interval_s, talker, lines->text[lines->count], sizeof lines->text[0], &length);
    keep(lines, e, length);
}

void dtn_nmea_cycle_alerts(dtn_nmea_alerts_t *alerts, uint32_t alarm_bits, dtn_mode_t mode, int64_t utime_us,
                           bool heartbeat, uint32_t interval_s, const char *talker, dtn_nmea_alert_lines_t *lines)
{
    lines->count = 0;
    lines->failed = 0u;
    const uint32_t changed = dtn_nmea_alerts_update(alerts, alarm_bits, mode, utime_us);
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        if (((changed >> (unsigned int)i) & 1u) != 0u) {
            size_t length = 0u;
            const dtn_nmea_error_t e =
                dtn_nmea_write_alf(alerts, i, talker, lines->text[lines->count], sizeof lines->text[0], &length);
            keep(lines, e, length);
        }
    }
    if (heartbeat) {
        heartbeat_lines(alerts, interval_s, talker, lines);
    }
}
