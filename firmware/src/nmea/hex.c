/* Detune firmware — bytes as upper-case hex text (nmea_hex.h). */
#include "detune/nmea_hex.h"

static const char HEX_DIGITS[16] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};

bool dtn_hex_encode(const uint8_t *bytes, size_t count, char *text, size_t capacity)
{
    if (capacity == 0u || count > (capacity - 1u) / 2u) {
        if (capacity > 0u) {
            text[0] = '\0';
        }
        return false;
    }
    for (size_t i = 0u; i < count; ++i) {
        text[2u * i] = HEX_DIGITS[(bytes[i] >> 4u) & 0x0Fu];
        text[2u * i + 1u] = HEX_DIGITS[bytes[i] & 0x0Fu];
    }
    text[2u * count] = '\0';
    return true;
}

/* An upper-case hex digit's value into *value; false if c is not one. */
static bool digit_value(char c, uint8_t *value)
{
    for (uint8_t i = 0u; i < 16u; ++i) {
        if (HEX_DIGITS[i] == c) {
            *value = i;
            return true;
        }
    }
    return false;
}

bool dtn_hex_decode(const char *text, size_t length, uint8_t *bytes, size_t capacity, size_t *count)
{
    *count = 0u;
    if (length % 2u != 0u || length / 2u > capacity) {
        return false;
    }
    for (size_t i = 0u; i < length / 2u; ++i) {
        uint8_t high = 0u;
        uint8_t low = 0u;
        if (!digit_value(text[2u * i], &high) || !digit_value(text[2u * i + 1u], &low)) {
            return false;
        }
        bytes[i] = (uint8_t)(((uint32_t)high << 4u) | (uint32_t)low);
    }
    *count = length / 2u;
    return true;
}
