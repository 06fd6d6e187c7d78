/* NMEA 0183 framing: start, address, fields, checksum, CR LF (nmea_sentence.h). */
#include "detune/nmea_sentence.h"

#include <string.h>

#include "nmea_private.h"

/* Characters a sentence may carry between its start and `*`: printable ASCII
 * without the reserved ones (IEC 61162-1: `$` `!` start a sentence, `*` the
 * checksum, `\` a TAG block, `~` is reserved). A `$` here is two sentences run
 * together, which is refused as a whole rather than guessed apart. */
static bool is_sentence_char(char c)
{
    return c >= ' ' && c <= '}' && c != '$' && c != '!' && c != '*' && c != '\\';
}

static bool is_upper(char c)
{
    return c >= 'A' && c <= 'Z';
}
static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int hex_value(char c)
{
    if (is_digit(c)) {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

uint8_t dtn_nmea_checksum(const char *text, size_t length)
{
    uint8_t sum = 0u;
    for (size_t i = 0u; i < length; ++i) {
        sum = (uint8_t)(sum ^ (uint8_t)text[i]);
    }
    return sum;
}

/* The `*hh` CR LF tail: `star` is the index of `*` in a line of `length`. */
static dtn_nmea_error_t check_tail(const char *line, size_t length, size_t star)
{
    if (star + 5u != length) {
        return DTN_NMEA_ERR_CHECKSUM_SYNTAX; /* not exactly two characters between `*` and CR LF */
    }
    const int hi = hex_value(line[star + 1u]), lo = hex_value(line[star + 2u]);
    if (hi < 0 || lo < 0) {
        return DTN_NMEA_ERR_CHECKSUM_SYNTAX;
    }
    if ((uint32_t)hi * 16u + (uint32_t)lo != (uint32_t)dtn_nmea_checksum(&line[1], star - 1u)) {
        return DTN_NMEA_ERR_CHECKSUM;
    }
    return DTN_NMEA_OK;
}

/* Finds `*` in line[1 .. length-2), checking every character before it. */
static dtn_nmea_error_t find_star(const char *line, size_t length, size_t *star)
{
    for (size_t i = 1u; i + 2u < length; ++i) {
        if (line[i] == '*') {
            *star = i;
            return DTN_NMEA_OK;
        }
        if (!is_sentence_char(line[i])) {
            return DTN_NMEA_ERR_BAD_CHARACTER;
        }
    }
    return DTN_NMEA_ERR_NO_CHECKSUM;
}

/* Address `text` of `n` characters: TTFFF (talker, formatter) or P + maker code (+ sentence). */
static dtn_nmea_error_t split_address(const char *text, size_t n, dtn_nmea_sentence_t *out)
{
    for (size_t i = 0u; i < n; ++i) {
        if (!is_upper(text[i]) && !is_digit(text[i])) {
            return DTN_NMEA_ERR_ADDRESS;
        }
    }
    out->proprietary = n >= 4u && n <= 5u && text[0] == 'P';
    if (out->proprietary) {
        out->talker[0] = 'P';
        out->talker[1] = '\0';
        memcpy(out->formatter, text + 1, n - 1u);
        out->formatter[n - 1u] = '\0';
        return DTN_NMEA_OK;
    }
    if (n != 5u || !is_upper(text[2]) || !is_upper(text[3]) || !is_upper(text[4])) {
        return DTN_NMEA_ERR_ADDRESS;
    }
    memcpy(out->talker, text, 2u);
    memcpy(out->formatter, text + 2, 3u);
    out->formatter[3] = '\0';
    return DTN_NMEA_OK;
}

/* Splits line[1 .. star) at commas: the address, then the fields. */
static dtn_nmea_error_t split_fields(const char *line, size_t star, dtn_nmea_sentence_t *out)
{
    size_t begin = 1u;
    int index = -1; /* -1: the address */
    for (size_t i = 1u; i <= star; ++i) {
        if (i < star && line[i] != ',') {
            continue;
        }
        const size_t n = i - begin;
        if (index < 0) {
            const dtn_nmea_error_t e = split_address(&line[begin], n, out);
            if (e != DTN_NMEA_OK) {
                return e;
            }
        } else if (index >= DTN_NMEA_MAX_FIELDS) {
            return DTN_NMEA_ERR_TOO_LONG; /* cannot happen within 82 characters: kept as a guard */
        } else {
            out->field[index].text = &line[begin];
            out->field[index].length = (uint8_t)n; /* n < 82 */
        }
        ++index;
        begin = i + 1u;
    }
    out->field_count = index;
    return DTN_NMEA_OK;
}

dtn_nmea_error_t dtn_nmea_parse(const char *line, size_t length, dtn_nmea_sentence_t *out)
{
    if (line == NULL || out == NULL || length == 0u) {
        return DTN_NMEA_ERR_NO_START;
    }
    if (length > (size_t)DTN_NMEA_MAX_LENGTH) {
        return DTN_NMEA_ERR_TOO_LONG;
    }
    if (line[0] != '$' && line[0] != '!') {
        return DTN_NMEA_ERR_NO_START;
    }
    if (length < 3u || line[length - 2u] != '\r' || line[length - 1u] != '\n') {
        return DTN_NMEA_ERR_NO_CRLF;
    }
    size_t star = 0u;
    dtn_nmea_error_t e = find_star(line, length, &star);
    if (e == DTN_NMEA_OK) {
        e = check_tail(line, length, star);
    }
    if (e != DTN_NMEA_OK) {
        return e;
    }
    out->start = line[0];
    return split_fields(line, star, out);
}

bool dtn_nmea_text_equal(const char *a, const char *b)
{
    size_t i = 0u;
    while (a[i] != '\0' && a[i] == b[i]) {
        ++i;
    }
    return a[i] == b[i];
}

bool dtn_nmea_is(const dtn_nmea_sentence_t *sentence, const char *formatter)
{
    return !sentence->proprietary && dtn_nmea_text_equal(sentence->formatter, formatter);
}

const char *dtn_nmea_error_name(dtn_nmea_error_t error)
{
    /* a switch of literals: a table of pointers would be relocated data, not read-only;
     * tests/firmware/test_nmea_sentence.cpp checks that every code has a name */
    const char *name = "unknown";
    switch (error) {
    case DTN_NMEA_OK:
        name = "ok";
        break;
    case DTN_NMEA_ERR_TOO_LONG:
        name = "too_long";
        break;
    case DTN_NMEA_ERR_NO_START:
        name = "no_start";
        break;
    case DTN_NMEA_ERR_NO_CRLF:
        name = "no_crlf";
        break;
    case DTN_NMEA_ERR_BAD_CHARACTER:
        name = "bad_character";
        break;
    case DTN_NMEA_ERR_NO_CHECKSUM:
        name = "no_checksum";
        break;
    case DTN_NMEA_ERR_CHECKSUM_SYNTAX:
        name = "checksum_syntax";
        break;
    case DTN_NMEA_ERR_CHECKSUM:
        name = "checksum";
        break;
    case DTN_NMEA_ERR_ADDRESS:
        name = "address";
        break;
    case DTN_NMEA_ERR_UNKNOWN_SENTENCE:
        name = "unknown_sentence";
        break;
    case DTN_NMEA_ERR_FIELD_COUNT:
        name = "field_count";
        break;
    case DTN_NMEA_ERR_FIELD_EMPTY:
        name = "field_empty";
        break;
    case DTN_NMEA_ERR_FIELD_SYNTAX:
        name = "field_syntax";
        break;
    case DTN_NMEA_ERR_FIELD_RANGE:
        name = "field_range";
        break;
    case DTN_NMEA_ERR_STATUS_INVALID:
        name = "status_invalid";
        break;
    case DTN_NMEA_ERR_UNIT:
        name = "unit";
        break;
    case DTN_NMEA_ERR_SOURCE:
        name = "source";
        break;
    case DTN_NMEA_ERR_NO_HEADER:
        name = "no_header";
        break;
    case DTN_NMEA_ERR_TAG_SYNTAX:
        name = "tag_syntax";
        break;
    case DTN_NMEA_ERR_TAG_CHECKSUM:
        name = "tag_checksum";
        break;
    case DTN_NMEA_ERR_TAG_NO_SOURCE:
        name = "tag_no_source";
        break;
    case DTN_NMEA_ERR_BUFFER:
        name = "buffer";
        break;
    default:
        name = "unknown";
        break;
    }
    return name;
}
