/* Detune firmware — NMEA 0183 (IEC 61162-1) sentences: framing, checksum and
 * fields, read without copying.
 *
 * A sentence is `$` (or `!`, encapsulation) + address + `,`-separated fields +
 * `*hh` + CR LF, at most 82 characters in all. The address is a talker (two
 * characters) and a formatter (three letters), or `P` + a maker code and its
 * sentence (`$PSXN`, `$PDTN`). The checksum is the XOR of every character
 * strictly between the start character and `*`, written as two upper-case hex
 * digits; a sentence without one is refused (sentences without a checksum are
 * how noise on a line becomes data).
 *
 * dtn_nmea_parse() fills a view that points into the caller's buffer: the
 * buffer must outlive the view. Fields are (pointer, length); an empty field
 * (length 0) means "not available" and is never read as 0: the number readers
 * return DTN_NMEA_ERR_FIELD_EMPTY for it.
 */
#ifndef DETUNE_NMEA_SENTENCE_H
#define DETUNE_NMEA_SENTENCE_H

#include <stddef.h>

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_NMEA_MAX_LENGTH 82 /* characters, `$` to LF inclusive */
/* 82 characters hold at most 71 commas after `$` + a 5-character address and
 * before `*hh` CR LF: every legal sentence fits, and a longer one is refused
 * before its fields are counted. */
#define DTN_NMEA_MAX_FIELDS    72
#define DTN_NMEA_MAX_FORMATTER 5

/* Why a sentence (or a 61162-450 line, or a field) was refused, or a writer
 * failed. Also the index of the per-reason counters (nmea_decode.h). */
typedef enum {
    DTN_NMEA_OK = 0,
    DTN_NMEA_ERR_TOO_LONG = 1,         /* more than 82 characters (or a TAG block over its limit) */
    DTN_NMEA_ERR_NO_START = 2,         /* does not begin with `$` or `!` */
    DTN_NMEA_ERR_NO_CRLF = 3,          /* does not end with CR LF */
    DTN_NMEA_ERR_BAD_CHARACTER = 4,    /* a control, non-ASCII or reserved character (`$ ! \ ~`, a
                                          second `*`): also two sentences run together */
    DTN_NMEA_ERR_NO_CHECKSUM = 5,      /* no `*hh` */
    DTN_NMEA_ERR_CHECKSUM_SYNTAX = 6,  /* `*` not followed by exactly two upper-case hex digits */
    DTN_NMEA_ERR_CHECKSUM = 7,         /* checksum does not match */
    DTN_NMEA_ERR_ADDRESS = 8,          /* talker/formatter malformed */
    DTN_NMEA_ERR_UNKNOWN_SENTENCE = 9, /* well formed, but not a sentence this reader decodes */
    DTN_NMEA_ERR_FIELD_COUNT = 10,     /* fewer fields than the sentence needs */
    DTN_NMEA_ERR_FIELD_EMPTY = 11,     /* a field needed is empty ("not available") */
    DTN_NMEA_ERR_FIELD_SYNTAX = 12,    /* a field is not what its layout says (number, letter) */
    DTN_NMEA_ERR_FIELD_RANGE = 13,     /* a value outside its physical range, or not representable */
    DTN_NMEA_ERR_STATUS_INVALID = 14,  /* the sentence's own status/mode marks its data invalid */
    DTN_NMEA_ERR_UNIT = 15,            /* a unit or reference letter other than the one expected */
    DTN_NMEA_ERR_SOURCE = 16,          /* not the configured source (RPM engine or another shaft) */
    DTN_NMEA_ERR_NO_HEADER = 17,       /* 61162-450 datagram not starting with `UdPbC\0` */
    DTN_NMEA_ERR_TAG_SYNTAX = 18,      /* TAG block malformed (field, missing `*hh\`) */
    DTN_NMEA_ERR_TAG_CHECKSUM = 19,    /* TAG block checksum does not match */
    DTN_NMEA_ERR_TAG_NO_SOURCE = 20,   /* TAG block without a well-formed `s:` source */
    DTN_NMEA_ERR_BUFFER = 21,          /* a writer's sentence would exceed 82 characters or its buffer */
    DTN_NMEA_ERROR_COUNT = 22
} dtn_nmea_error_t;

/* A short static name of an error code ("checksum", "field_empty", ...; never NULL). */
const char *dtn_nmea_error_name(dtn_nmea_error_t error);

typedef struct {
    const char *text; /* into the caller's buffer; not NUL-terminated */
    uint8_t length;   /* 0: not available */
} dtn_nmea_field_t;

typedef struct {
    char start;                                 /* '$' or '!' */
    bool proprietary;                           /* address `P` + maker code */
    char talker[2];                             /* "HE", "GP", ...; "P" and NUL for proprietary */
    char formatter[DTN_NMEA_MAX_FORMATTER + 1]; /* "HDT", or the maker code "SXN" (NUL-terminated) */
    int field_count;                            /* fields after the address */
    dtn_nmea_field_t field[DTN_NMEA_MAX_FIELDS];
} dtn_nmea_sentence_t;

/* Checks the framing of `line` (`length` characters, CR LF included) and fills
 * `out`. On failure `out` is unspecified and the reason is returned. */
dtn_nmea_error_t dtn_nmea_parse(const char *line, size_t length, dtn_nmea_sentence_t *out);

/* XOR of `length` characters (the NMEA checksum of what lies between the
 * start character and `*`). */
uint8_t dtn_nmea_checksum(const char *text, size_t length);

/* True if `sentence` is the standard (not proprietary) sentence `formatter`
 * from any talker, e.g. dtn_nmea_is(s, "HDT"). */
bool dtn_nmea_is(const dtn_nmea_sentence_t *sentence, const char *formatter);

/* ---- fields ---- */

/* A decimal number exactly as written: value = (negative ? -1 : 1) * digits / 10^scale.
 * Up to 18 significant digits are kept (more than dtn_real_t holds in either
 * precision); further fraction digits are checked and dropped. */
typedef struct {
    bool negative;
    int64_t digits; /* 0 ... 10^18 - 1 */
    int scale;      /* fraction digits kept, 0 ... 18 */
} dtn_nmea_decimal_t;

/* [+-]ddd[.ddd]: FIELD_EMPTY if empty, FIELD_SYNTAX if anything else, FIELD_RANGE if
 * the integer part has more than 18 digits (>= 1e18: no field of a sentence read
 * here comes near it). Any number of fraction digits is accepted. */
dtn_nmea_error_t dtn_nmea_field_decimal(dtn_nmea_field_t field, dtn_nmea_decimal_t *out);
/* The decimal as a dtn_real_t (finite: |value| < 1e18). */
dtn_real_t dtn_nmea_decimal_value(const dtn_nmea_decimal_t *decimal);
/* Field `index` of `sentence` as a number: FIELD_COUNT if the sentence has no such field. */
dtn_nmea_error_t dtn_nmea_field_real(const dtn_nmea_sentence_t *sentence, int index, dtn_real_t *out);
/* Field `index` as an unsigned integer (digits only, <= max). */
dtn_nmea_error_t dtn_nmea_field_uint(const dtn_nmea_sentence_t *sentence, int index, uint32_t max, uint32_t *out);
/* Field `index` as one character (FIELD_EMPTY if empty, FIELD_SYNTAX if longer). */
dtn_nmea_error_t dtn_nmea_field_char(const dtn_nmea_sentence_t *sentence, int index, char *out);
/* True if field `index` exists and is not empty. */
bool dtn_nmea_field_present(const dtn_nmea_sentence_t *sentence, int index);

#ifdef __cplusplus
}
#endif

#endif
