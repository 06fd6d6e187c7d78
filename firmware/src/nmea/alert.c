/* The bridge's BAM alerts: the table, their states, ACN/ARC read (nmea_alert.h). */
#include "detune/nmea_alert.h"

#include <string.h>

#include "nmea_private.h"

typedef struct {
    uint32_t alarm_bit; /* 0: raised by mode DTN_MODE_ACTIVE */
    char priority;
    char category;
    char text[16]; /* characters, not a pointer: the table stays read-only data */
} alert_info_t;

static const alert_info_t ALERTS[DTN_NMEA_ALERT_COUNT] = {{DTN_ALARM_PARAMETRIC_ROLL, 'A', 'B', "PARAMETRIC ROLL"},
                                                          {0u, 'W', 'B', "DETUNING ACTIVE"},
                                                          {DTN_ALARM_MRU_FAULT, 'W', 'B', "MRU FAULT"},
                                                          {DTN_ALARM_GYRO_FAULT, 'W', 'B', "GYRO FAULT"},
                                                          {DTN_ALARM_SPEEDLOG_FAULT, 'W', 'B', "SPEED LOG FAULT"},
                                                          {DTN_ALARM_GNSS_FAULT, 'W', 'B', "GNSS FAULT"},
                                                          {DTN_ALARM_SHAFT_FAULT, 'A', 'B', "SHAFT FAULT"},
                                                          {DTN_ALARM_RUDDER_FAULT, 'A', 'B', "RUDDER FAULT"}};

static bool in_range(int i)
{
    return i >= 0 && i < DTN_NMEA_ALERT_COUNT;
}

char dtn_nmea_alert_priority(int i)
{
    char priority = '\0';
    if (in_range(i)) {
        priority = ALERTS[i].priority;
    }
    return priority;
}

char dtn_nmea_alert_category(int i)
{
    char category = '\0';
    if (in_range(i)) {
        category = ALERTS[i].category;
    }
    return category;
}
const char *dtn_nmea_alert_text(int i)
{
    return in_range(i) ? &ALERTS[i].text[0] : "";
}

void dtn_nmea_alerts_init(dtn_nmea_alerts_t *alerts)
{
    memset(alerts, 0, sizeof *alerts);
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        alerts->alert[i].state = DTN_ALERT_NORMAL;
        alerts->alert[i].revision = 1u;
    }
}

/* Moves alert a to `next`, if that is a change; returns whether it was. */
static bool move_to(dtn_nmea_alert_t *a, dtn_alert_state_t next, int64_t utime_us)
{
    if (a->state == next) {
        return false;
    }
    a->state = next;
    a->revision = (a->revision >= 99u) ? 1u : a->revision + 1u;
    a->changed_utime = utime_us;
    return true;
}

/* The state an alert goes to when its condition is (or is not) present. */
static dtn_alert_state_t on_condition(dtn_alert_state_t s, bool present)
{
    if (present) {
        return (s == DTN_ALERT_NORMAL || s == DTN_ALERT_RECTIFIED_UNACKNOWLEDGED) ? DTN_ALERT_ACTIVE_UNACKNOWLEDGED : s;
    }
    if (s == DTN_ALERT_ACTIVE_UNACKNOWLEDGED || s == DTN_ALERT_ACTIVE_SILENCED) {
        return DTN_ALERT_RECTIFIED_UNACKNOWLEDGED;
    }
    return (s == DTN_ALERT_ACTIVE_ACKNOWLEDGED) ? DTN_ALERT_NORMAL : s;
}

uint32_t dtn_nmea_alerts_update(dtn_nmea_alerts_t *alerts, uint32_t alarm_bits, dtn_mode_t mode, int64_t utime_us)
{
    uint32_t changed = 0u;
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        const uint32_t bit = ALERTS[i].alarm_bit;
        bool present = mode == DTN_MODE_ACTIVE;
        if (bit != 0u) {
            present = (alarm_bits & bit) != 0u;
        }
        dtn_nmea_alert_t *a = &alerts->alert[i];
        if (move_to(a, on_condition(a->state, present), utime_us)) {
            changed |= 1u << (unsigned)i;
        }
    }
    return changed;
}

