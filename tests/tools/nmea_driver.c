/* Test driver of tests/tools/test_nmea_pynmea2.py: the firmware's NMEA parser
 * and writers (linked from the same static library the bridge uses) behind a
 * line protocol on stdin/stdout, one answer line per command:
 *   D lat0_deg lon0_deg rudder_scale SENTENCE  -> "ok CHANNEL PRESENT V0 .. V5" | "err REASON"
 *   HR rudder_rad limit_rad | HH heading_rad limit_rad          -> the HTC sentence
 *   SSP shaft rev_s valid(0|1)                                 -> $PDTN,SSP
 *   STA mode roll omega ratio speed heading alarms             -> $PDTN,STA
 *   AL alarm_bits mode utime_us   -> the ALF of every alert that changed, '|'-separated ("none")
 *   ALC                           -> every ALC sentence, '|'-separated
 *   HBT interval_s                -> HBT
 *   ARC alert_id command utime_us -> ARC
 * Sentences are printed without their CR LF (checked present); a writer
 * failure prints "err REASON". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "detune/nmea_alert.h"
#include "detune/nmea_decode.h"
#include "detune/nmea_encode.h"

static void print_sentence(const char* b, size_t n, dtn_nmea_error_t e) {
    if (e != DTN_NMEA_OK) {
        printf("err %s", dtn_nmea_error_name(e));
    } else if (n < 2 || b[n - 2] != '\r' || b[n - 1] != '\n') {
        printf("err no_crlf_written");
    } else {
        printf("%.*s", (int)(n - 2), b);
    }
}

static void decode(char* args) {
    double lat0 = 0, lon0 = 0, scale = 0;
    int used = 0;
    if (sscanf(args, "%lf %lf %lf %n", &lat0, &lon0, &scale, &used) != 3) {
        printf("err usage");
        return;
    }
    dtn_nmea_decode_params_t p;
    dtn_nmea_decode_state_t s;
    dtn_nmea_decode_default_params(&p);
    p.reference_latitude = lat0 * 3.14159265358979323846 / 180.0;
    p.reference_longitude = lon0 * 3.14159265358979323846 / 180.0;
    p.rudder_scale = scale;
    if (dtn_nmea_decode_init(&s, &p) != DTN_OK) {
        printf("err params");
        return;
    }
    char line[256];
    const int n = snprintf(line, sizeof line, "%s\r\n", args + used);
    dtn_nmea_sentence_t sentence;
    dtn_nmea_reading_t r;
    dtn_nmea_error_t e = dtn_nmea_parse(line, (size_t)n, &sentence);
    if (e == DTN_NMEA_OK) {
        e = dtn_nmea_decode(&s, &p, &sentence, &r);
    }
    if (e != DTN_NMEA_OK) {
        printf("err %s", dtn_nmea_error_name(e));
        return;
    }
    printf("ok %d %u", (int)r.channel, (unsigned)r.present);
    for (int i = 0; i < DTN_INPUT_MAX_VALUES; ++i) {
        printf(" %.17g", (double)r.value[i]);
    }
}

static void alerts_update(dtn_nmea_alerts_t* a, const char* args) {
    unsigned long bits = 0;
    int mode = 0;
    long long utime = 0;
    if (sscanf(args, "%lu %d %lld", &bits, &mode, &utime) != 3) {
        printf("err usage");
        return;
    }
    const uint32_t changed = dtn_nmea_alerts_update(a, (uint32_t)bits, (dtn_mode_t)mode, utime);
    int printed = 0;
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        if (changed & (1u << i)) {
            char b[90];
            size_t n = 0;
            printf("%s", printed++ ? "|" : "");
            print_sentence(b, n, dtn_nmea_write_alf(a, i, "II", b, sizeof b, &n));
        }
    }
    if (!printed) {
        printf("none");
    }
}

static void alc(dtn_nmea_alerts_t* a) {
    int pages = 1;
    for (int page = 0; page < pages; ++page) {
        char b[90];
        size_t n = 0;
        const dtn_nmea_error_t e = dtn_nmea_write_alc(a, page, "II", b, sizeof b, &n, &pages);
        printf("%s", page ? "|" : "");
        print_sentence(b, n, e);
    }
}

static void command(dtn_nmea_alerts_t* alerts, char* cmd, char* args) {
    char b[90];
    size_t n = 0;
    double x = 0, y = 0;
    if (strcmp(cmd, "D") == 0) {
        decode(args);
    } else if ((strcmp(cmd, "HR") == 0 || strcmp(cmd, "HH") == 0) && sscanf(args, "%lf %lf", &x, &y) == 2) {
        print_sentence(b, n,
                       cmd[1] == 'R' ? dtn_nmea_write_htc_rudder(b, sizeof b, &n, "II", x, y)
                                     : dtn_nmea_write_htc_heading(b, sizeof b, &n, "II", x, y));
    } else if (strcmp(cmd, "SSP") == 0) {
        unsigned shaft = 0;
        int valid = 0;
        if (sscanf(args, "%u %lf %d", &shaft, &x, &valid) == 3) {
            print_sentence(b, n, dtn_nmea_write_shaft_setpoint(b, sizeof b, &n, shaft, x, valid != 0));
        }
    } else if (strcmp(cmd, "STA") == 0) {
        dtn_bridge_status_t st;
        memset(&st, 0, sizeof st);
        int mode = 0;
        unsigned long alarms = 0;
        double v[5];
        if (sscanf(args, "%d %lf %lf %lf %lf %lf %lu", &mode, &v[0], &v[1], &v[2], &v[3], &v[4], &alarms) == 7) {
            st.mode = (dtn_mode_t)mode;
            st.roll_amplitude = v[0];
            st.omega_e_estimate = v[1];
            st.freq_ratio_estimate = v[2];
            st.speed_setpoint = v[3];
            st.heading_setpoint = v[4];
            st.alarms = (uint32_t)alarms;
            print_sentence(b, n, dtn_nmea_write_status(b, sizeof b, &n, &st));
        }
    } else if (strcmp(cmd, "AL") == 0) {
        alerts_update(alerts, args);
    } else if (strcmp(cmd, "ALC") == 0) {
        alc(alerts);
    } else if (strcmp(cmd, "HBT") == 0) {
        print_sentence(b, n, dtn_nmea_write_hbt(alerts, (uint32_t)strtoul(args, NULL, 10), "II", b, sizeof b, &n));
    } else if (strcmp(cmd, "ARC") == 0) {
        dtn_nmea_alert_command_t c = {{'D', 'T', 'N', '\0'}, 0, 1, 'A'};
        long long utime = 0;
        if (sscanf(args, "%u %c %lld", &c.alert_id, &c.command, &utime) == 3) {
            print_sentence(b, n, dtn_nmea_write_arc(&c, utime, "II", b, sizeof b, &n));
        }
    } else {
        printf("err unknown_command");
    }
}

int main(void) {
    dtn_nmea_alerts_t alerts;
    dtn_nmea_alerts_init(&alerts);
    char line[512];
    while (fgets(line, sizeof line, stdin) != NULL) {
        line[strcspn(line, "\r\n")] = '\0';
        char* space = strchr(line, ' ');
        char* args = space ? space + 1 : line + strlen(line);
        if (space) {
            *space = '\0';
        }
        command(&alerts, line, args);
        printf("\n");
        fflush(stdout);
    }
    return 0;
}
