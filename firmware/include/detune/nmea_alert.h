/* Detune firmware — the bridge's alerts for bridge alert management (BAM,
 * IEC 62923): their states, ALF (one alert), ALC (the cyclic list of active
 * alerts) and HBT (heartbeat) written, ACN (a command to an alert: acknowledge,
 * silence, request, responsibility transfer) read, ARC (a refused command)
 * written and read.
 *
 * The alerts (maker code DTN, instance 1), from the bridge's alarm bits and mode:
 *   id     alert                  alarm bit / mode           priority  category
 *   10001  parametric roll        DTN_ALARM_PARAMETRIC_ROLL  alarm     B
 *   10002  detuning active        mode DTN_MODE_ACTIVE       warning   B
 *   10003  MRU fault              DTN_ALARM_MRU_FAULT        warning   B
 *   10004  gyro fault             DTN_ALARM_GYRO_FAULT       warning   B
 *   10005  speed log fault        DTN_ALARM_SPEEDLOG_FAULT   warning   B
 *   10006  GNSS fault             DTN_ALARM_GNSS_FAULT       warning   B
 *   10007  shaft fault            DTN_ALARM_SHAFT_FAULT      alarm     B
 *   10008  rudder fault           DTN_ALARM_RUDDER_FAULT     alarm     B
 * Category B everywhere: the alert says by itself what is wrong; no graphical
 * information at a task station is needed to decide (what category A asks).
 * Why these priorities: docs/nmea.md.
 *
 * States (BAM): N normal, V active-unacknowledged, S active-silenced,
 * A active-acknowledged, U rectified-unacknowledged. The condition raising
 * gives V (from N or U); it clearing gives U from V/S and N from A; ACN
 * acknowledge gives A from V/S and N from U; ACN silence gives S from V.
 * Refused (ARC): a command for an alert that is not Detune's, silence or
 * acknowledge of an alert in a state where it means nothing, and
 * responsibility transfer (Detune keeps the responsibility for its alerts).
 * A request (Q) is never refused: the caller answers it with the alert's ALF.
 * Every change of state increments the alert's revision (1 ... 99, then 1).
 */
#ifndef DETUNE_NMEA_ALERT_H
#define DETUNE_NMEA_ALERT_H

#include <stddef.h>

#include "detune/bridge.h"
#include "detune/nmea_sentence.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_NMEA_ALERT_COUNT    8
#define DTN_NMEA_ALERT_FIRST_ID 10001u

typedef enum {
    DTN_ALERT_NORMAL = 'N',
    DTN_ALERT_ACTIVE_UNACKNOWLEDGED = 'V',
    DTN_ALERT_ACTIVE_SILENCED = 'S',
    DTN_ALERT_ACTIVE_ACKNOWLEDGED = 'A',
    DTN_ALERT_RECTIFIED_UNACKNOWLEDGED = 'U'
} dtn_alert_state_t;

typedef struct {
    dtn_alert_state_t state;
    uint32_t revision;     /* 1 ... 99 */
    int64_t changed_utime; /* us, of the last change of state */
} dtn_nmea_alert_t;

typedef struct {
    dtn_nmea_alert_t alert[DTN_NMEA_ALERT_COUNT];
    uint32_t sequence;  /* sequential message identifier of ALF/ALC, 0 ... 9 */
    uint32_t heartbeat; /* HBT sequence, 0 ... 9 */
} dtn_nmea_alerts_t;

/* ACN (command) or ARC (refused command), as read. */
typedef struct {
    char maker[4]; /* NUL-terminated, e.g. "DTN" */
    uint32_t alert_id;
    uint32_t instance;
    char command; /* A acknowledge, Q request, O responsibility transfer, S silence */
} dtn_nmea_alert_command_t;

void dtn_nmea_alerts_init(dtn_nmea_alerts_t *alerts);

/* Static facts of alert i (0 ... DTN_NMEA_ALERT_COUNT-1): priority letter
 * (E/A/W/C), category (A/B/C), its text. */