/* The state a command leads to, or the current one if it is refused (*ok false). */
static dtn_alert_state_t on_command(dtn_alert_state_t s, char command, bool *ok)
{
    const bool active_unack = s == DTN_ALERT_ACTIVE_UNACKNOWLEDGED || s == DTN_ALERT_ACTIVE_SILENCED;
    *ok = true;
    if (command == 'Q') {
        return s;
    }
    if (command == 'A' && active_unack) {
        return DTN_ALERT_ACTIVE_ACKNOWLEDGED;
    }
    if (command == 'A' && s == DTN_ALERT_RECTIFIED_UNACKNOWLEDGED) {
        return DTN_ALERT_NORMAL;
    }
    if (command == 'S' && s == DTN_ALERT_ACTIVE_UNACKNOWLEDGED) {
        return DTN_ALERT_ACTIVE_SILENCED;
    }
    *ok = false; /* O (Detune keeps responsibility), or a command meaningless in this state */
    return s;
}

bool dtn_nmea_alerts_command(dtn_nmea_alerts_t *alerts, const dtn_nmea_alert_command_t *command, int64_t utime_us,
                             uint32_t *changed)
{
    *changed = 0u;
    const uint32_t id = command->alert_id;
    if (!dtn_nmea_text_equal(command->maker, "DTN") || id < DTN_NMEA_ALERT_FIRST_ID ||
        id >= DTN_NMEA_ALERT_FIRST_ID + (uint32_t)DTN_NMEA_ALERT_COUNT || command->instance != 1u) {
        return false;
    }
    const uint32_t offset = id - DTN_NMEA_ALERT_FIRST_ID; /* < DTN_NMEA_ALERT_COUNT */
    const int i = (int)offset;
    bool ok = false;
    const dtn_alert_state_t next = on_command(alerts->alert[i].state, command->command, &ok);
    if (ok && move_to(&alerts->alert[i], next, utime_us)) {
        *changed = 1u << (unsigned)i;
    }
    return ok;
}

/* Fields 1 ... 4 of ACN and ARC: time (may be empty), maker, alert id, instance; then the command. */
static dtn_nmea_error_t read_command(const dtn_nmea_sentence_t *s, dtn_nmea_alert_command_t *c)
{
    memset(c, 0, sizeof *c);
    if (s->field_count < 5) {
        return DTN_NMEA_ERR_FIELD_COUNT;
    }
    const dtn_nmea_field_t maker = s->field[1];
    if (maker.length == 0u) {
        return DTN_NMEA_ERR_FIELD_EMPTY;
    }
    if (maker.length > 3u) {
        return DTN_NMEA_ERR_FIELD_SYNTAX;
    }
    memcpy(c->maker, maker.text, maker.length);
    dtn_nmea_error_t e = dtn_nmea_field_uint(s, 2, 9999999u, &c->alert_id);
    if (e == DTN_NMEA_OK) {
        e = dtn_nmea_field_uint(s, 3, 999999u, &c->instance);
    }
    if (e == DTN_NMEA_OK) {
        e = dtn_nmea_field_char(s, 4, &c->command);
    }
    const char k = c->command;
    if (e == DTN_NMEA_OK && k != 'A' && k != 'Q' && k != 'O' && k != 'S') {
        e = DTN_NMEA_ERR_FIELD_SYNTAX;
    }
    return e;
}

dtn_nmea_error_t dtn_nmea_read_acn(const dtn_nmea_sentence_t *sentence, dtn_nmea_alert_command_t *command)
{
    if (!dtn_nmea_is(sentence, "ACN")) {
        return DTN_NMEA_ERR_UNKNOWN_SENTENCE;
    }
    dtn_nmea_alert_command_t c;
    dtn_nmea_error_t e = read_command(sentence, &c);
    char status = '\0';
    if (e == DTN_NMEA_OK) {
        e = dtn_nmea_field_char(sentence, 5, &status);
    }
    if (e == DTN_NMEA_OK && status != 'C') {
        e = DTN_NMEA_ERR_FIELD_SYNTAX; /* the status flag of a command is always C */
    }
    if (e == DTN_NMEA_OK) {
        *command = c;
    }
    return e;
}

dtn_nmea_error_t dtn_nmea_read_arc(const dtn_nmea_sentence_t *sentence, dtn_nmea_alert_command_t *command)
{
    if (!dtn_nmea_is(sentence, "ARC")) {
        return DTN_NMEA_ERR_UNKNOWN_SENTENCE;
    }
    dtn_nmea_alert_command_t c;
    const dtn_nmea_error_t e = read_command(sentence, &c);
    if (e == DTN_NMEA_OK) {
        *command = c;
    }
    return e;
}
