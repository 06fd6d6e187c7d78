/* Detune firmware — the layout id of a field table (field_codec.h). */
#include "field_codec.h"

#define DTN_FNV32_PRIME    16777619u
#define DTN_FIELD_NAME_MAX 96u /* longest path in a table, with room */

static uint32_t fnv1a32_byte(uint32_t h, uint8_t byte)
{
    return (h ^ byte) * DTN_FNV32_PRIME;
}

uint32_t dtn_field_hash_row(uint32_t h, const char *name, char kind, uint32_t count)
{
    uint32_t out = h;
    for (size_t c = 0u; c < DTN_FIELD_NAME_MAX && name[c] != '\0'; ++c) {
        out = fnv1a32_byte(out, (uint8_t)name[c]);
    }
    out = fnv1a32_byte(out, (uint8_t)kind);
    for (unsigned int b = 0u; b < 4u; ++b) {
        out = fnv1a32_byte(out, (uint8_t)((count >> (8u * b)) & 0xFFu));
    }
    return out;
}
