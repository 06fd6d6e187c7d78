/* Detune firmware — bounded little-endian byte streams (byte_stream.h). */
#include "byte_stream.h"

#include <string.h>

#include "real_math.h"

void dtn_byte_put(dtn_byte_writer_t *w, uint64_t v, size_t count)
{
    uint64_t rest = v;
    for (size_t i = 0u; i < count && i < 8u && w->at < w->capacity; ++i) {
        w->bytes[w->at] = (uint8_t)(rest & 0xFFu);
        rest >>= 8u;
        w->at++;
    }
}

void dtn_byte_put_real(dtn_byte_writer_t *w, dtn_real_t v)
{
    const double d = (double)v;
    uint64_t bits = 0u;
    (void)memcpy(&bits, &d, sizeof bits);
    dtn_byte_put(w, bits, 8u);
}

uint64_t dtn_byte_get(dtn_byte_reader_t *r, size_t count)
{
    uint64_t v = 0u;
    unsigned int shift = 0u;
    for (size_t i = 0u; i < count && i < 8u && r->at < r->size; ++i) {
        const uint64_t byte = r->bytes[r->at];
        v |= byte << shift;
        shift += 8u;
        r->at++;
    }
    return v;
}

dtn_real_t dtn_byte_get_real(dtn_byte_reader_t *r)
{
    const uint64_t bits = dtn_byte_get(r, 8u);
    double d = 0.0;
    (void)memcpy(&d, &bits, sizeof d);
    const dtn_real_t v = (dtn_real_t)d;
    if (!DTN_ISFINITE(v)) {
        r->finite = false;
        r->numeric = r->numeric && !DTN_ISNAN(v);
        /* a finite double too large for a float: the float build cannot hold it */
        if (DTN_ISFINITE(d)) {
            r->representable = false;
        }
    }
    return v;
}
