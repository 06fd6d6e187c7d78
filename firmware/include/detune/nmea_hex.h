/* Detune firmware — bytes as upper-case hexadecimal text, the one encoder and decoder of the
 * serial link's binary fields ($PDTN,CFG / $PDTN,OUT data, the HEL layout id: docs/pil.md), for
 * the target and the host alike. Upper case only: a lower-case digit is refused, so that a
 * record has one text. */
#ifndef DETUNE_NMEA_HEX_H
#define DETUNE_NMEA_HEX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* `count` bytes as 2 count digits, most significant nibble first, NUL-terminated in `text`;
 * false (text empty, if it has room for that) if `capacity` < 2 count + 1. */
bool dtn_hex_encode(const uint8_t *bytes, size_t count, char *text, size_t capacity);

/* `length` characters of upper-case hex into `bytes` (*count = length / 2); false, *count 0 and
 * nothing promised of `bytes`, if length is odd, a character is not 0-9 A-F, or the bytes would
 * be more than `capacity`. */
bool dtn_hex_decode(const char *text, size_t length, uint8_t *bytes, size_t capacity, size_t *count);

#ifdef __cplusplus
}
#endif

#endif
