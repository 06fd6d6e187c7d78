/* Driver for tools/callgrind_nmea.sh: reads one kind of NMEA sentence a number
 * of times through the firmware's input path (dtn_nmea_read_sentence: framing,
 * checksum, fields, decoding, the sample written), or one 61162-450 line
 * (dtn_nmea450_next_line: TAG block and its checksum), so that callgrind can
 * count the instructions per sentence. Usage: driver KIND COUNT */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "detune/nmea_decode.h"
#include "detune/nmea_tag_block.h"

/* Typical sentences as ships send them (field widths of the gear named in docs/nmea.md). */
static const char* const SENTENCES[][2] = {
    {"HDT", "$HEHDT,123.4,T*2B\r\n"},
    {"THS", "$HETHS,123.45,A*17\r\n"},
    {"ROT", "$TIROT,-12.3,A*33\r\n"},
    {"VBW", "$VWVBW,12.50,0.30,A,12.40,0.20,A*4F\r\n"},
    {"VHW", "$VWVHW,45.0,T,,M,10.2,N,18.9,K*56\r\n"},
    {"GGA", "$GPGGA,123519.00,6001.12345,N,01000.54321,E,1,08,0.9,545.4,M,46.9,M,,*5B\r\n"},
    {"RMC", "$GPRMC,123519.00,A,6001.12345,N,01000.54321,E,10.05,90.12,230394,,,A*5A\r\n"},
    {"VTG", "$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K,A*25\r\n"},
    {"RSA", "$RIRSA,10.0,A,,V*7C\r\n"},
    {"RPM", "$RCRPM,S,0,120.0,50.0,A*7E\r\n"},
    {"HRM", "$IIHRM,5.0,12.0,4.0,6.0,A,,,,,*6C\r\n"},
    {"PSXN23", "$PSXN,23,0.30,-0.97,298.57,0.13*1B\r\n"},
    {"PSXN24", "$PSXN,24,0.30,-0.97,1.20,0.13*24\r\n"},
};
#define KINDS ((int)(sizeof SENTENCES / sizeof SENTENCES[0]))

/* A sentence with its checksum recomputed, so the table above can be edited freely. */
static size_t framed(const char* sentence, char* out, size_t cap) {
    const char* star = strchr(sentence, '*');
    const size_t body = (size_t)(star - sentence);
    unsigned sum = dtn_nmea_checksum(sentence + 1, body - 1);
    return (size_t)snprintf(out, cap, "%.*s*%02X\r\n", (int)body, sentence, sum);
}

static int read_sentences(const char* line, size_t n, long count) {
    dtn_nmea_decode_params_t p;
    dtn_nmea_decode_state_t s;
    dtn_nmea_counters_t c;
    dtn_bridge_inputs_t in;
    dtn_nmea_decode_default_params(&p);
    p.reference_latitude = 60.0 * 3.14159265358979323846 / 180.0;
    p.reference_longitude = 10.0 * 3.14159265358979323846 / 180.0;
    if (dtn_nmea_decode_init(&s, &p) != DTN_OK) {
        return 1;
    }
    memset(&c, 0, sizeof c);
    memset(&in, 0, sizeof in);
    for (long k = 0; k < count; ++k) {
        if (dtn_nmea_read_sentence(&s, &p, line, n, k, &in, &c) != DTN_NMEA_OK) {
            fprintf(stderr, "refused: %s", line);
            return 1;
        }
    }
    printf("%ld read, checksum %.6f\n", count, (double)(in.gyro.heading + in.gnss.north + in.mru.roll));
    return 0;
}

static int read_tag_lines(long count) {
    char datagram[160];
    const char tag[] = "s:HE0001,n:123,c:1700000000";
    size_t n = (size_t)snprintf(datagram, sizeof datagram, "UdPbC%c\\%s*%02X\\", '\0', tag,
                                dtn_nmea_checksum(tag, strlen(tag)));
    n += framed(SENTENCES[0][1], datagram + n, sizeof datagram - n);
    long lines = 0;
    for (long k = 0; k < count; ++k) {
        size_t offset = DTN_NMEA450_HEADER_LENGTH;
        dtn_nmea450_line_t line;
        dtn_nmea_error_t e;
        while (dtn_nmea450_next_line(datagram, n, &offset, &line, &e)) {
            lines += (e == DTN_NMEA_OK) ? 1 : 0;
        }
    }
    printf("%ld lines\n", lines);
    return lines == count ? 0 : 1;
}

int main(int argc, char** argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s KIND|list|TAG COUNT\n", argv[0]);
        return 2;
    }
    const long count = atol(argv[2]);
    if (strcmp(argv[1], "list") == 0) {
        for (int k = 0; k < KINDS; ++k) {
            printf("%s\n", SENTENCES[k][0]);
        }
        return 0;
    }
    if (strcmp(argv[1], "TAG") == 0) {
        return read_tag_lines(count);
    }
    for (int k = 0; k < KINDS; ++k) {
        if (strcmp(argv[1], SENTENCES[k][0]) == 0) {
            char line[100];
            const size_t n = framed(SENTENCES[k][1], line, sizeof line);
            return read_sentences(line, n, count);
        }
    }
    fprintf(stderr, "unknown kind %s\n", argv[1]);
    return 2;
}
