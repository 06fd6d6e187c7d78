/* Detune firmware — the layout id of a field table (field_codec.h). */
#include "field_codec.h"

#define DTN_FNV32_OFFSET   2166136261u
#define DTN_FNV32_PRIME    16777619u
#define DTN_FIELD_NAME_MAX 96u /* longest path in a table, with room */

static uint32_t fnv1a32_byte(uint32_t h, uint8_t byte)
{
    return (h ^ byte) * DTN_FNV32_PRIME;
}

uint32_t dtn_field_layout_id(const dtn_field_name_t *rows, size_t count)
{
    uint32_t h = DTN_FNV32_OFFSET;
    for (size_t i = 0u; i < count; ++i) {
        const char *name = rows[i].name;
        for (size_t c = 0u; c < DTN_FIELD_NAME_MAX && name[c] != '\0'; ++c) {
            h = fnv1a32_byte(h, (uint8_t)name[c]);
        }
        h = fnv1a32_byte(h, (uint8_t)rows[i].kind);
        for (unsigned int b = 0u; b < 4u; ++b) {
            h = fnv1a32_byte(h, (uint8_t)((rows[i].count >> (8u * b)) & 0xFFu));
        }
    }
    return h;
}
