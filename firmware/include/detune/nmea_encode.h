/* Detune firmware — NMEA 0183 sentences written by the bridge: a bounded
 * writer (no stdio: numbers formatted here, fixed-point), the set-points (HTC
 * for the rudder order or the heading to steer, the proprietary $PDTN,SSP for
 * the shaft speed) and the proprietary $PDTN,STA status for a display.
 *
 * A writer never produces more than 82 characters: a field that would make
 * the sentence longer, or longer than the caller's buffer, fails the whole
 * sentence with DTN_NMEA_ERR_BUFFER; every sentence ends `*hh` CR LF with its
 * checksum. Errors are sticky: the first one is kept and dtn_nmea_write_end()
 * returns it. The output is not NUL-terminated. docs/nmea.md has every field
 * of the sentences written.
 */
#ifndef DETUNE_NMEA_ENCODE_H
#define DETUNE_NMEA_ENCODE_H

#include <stddef.h>

#include "detune/bridge.h"
#include "detune/nmea_sentence.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    char *buffer;
    size_t capacity; /* at most DTN_NMEA_MAX_LENGTH is used */
    size_t length;
    dtn_nmea_error_t error; /* the first failure, DTN_NMEA_OK while none */
} dtn_nmea_writer_t;

/* Starts a sentence: `start` ('$'), then `address` ("IIHTC", "PDTN"). */
void dtn_nmea_write_begin(dtn_nmea_writer_t *w, char *buffer, size_t capacity, char start, const char *address);
/* `,` and then the field's characters (printable, none of `$ ! * \ ~ ,`: else FIELD_SYNTAX). */
void dtn_nmea_write_text(dtn_nmea_writer_t *w, const char *text);
void dtn_nmea_write_char(dtn_nmea_writer_t *w, char c);
void dtn_nmea_write_empty(dtn_nmea_writer_t *w);
/* `value` rounded to `decimals` (0 ... 6) places, half away from zero;
 * FIELD_RANGE if not finite or |value| * 10^decimals >= 10^15. */
void dtn_nmea_write_fixed(dtn_nmea_writer_t *w, dtn_real_t value, int decimals);
/* As dtn_nmea_write_fixed, but an empty field ("not available") if `value` is not finite. */
void dtn_nmea_write_fixed_or_empty(dtn_nmea_writer_t *w, dtn_real_t value, int decimals);
/* Decimal digits, zero-padded to at least `min_digits` (0 ... 10). */
void dtn_nmea_write_uint(dtn_nmea_writer_t *w, uint32_t value, int min_digits);
/* All the decimal digits of a 64-bit count (1 ... 20). */
void dtn_nmea_write_uint64(dtn_nmea_writer_t *w, uint64_t value);
/* `*hh` CR LF. Returns the writer's error; on DTN_NMEA_OK, w->length characters are the sentence. */
dtn_nmea_error_t dtn_nmea_write_end(dtn_nmea_writer_t *w);

/* ---- set-points ---- */

/* HTC, rudder order: override V, rudder |delta| in degrees (0.1) with its
 * direction (the bridge's positive rudder angle is to port: L), steering mode
 * R, rudder limit in degrees, heading reference T, status A. */
dtn_nmea_error_t dtn_nmea_write_htc_rudder(char *buffer, size_t capacity, size_t *length, const char *talker,
                                           dtn_real_t rudder_angle, dtn_real_t rudder_limit);
/* HTC, heading to steer: steering mode H, turn mode N, heading in degrees
 * [0, 360) (0.1), rudder limit in degrees, heading reference T, status A. */
dtn_nmea_error_t dtn_nmea_write_htc_heading(char *buffer, size_t capacity, size_t *length, const char *talker,
                                            dtn_real_t heading, dtn_real_t rudder_limit);
/* $PDTN,SSP,<shaft>,<rev/min, 0.1, signed>,<A|V>: the shaft-speed set-point
 * (rev/s in), V when `valid` is false (hold the last one). */
dtn_nmea_error_t dtn_nmea_write_shaft_setpoint(char *buffer, size_t capacity, size_t *length, uint32_t shaft,
                                               dtn_real_t shaft_speed, bool valid);
/* $PDTN,STA,<mode 0|1>,<roll amplitude deg 0.1>,<omega_e rad/s 0.001>,<omega_e/omega_phi 0.001>,
 * <speed set-point m/s 0.01>,<heading set-point deg (-180, 180] 0.1>,<alarm bits, 8 hex digits>. */
dtn_nmea_error_t dtn_nmea_write_status(char *buffer, size_t capacity, size_t *length,
                                       const dtn_bridge_status_t *status);

#ifdef __cplusplus
}
#endif

#endif
