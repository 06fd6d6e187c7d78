/* Private to firmware/src/nmea: what the decoders share. */
#ifndef DETUNE_NMEA_PRIVATE_H
#define DETUNE_NMEA_PRIVATE_H

#include "detune/nmea_decode.h"

/* GGA/RMC position fields (latitude at lat_field, its N/S after it, longitude
 * and E/W after that) into reading->value[0..1] (north, east). */
dtn_nmea_error_t dtn_nmea_decode_position(const dtn_nmea_decode_state_t *state, const dtn_nmea_sentence_t *sentence,
                                          int lat_field, dtn_nmea_reading_t *reading);

/* Reference point of the projection into the state (params checked). */
void dtn_nmea_position_init(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params);

#endif
