/* Private to firmware/src/nmea: what the decoders share. */
#ifndef DETUNE_NMEA_PRIVATE_H
#define DETUNE_NMEA_PRIVATE_H

#include "detune/nmea_decode.h"
#include "detune/nmea_encode.h"

/* True if the NUL-terminated texts a and b are equal (the firmware links no
 * strcmp: its allow-list of library functions is libm and mem*). */
bool dtn_nmea_text_equal(const char *a, const char *b);

/* GGA/RMC position fields (latitude at lat_field, its N/S after it, longitude
 * and E/W after that) into reading->value[0..1] (north, east). */
dtn_nmea_error_t dtn_nmea_decode_position(const dtn_nmea_decode_state_t *state, const dtn_nmea_sentence_t *sentence,
                                          int lat_field, dtn_nmea_reading_t *reading);

/* Reference point of the projection into the state (params checked). */
void dtn_nmea_position_init(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params);

/* A standard sentence `$` + talker (two characters, else ADDRESS) + formatter (three). */
void dtn_nmea_begin_talker(dtn_nmea_writer_t *w, char *buffer, size_t capacity, const char *talker,
                           const char *formatter);
/* dtn_nmea_write_end, and the length written (0 on failure). */
dtn_nmea_error_t dtn_nmea_finish(dtn_nmea_writer_t *w, size_t *length);

#endif
