/* Detune firmware — bounded little-endian byte streams: the one writer and
 * reader of every fixed-layout record (the checkpoint, the serial link's
 * configuration block and output record). Every real travels as an IEEE-754
 * double whatever dtn_real_t is, so a record means the same in the float and
 * the double build and on every processor. */
#ifndef DETUNE_BYTE_STREAM_H
#define DETUNE_BYTE_STREAM_H

#include <stddef.h>
#include <stdint.h>

#include "detune/types.h"

typedef struct {
    uint8_t *bytes;
    size_t capacity;
    size_t at; /* bytes written; never beyond capacity */
} dtn_byte_writer_t;

typedef struct {
    const uint8_t *bytes;
    size_t size;
    size_t at;          /* bytes read; never beyond size (reads past it give 0) */
    bool finite;        /* every real read so far was finite */
    bool representable; /* every finite double read so far is finite as a dtn_real_t */
    bool numeric;       /* no real read so far was a NaN (an infinity may be a legitimate bound) */
} dtn_byte_reader_t;

/* The low `count` (<= 8) bytes of v, least significant first. */
void dtn_byte_put(dtn_byte_writer_t *w, uint64_t v, size_t count);
void dtn_byte_put_real(dtn_byte_writer_t *w, dtn_real_t v);

uint64_t dtn_byte_get(dtn_byte_reader_t *r, size_t count);
dtn_real_t dtn_byte_get_real(dtn_byte_reader_t *r);

#endif
