/* Detune firmware — IEC 61162-450 datagrams: the `UdPbC\0` header, then lines
 * `\<TAG block>*hh\<sentence>*hh CR LF`, read one at a time.
 *
 * The TAG block is comma-separated `code:value` fields with a checksum of its
 * own (the same XOR, over what lies between the first `\` and `*`). This
 * reader takes `s:` (source SFI: talker + 4 digits, e.g. "GP0001"), `d:`
 * (destination SFI), `n:` (line count) and `c:` (time, an integer as sent:
 * 61162-450 leaves seconds or milliseconds to the sender) and skips the other
 * codes (`g:` grouping, `t:` text, ...). A line without a well-formed `s:` is
 * refused: a 61162-450 listener must know who sent each sentence. What a
 * listener does with source, destination and line count (whitelist, replay)
 * is its own business, not this reader's. The sentence itself is returned as
 * a pointer into the datagram for dtn_nmea_parse().
 */
#ifndef DETUNE_NMEA_TAG_BLOCK_H
#define DETUNE_NMEA_TAG_BLOCK_H

#include <stddef.h>

#include "detune/nmea_sentence.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_NMEA450_HEADER_LENGTH 6  /* "UdPbC" and a NUL */
#define DTN_NMEA450_MAX_TAG_BLOCK 80 /* characters between the two `\` (NMEA 0183 4.10) */
#define DTN_NMEA450_SFI_LENGTH    6

typedef struct {
    char source[DTN_NMEA450_SFI_LENGTH + 1]; /* NUL-terminated */
    bool has_destination;
    char destination[DTN_NMEA450_SFI_LENGTH + 1];
    bool has_line_count;
    uint32_t line_count; /* 0 ... 999999999 */
    bool has_time;
    int64_t time;         /* as written, 0 ... 10^15 - 1 */
    const char *sentence; /* into the datagram, CR LF included */
    size_t sentence_length;
} dtn_nmea450_line_t;

/* DTN_NMEA_OK if `datagram` starts with the 61162-450 sentence header, else NO_HEADER. */
dtn_nmea_error_t dtn_nmea450_check_header(const char *datagram, size_t length);

/* Reads the line that starts at *offset (the first one is at
 * DTN_NMEA450_HEADER_LENGTH) and moves *offset past its LF (or to the end).
 * Returns false when nothing is left at *offset. Otherwise true, with
 * *error = DTN_NMEA_OK and `line` filled, or the reason the line was refused
 * (the next call continues with the next line). The sentence's own framing is
 * not checked here: that is dtn_nmea_parse()'s. */
bool dtn_nmea450_next_line(const char *datagram, size_t length, size_t *offset, dtn_nmea450_line_t *line,
                           dtn_nmea_error_t *error);

#ifdef __cplusplus
}
#endif

#endif