char dtn_nmea_alert_priority(int i);
char dtn_nmea_alert_category(int i);
const char *dtn_nmea_alert_text(int i);

/* The conditions of this cycle; returns a mask of the alerts whose state changed (bit i: alert i). */
uint32_t dtn_nmea_alerts_update(dtn_nmea_alerts_t *alerts, uint32_t alarm_bits, dtn_mode_t mode, int64_t utime_us);

/* Applies an ACN. Returns true if it was accepted (*changed: mask of changed
 * alerts, 0 for a request), false if refused: the caller writes ARC. */
bool dtn_nmea_alerts_command(dtn_nmea_alerts_t *alerts, const dtn_nmea_alert_command_t *command, int64_t utime_us,
                             uint32_t *changed);

/* ACN / ARC sentences into a command (unknown sentence: UNKNOWN_SENTENCE). */
dtn_nmea_error_t dtn_nmea_read_acn(const dtn_nmea_sentence_t *sentence, dtn_nmea_alert_command_t *command);
dtn_nmea_error_t dtn_nmea_read_arc(const dtn_nmea_sentence_t *sentence, dtn_nmea_alert_command_t *command);

/* ALF of alert i (takes the next sequential message identifier). */
dtn_nmea_error_t dtn_nmea_write_alf(dtn_nmea_alerts_t *alerts, int i, const char *talker, char *buffer, size_t capacity,
                                    size_t *length);
/* ALC sentence `page` (0-based) of the active (not normal) alerts, four per
 * sentence; *pages: how many sentences the list takes (at least 1, an empty list). */
dtn_nmea_error_t dtn_nmea_write_alc(dtn_nmea_alerts_t *alerts, int page, const char *talker, char *buffer,
                                    size_t capacity, size_t *length, int *pages);
/* HBT: interval in s (1 ... 999), status A, the next heartbeat sequence. */
dtn_nmea_error_t dtn_nmea_write_hbt(dtn_nmea_alerts_t *alerts, uint32_t interval_s, const char *talker, char *buffer,
                                    size_t capacity, size_t *length);
/* ALC pages at most: four alerts a sentence. */
#define DTN_NMEA_ALC_PAGES_MAX ((DTN_NMEA_ALERT_COUNT + 3) / 4)
/* A cycle's alert sentences at most: an ALF each alert, every ALC page, HBT. */
#define DTN_NMEA_CYCLE_ALERT_LINES (DTN_NMEA_ALERT_COUNT + DTN_NMEA_ALC_PAGES_MAX + 1)

/* A cycle's alert sentences, in order, each CR LF terminated; `failed` counts sentences whose
 * writer failed (not in the list). */
typedef struct {
    char text[DTN_NMEA_CYCLE_ALERT_LINES][DTN_NMEA_MAX_LENGTH + 1];
    size_t length[DTN_NMEA_CYCLE_ALERT_LINES];
    int count;
    uint32_t failed;
} dtn_nmea_alert_lines_t;

/* HBT's interval for a heartbeat every `cycles` cycles of dt_s: cycles x dt to the nearest
 * second, within 1 ... 999 (what HBT can say). */
uint32_t dtn_nmea_heartbeat_interval_s(uint32_t cycles, double dt_s);

/* A cycle's alert sentences (the bridge computer's, both on the target's serial line and the
 * SIL's 61162-450 gateway): the conditions of this cycle (dtn_nmea_alerts_update), an ALF for
 * each alert whose state changed, and on a heartbeat cycle every ALC page and an HBT of
 * `interval_s`. */
void dtn_nmea_cycle_alerts(dtn_nmea_alerts_t *alerts, uint32_t alarm_bits, dtn_mode_t mode, int64_t utime_us,
                           bool heartbeat, uint32_t interval_s, const char *talker, dtn_nmea_alert_lines_t *lines);

/* ARC refusing `command`. */
dtn_nmea_error_t dtn_nmea_write_arc(const dtn_nmea_alert_command_t *command, int64_t utime_us, const char *talker,
                                    char *buffer, size_t capacity, size_t *length);

#ifdef __cplusplus
}
#endif

#endif
