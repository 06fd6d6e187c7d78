/* ALF, ALC, HBT and ARC written (nmea_alert.h). */
#include "detune/nmea_alert.h"

#include "nmea_private.h"

#define ALC_ENTRIES_PER_SENTENCE 4 /* ",DTN,10001,1,99" x 4 + "$IIALC,2,1,9,4" + "*hh\r\n" = 79 <= 82 */

/* UTC time of day hhmmss.ss of a time in microseconds since the epoch. */
static void write_time(dtn_nmea_writer_t *w, int64_t utime_us)
{
    const int64_t day = 8640000; /* centiseconds */
    const int64_t cs = ((utime_us / 10000) % day + day) % day;
    const int64_t parts[4] = {cs / 360000, cs / 6000 % 60, cs / 100 % 60, cs % 100};
    char text[10];
    for (int i = 0; i < 3; ++i) {
        text[2 * i] = (char)('0' + (int)(parts[i] / 10));
        text[2 * i + 1] = (char)('0' + (int)(parts[i] % 10));
    }
    text[6] = '.';
    text[7] = (char)('0' + (int)(parts[3] / 10));
    text[8] = (char)('0' + (int)(parts[3] % 10));
    text[9] = '\0';
    dtn_nmea_write_text(w, text);
}

static uint32_t next_sequence(uint32_t *sequence)
{
    const uint32_t s = *sequence % 10u;
    *sequence = (s + 1u) % 10u;
    return s;
}

dtn_nmea_error_t dtn_nmea_write_alf(dtn_nmea_alerts_t *alerts, int i, const char *talker, char *buffer, size_t capacity,
                                    size_t *length)
{
    dtn_nmea_writer_t w;
    dtn_nmea_begin_talker(&w, buffer, capacity, talker, "ALF");
    if (i < 0 || i >= DTN_NMEA_ALERT_COUNT) {
        w.error = DTN_NMEA_ERR_FIELD_RANGE;
        return dtn_nmea_finish(&w, length);
    }
    const dtn_nmea_alert_t *a = &alerts->alert[i];
    dtn_nmea_write_uint(&w, 1u, 1);                               /* total sentences */
    dtn_nmea_write_uint(&w, 1u, 1);                               /* sentence number */
    dtn_nmea_write_uint(&w, next_sequence(&alerts->sequence), 1); /* sequential message id */
    write_time(&w, a->changed_utime);                             /* time of last change */
    dtn_nmea_write_char(&w, dtn_nmea_alert_category(i));
    dtn_nmea_write_char(&w, dtn_nmea_alert_priority(i));
    dtn_nmea_write_char(&w, (char)a->state);
    dtn_nmea_write_text(&w, "DTN");                                    /* manufacturer mnemonic */
    dtn_nmea_write_uint(&w, DTN_NMEA_ALERT_FIRST_ID + (uint32_t)i, 1); /* alert identifier */
    dtn_nmea_write_uint(&w, 1u, 1);                                    /* instance */
    dtn_nmea_write_uint(&w, a->revision, 1);                           /* revision counter */
    dtn_nmea_write_uint(&w, 0u, 1);                                    /* escalation counter: none */
    dtn_nmea_write_text(&w, dtn_nmea_alert_text(i));
    return dtn_nmea_finish(&w, length);
}

dtn_nmea_error_t dtn_nmea_write_alc(dtn_nmea_alerts_t *alerts, int page, const char *talker, char *buffer,
                                    size_t capacity, size_t *length, int *pages)
{
    int active[DTN_NMEA_ALERT_COUNT];
    int n = 0;
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        if (alerts->alert[i].state != DTN_ALERT_NORMAL) {
            active[n] = i;
            n += 1;
        }
    }
    *pages = (n == 0) ? 1 : (n + ALC_ENTRIES_PER_SENTENCE - 1) / ALC_ENTRIES_PER_SENTENCE;
    dtn_nmea_writer_t w;
    dtn_nmea_begin_talker(&w, buffer, capacity, talker, "ALC");
    if (page < 0 || page >= *pages) {
        w.error = DTN_NMEA_ERR_FIELD_RANGE;
        return dtn_nmea_finish(&w, length);
    }
    const int first = page * ALC_ENTRIES_PER_SENTENCE;
    const int count = (n - first < ALC_ENTRIES_PER_SENTENCE) ? n - first : ALC_ENTRIES_PER_SENTENCE;
    dtn_nmea_write_uint(&w, (uint32_t)*pages, 2);
    dtn_nmea_write_uint(&w, (uint32_t)page + 1u, 2);
    dtn_nmea_write_uint(&w, next_sequence(&alerts->sequence), 1);
    dtn_nmea_write_uint(&w, (uint32_t)count, 1);
    for (int k = first; k < first + count; ++k) {
        dtn_nmea_write_text(&w, "DTN");
        dtn_nmea_write_uint(&w, DTN_NMEA_ALERT_FIRST_ID + (uint32_t)active[k], 1);
        dtn_nmea_write_uint(&w, 1u, 1);
        dtn_nmea_write_uint(&w, alerts->alert[active[k]].revision, 1);
    }
    return dtn_nmea_finish(&w, length);
}

dtn_nmea_error_t dtn_nmea_write_hbt(dtn_nmea_alerts_t *alerts, uint32_t interval_s, const char *talker, char *buffer,
                                    size_t capacity, size_t *length)
{
    dtn_nmea_writer_t w;
    dtn_nmea_begin_talker(&w, buffer, capacity, talker, "HBT");
    if (interval_s < 1u || interval_s > 999u) {
        w.error = DTN_NMEA_ERR_FIELD_RANGE;
    }
    dtn_nmea_write_uint(&w, interval_s, 1);
    dtn_nmea_write_char(&w, 'A');
    dtn_nmea_write_uint(&w, next_sequence(&alerts->heartbeat), 1);
    return dtn_nmea_finish(&w, length);
}

dtn_nmea_error_t dtn_nmea_write_arc(const dtn_nmea_alert_command_t *command, int64_t utime_us, const char *talker,
                                    char *buffer, size_t capacity, size_t *length)
{
    dtn_nmea_writer_t w;
    dtn_nmea_begin_talker(&w, buffer, capacity, talker, "ARC");
    write_time(&w, utime_us);
    dtn_nmea_write_text(&w, command->maker);
    dtn_nmea_write_uint(&w, command->alert_id, 1);
    dtn_nmea_write_uint(&w, command->instance, 1);
    dtn_nmea_write_char(&w, command->command);
    return dtn_nmea_finish(&w, length);
}
