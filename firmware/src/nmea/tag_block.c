/* IEC 61162-450 datagram lines and their TAG blocks (nmea_tag_block.h). */
#include "detune/nmea_tag_block.h"

#include <string.h>

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}
static bool is_upper_or_digit(char c)
{
    return (c >= 'A' && c <= 'Z') || is_digit(c);
}

static int hex_value(char c)
{
    if (is_digit(c)) {
        return c - '0';
    }
    return (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
}

dtn_nmea_error_t dtn_nmea450_check_header(const char *datagram, size_t length)
{
    static const char HEADER[DTN_NMEA450_HEADER_LENGTH] = {'U', 'd', 'P', 'b', 'C', '\0'};
    if (datagram == NULL || length < (size_t)DTN_NMEA450_HEADER_LENGTH ||
        memcmp(datagram, HEADER, sizeof HEADER) != 0) {
        return DTN_NMEA_ERR_NO_HEADER;
    }
    return DTN_NMEA_OK;
}

/* An SFI: two upper-case letters or digits (the talker) and four digits. */
static bool read_sfi(const char *value, size_t n, char out[DTN_NMEA450_SFI_LENGTH + 1])
{
    if (n != (size_t)DTN_NMEA450_SFI_LENGTH || !is_upper_or_digit(value[0]) || !is_upper_or_digit(value[1])) {
        return false;
    }
    for (size_t i = 2u; i < n; ++i) {
        if (!is_digit(value[i])) {
            return false;
        }
    }
    memcpy(out, value, n);
    out[n] = '\0';
    return true;
}

/* A non-negative integer of 1 ... max_digits digits. */
static bool read_integer(const char *value, size_t n, size_t max_digits, int64_t *out)
{
    if (n == 0u || n > max_digits) {
        return false;
    }
    int64_t v = 0;
    for (size_t i = 0u; i < n; ++i) {
        if (!is_digit(value[i])) {
            return false;
        }
        v = v * 10 + ((int64_t)value[i] - (int64_t)'0');
    }
    *out = v;
    return true;
}

/* One `code:value` field of a TAG block. */
static bool read_tag_field(const char *f, size_t n, dtn_nmea450_line_t *line, bool *has_source)
{
    if (n < 2u || f[1] != ':' || f[0] < 'a' || f[0] > 'z') {
        return false;
    }
    const char *v = &f[2];
    const size_t vn = n - 2u;
    int64_t number = 0;
    bool ok = true; /* g:, t:, r:, ...: not used by the bridge, skipped */
    if (f[0] == 's') {
        ok = read_sfi(v, vn, line->source);
        *has_source = ok;
    } else if (f[0] == 'd') {
        ok = read_sfi(v, vn, line->destination);
        line->has_destination = ok;
    } else if (f[0] == 'n') {
        ok = read_integer(v, vn, 9u, &number);
        line->has_line_count = ok;
        line->line_count = (uint32_t)number; /* < 10^9 */
    } else if (f[0] == 'c') {
        ok = read_integer(v, vn, 15u, &line->time);
        line->has_time = ok;
    } else {
        ok = true;
    }
    return ok;
}

/* TAG block text[0 .. n) (between the `\`s): fields `*hh`. */
static dtn_nmea_error_t read_tag_block(const char *text, size_t n, dtn_nmea450_line_t *line)
{
    if (n < 3u || text[n - 3u] != '*') {
        return DTN_NMEA_ERR_TAG_SYNTAX;
    }
    const int hi = hex_value(text[n - 2u]), lo = hex_value(text[n - 1u]);
    if (hi < 0 || lo < 0) {
        return DTN_NMEA_ERR_TAG_SYNTAX;
    }
    const size_t body = n - 3u;
    if ((uint32_t)hi * 16u + (uint32_t)lo != (uint32_t)dtn_nmea_checksum(text, body)) {
        return DTN_NMEA_ERR_TAG_CHECKSUM;
    }
    bool has_source = false;
    size_t begin = 0u;
    for (size_t i = 0u; i <= body; ++i) {
        if (i < body && text[i] != ',') {
            continue;
        }
        if (!read_tag_field(&text[begin], i - begin, line, &has_source)) {
            return DTN_NMEA_ERR_TAG_SYNTAX;
        }
        begin = i + 1u;
    }
    return has_source ? DTN_NMEA_OK : DTN_NMEA_ERR_TAG_NO_SOURCE;
}

/* The line text[0 .. n), LF included. */
static dtn_nmea_error_t read_line(const char *text, size_t n, dtn_nmea450_line_t *line)
{
    memset(line, 0, sizeof *line);
    if (n < 2u || text[n - 1u] != '\n' || text[n - 2u] != '\r') {
        return DTN_NMEA_ERR_NO_CRLF;
    }
    if (text[0] != '\\') {
        return DTN_NMEA_ERR_TAG_NO_SOURCE; /* no TAG block at all */
    }
    size_t close = 1u;
    while (close < n && text[close] != '\\') {
        ++close;
    }
    if (close == n) {
        return DTN_NMEA_ERR_TAG_SYNTAX;
    }
    if (close - 1u > (size_t)DTN_NMEA450_MAX_TAG_BLOCK) {
        return DTN_NMEA_ERR_TOO_LONG;
    }
    const dtn_nmea_error_t e = read_tag_block(&text[1], close - 1u, line);
    line->sentence = &text[close + 1u];
    line->sentence_length = n - close - 1u;
    return e;
}

bool dtn_nmea450_next_line(const char *datagram, size_t length, size_t *offset, dtn_nmea450_line_t *line,
                           dtn_nmea_error_t *error)
{
    if (datagram == NULL || *offset >= length) {
        return false;
    }
    const size_t begin = *offset;
    size_t end = begin;
    while (end < length && datagram[end] != '\n') {
        ++end;
    }
    end = (end < length) ? end + 1u : end; /* past the LF, if there is one */
    *offset = end;
    *error = read_line(&datagram[begin], end - begin, line);
    return true;
}
