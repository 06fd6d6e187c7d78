/* The bounded NMEA 0183 writer (nmea_encode.h): fields, fixed-point numbers, checksum. */
#include "detune/nmea_encode.h"

#include "../math/real_math.h"
#include "nmea_private.h"

#define MAX_FIXED DTN_R(1.0e15) /* |value| * 10^decimals below this: digits exact in an int64 */

/* Room for `n` more characters plus the `*hh` CR LF every sentence ends with. */
static bool room_for(dtn_nmea_writer_t *w, size_t n)
{
    const size_t limit = (w->capacity < (size_t)DTN_NMEA_MAX_LENGTH) ? w->capacity : (size_t)DTN_NMEA_MAX_LENGTH;
    if (w->error == DTN_NMEA_OK && w->length + n + 5u > limit) {
        w->error = DTN_NMEA_ERR_BUFFER;
    }
    return w->error == DTN_NMEA_OK;
}

static void put(dtn_nmea_writer_t *w, char c)
{
    if (room_for(w, 1u)) {
        w->buffer[w->length] = c;
        w->length += 1u;
    }
}

void dtn_nmea_write_begin(dtn_nmea_writer_t *w, char *buffer, size_t capacity, char start, const char *address)
{
    w->buffer = buffer;
    w->capacity = (buffer == NULL) ? 0u : capacity;
    w->length = 0u;
    w->error = DTN_NMEA_OK;
    put(w, start);
    for (const char *p = address; p != NULL && *p != '\0'; ++p) {
        put(w, *p);
    }
}

static bool is_field_char(char c)
{
    return c >= ' ' && c <= '}' && c != '$' && c != '!' && c != '*' && c != '\\' && c != ',';
}

void dtn_nmea_write_text(dtn_nmea_writer_t *w, const char *text)
{
    put(w, ',');
    for (const char *p = text; *p != '\0' && w->error == DTN_NMEA_OK; ++p) {
        if (!is_field_char(*p)) {
            w->error = DTN_NMEA_ERR_FIELD_SYNTAX;
        }
        put(w, *p);
    }
}

void dtn_nmea_write_char(dtn_nmea_writer_t *w, char c)
{
    const char text[2] = {c, '\0'};
    dtn_nmea_write_text(w, text);
}

void dtn_nmea_write_empty(dtn_nmea_writer_t *w)
{
    put(w, ',');
}

/* The digits of `v`, at least `min_digits` of them, with a `.` before the last `decimals`. */
static void put_digits(dtn_nmea_writer_t *w, uint64_t v, int min_digits, int decimals)
{
    char digits[20];
    int n = 0;
    do {
        digits[n] = (char)((uint32_t)'0' + (uint32_t)(v % 10u));
        n += 1;
        v /= 10u;
    } while ((v != 0u || n < min_digits || n <= decimals) && n < (int)sizeof digits);
    for (int i = n - 1; i >= 0; --i) {
        put(w, digits[i]);
        if (i == decimals && decimals > 0) {
            put(w, '.');
        }
    }
}

void dtn_nmea_write_fixed(dtn_nmea_writer_t *w, dtn_real_t value, int decimals)
{
    static const dtn_real_t SCALE[7] = {DTN_R(1.0),     DTN_R(10.0),     DTN_R(100.0),    DTN_R(1000.0),
                                        DTN_R(10000.0), DTN_R(100000.0), DTN_R(1000000.0)};
    put(w, ',');
    const bool decimals_ok = decimals >= 0 && decimals <= 6;
    if (!decimals_ok || !DTN_ISFINITE(value) || DTN_FABS(value) * SCALE[decimals_ok ? decimals : 0] >= MAX_FIXED) {
        w->error = (w->error == DTN_NMEA_OK) ? DTN_NMEA_ERR_FIELD_RANGE : w->error;
        return;
    }
    const dtn_real_t scaled = DTN_FLOOR(DTN_FABS(value) * SCALE[decimals] + DTN_R(0.5));
    const uint64_t units = (uint64_t)scaled; /* < 10^15 + 1 */
    if (value < DTN_R(0.0) && units != 0u) {
        put(w, '-'); /* never "-0.0" */
    }
    put_digits(w, units, 1, decimals);
}

void dtn_nmea_write_fixed_or_empty(dtn_nmea_writer_t *w, dtn_real_t value, int decimals)
{
    if (DTN_ISFINITE(value)) {
        dtn_nmea_write_fixed(w, value, decimals);
    } else {
        dtn_nmea_write_empty(w);
    }
}

void dtn_nmea_write_uint(dtn_nmea_writer_t *w, uint32_t value, int min_digits)
{
    put(w, ',');
    put_digits(w, value, (min_digits > 10) ? 10 : min_digits, 0);
}

void dtn_nmea_write_uint64(dtn_nmea_writer_t *w, uint64_t value)
{
    put(w, ',');
    put_digits(w, value, 1, 0);
}

dtn_nmea_error_t dtn_nmea_write_end(dtn_nmea_writer_t *w)
{
    static const char HEX[16] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};
    if (w->error != DTN_NMEA_OK) {
        return w->error;
    }
    if (w->length < 1u) {
        w->error = DTN_NMEA_ERR_BUFFER;
        return w->error;
    }
    const uint8_t sum = dtn_nmea_checksum(&w->buffer[1], w->length - 1u);
    const char tail[5] = {'*', HEX[sum >> 4], HEX[sum & 0x0Fu], '\r', '\n'};
    /* room_for reserved these five characters for every sentence begun */
    for (size_t i = 0u; i < sizeof tail; ++i) {
        w->buffer[w->length + i] = tail[i];
    }
    w->length += sizeof tail;
    return DTN_NMEA_OK;
}

void dtn_nmea_begin_talker(dtn_nmea_writer_t *w, char *buffer, size_t capacity, const char *talker,
                           const char *formatter)
{
    const bool ok = talker != NULL && talker[0] != '\0' && talker[1] != '\0' && talker[2] == '\0';
    const char address[6] = {ok ? talker[0] : '?', ok ? talker[1] : '?', formatter[0],
                             formatter[1],         formatter[2],         '\0'};
    dtn_nmea_write_begin(w, buffer, capacity, '$', address);
    if (!ok) {
        w->error = DTN_NMEA_ERR_ADDRESS;
    }
}

dtn_nmea_error_t dtn_nmea_finish(dtn_nmea_writer_t *w, size_t *length)
{
    const dtn_nmea_error_t e = dtn_nmea_write_end(w);
    *length = (e == DTN_NMEA_OK) ? w->length : 0u;
    return e;
}
