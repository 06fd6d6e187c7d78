/* NMEA 0183 fields: numbers, integers and letters, without overflow on any
 * field length (nmea_sentence.h). */
#include "detune/nmea_sentence.h"

#include "../math/real_math.h"

#define MAX_DIGITS 18 /* 10^18 - 1 < INT64_MAX: 18 decimal digits never overflow */

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

/* Reads the digits of text[*i ..) into `out`, every one of them checked.
 * Integer part: all significant digits must fit in MAX_DIGITS (else the value
 * is >= 10^18: FIELD_RANGE). Fraction: digits past MAX_DIGITS significant ones,
 * or past 10^-18, are dropped: they are beyond what any dtn_real_t holds. */
static dtn_nmea_error_t read_digits(const char *text, size_t n, size_t *i, bool fraction, int *kept,
                                    dtn_nmea_decimal_t *out)
{
    for (; *i < n && is_digit(text[*i]); ++*i) {
        const int64_t digit = (int64_t)text[*i] - (int64_t)'0';
        const bool significant = out->digits != 0 || digit != 0;
        if (*kept == MAX_DIGITS || (fraction && out->scale == MAX_DIGITS)) {
            if (!fraction && significant) {
                return DTN_NMEA_ERR_FIELD_RANGE;
            }
            continue;
        }
        out->digits = out->digits * 10 + digit;
        *kept += significant ? 1 : 0;
        out->scale += fraction ? 1 : 0;
    }
    return DTN_NMEA_OK;
}

dtn_nmea_error_t dtn_nmea_field_decimal(dtn_nmea_field_t field, dtn_nmea_decimal_t *out)
{
    const char *t = field.text;
    const size_t n = field.length;
    out->negative = false;
    out->digits = 0;
    out->scale = 0;
    if (n == 0u) {
        return DTN_NMEA_ERR_FIELD_EMPTY;
    }
    size_t i = 0u;
    if (t[0] == '-' || t[0] == '+') {
        out->negative = t[0] == '-';
        i = 1u;
    }
    const size_t integer_begin = i;
    int kept = 0;
    dtn_nmea_error_t e = read_digits(t, n, &i, false, &kept, out);
    size_t digit_count = i - integer_begin;
    if (e == DTN_NMEA_OK && i < n && t[i] == '.') {
        i += 1u;
        const size_t fraction_begin = i;
        e = read_digits(t, n, &i, true, &kept, out);
        digit_count += i - fraction_begin;
    }
    if (e != DTN_NMEA_OK) {
        return e;
    }
    return (i == n && digit_count > 0u) ? DTN_NMEA_OK : DTN_NMEA_ERR_FIELD_SYNTAX;
}

dtn_real_t dtn_nmea_decimal_value(const dtn_nmea_decimal_t *decimal)
{
    /* 10^0 ... 10^18, exact in double (10^22 is the last that is); in float each
     * entry is the nearest float, a relative error of 3e-8 at most. */
    static const dtn_real_t POWER_OF_TEN[MAX_DIGITS + 1] = {
        DTN_R(1e0),  DTN_R(1e1),  DTN_R(1e2),  DTN_R(1e3),  DTN_R(1e4),  DTN_R(1e5),  DTN_R(1e6),
        DTN_R(1e7),  DTN_R(1e8),  DTN_R(1e9),  DTN_R(1e10), DTN_R(1e11), DTN_R(1e12), DTN_R(1e13),
        DTN_R(1e14), DTN_R(1e15), DTN_R(1e16), DTN_R(1e17), DTN_R(1e18)};
    const dtn_real_t magnitude = (dtn_real_t)decimal->digits / POWER_OF_TEN[decimal->scale];
    return decimal->negative ? -magnitude : magnitude;
}

dtn_nmea_error_t dtn_nmea_field_real(const dtn_nmea_sentence_t *sentence, int index, dtn_real_t *out)
{
    if (index < 0 || index >= sentence->field_count) {
        return DTN_NMEA_ERR_FIELD_COUNT;
    }
    dtn_nmea_decimal_t d;
    const dtn_nmea_error_t e = dtn_nmea_field_decimal(sentence->field[index], &d);
    if (e == DTN_NMEA_OK) {
        *out = dtn_nmea_decimal_value(&d);
    }
    return e;
}

dtn_nmea_error_t dtn_nmea_field_uint(const dtn_nmea_sentence_t *sentence, int index, uint32_t max, uint32_t *out)
{
    if (index < 0 || index >= sentence->field_count) {
        return DTN_NMEA_ERR_FIELD_COUNT;
    }
    const dtn_nmea_field_t f = sentence->field[index];
    if (f.length == 0u) {
        return DTN_NMEA_ERR_FIELD_EMPTY;
    }
    uint32_t value = 0u;
    for (size_t i = 0u; i < f.length; ++i) {
        if (!is_digit(f.text[i])) {
            return DTN_NMEA_ERR_FIELD_SYNTAX;
        }
        const uint32_t digit = (uint32_t)f.text[i] - (uint32_t)'0';
        if (digit > max || value > (max - digit) / 10u) {
            return DTN_NMEA_ERR_FIELD_RANGE; /* value * 10 + digit > max, tested without overflow */
        }
        value = value * 10u + digit;
    }
    *out = value;
    return DTN_NMEA_OK;
}

dtn_nmea_error_t dtn_nmea_field_char(const dtn_nmea_sentence_t *sentence, int index, char *out)
{
    if (index < 0 || index >= sentence->field_count) {
        return DTN_NMEA_ERR_FIELD_COUNT;
    }
    const dtn_nmea_field_t f = sentence->field[index];
    if (f.length == 0u) {
        return DTN_NMEA_ERR_FIELD_EMPTY;
    }
    if (f.length != 1u) {
        return DTN_NMEA_ERR_FIELD_SYNTAX;
    }
    *out = f.text[0];
    return DTN_NMEA_OK;
}

bool dtn_nmea_field_present(const dtn_nmea_sentence_t *sentence, int index)
{
    return index >= 0 && index < sentence->field_count && sentence->field[index].length > 0u;
}
