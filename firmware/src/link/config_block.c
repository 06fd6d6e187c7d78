/* Detune firmware — the serial link's configuration block (link_config.h):
 * header, the table's fields (config_fields.h), CRC-32. */
#include "detune/link_config.h"

#include "detune/checkpoint.h"

#include "config_fields.h"
#include "field_codec.h"

#define DTN_LINK_CONFIG_CRC_BYTES 4u
#define DTN_LINK_CONFIG_PAYLOAD                                                                                    \
    (0u DTN_LINK_CONFIG_FIELDS(DTN_FIELD_SIZE_REAL, DTN_FIELD_SIZE_ENUM, DTN_FIELD_SIZE_WORD, DTN_FIELD_SIZE_WORD, \
                               DTN_FIELD_SIZE_BOOL))

const char *dtn_link_config_outcome_name(dtn_link_config_outcome_t outcome)
{
    switch (outcome) {
    case DTN_LINK_CONFIG_OK:
        return "ok";
    case DTN_LINK_CONFIG_LENGTH:
        return "length";
    case DTN_LINK_CONFIG_MAGIC_BAD:
        return "magic";
    case DTN_LINK_CONFIG_VERSION_BAD:
        return "version";
    case DTN_LINK_CONFIG_LAYOUT_BAD:
        return "layout";
    case DTN_LINK_CONFIG_CRC_BAD:
        return "crc";
    case DTN_LINK_CONFIG_VALUE_BAD:
        return "value";
    default:
        return "?";
    }
}

uint32_t dtn_link_config_layout_id(void)
{
    uint32_t h = DTN_FIELD_HASH_START;
    DTN_LINK_CONFIG_FIELDS(DTN_FIELD_HASH_REAL, DTN_FIELD_HASH_ENUM, DTN_FIELD_HASH_I32, DTN_FIELD_HASH_U32,
                           DTN_FIELD_HASH_BOOL)
    return h;
}

size_t dtn_link_config_size(void)
{
    return DTN_LINK_CONFIG_HEADER + DTN_LINK_CONFIG_PAYLOAD + DTN_LINK_CONFIG_CRC_BYTES;
}

static void put_fields(dtn_byte_writer_t *w, const dtn_link_config_t *rec){
    DTN_LINK_CONFIG_FIELDS(DTN_FIELD_PUT_REAL, DTN_FIELD_PUT_ENUM, DTN_FIELD_PUT_I32, DTN_FIELD_PUT_U32,
                           DTN_FIELD_PUT_BOOL)}

size_t dtn_link_config_encode(const dtn_link_config_t *config, uint8_t *out, size_t capacity)
{
    const size_t size = dtn_link_config_size();
    if (config == NULL || out == NULL || capacity < size) {
        return 0u;
    }
    dtn_byte_writer_t w = {out, capacity, 0u};
    dtn_byte_put(&w, DTN_LINK_CONFIG_MAGIC, 4u);
    dtn_byte_put(&w, DTN_LINK_CONFIG_VERSION, 4u);
    dtn_byte_put(&w, dtn_link_config_layout_id(), 4u);
    dtn_byte_put(&w, DTN_LINK_CONFIG_PAYLOAD, 4u);
    put_fields(&w, config);
    dtn_byte_put(&w, dtn_checkpoint_crc32(out, w.at), DTN_LINK_CONFIG_CRC_BYTES);
    return w.at;
}

/* The header and the CRC, in the order a receiver can tell them apart. */
static dtn_link_config_outcome_t check_frame(const uint8_t *block, size_t length)
{
    if (block == NULL || length < DTN_LINK_CONFIG_HEADER + DTN_LINK_CONFIG_CRC_BYTES || length > DTN_LINK_CONFIG_MAX) {
        return DTN_LINK_CONFIG_LENGTH;
    }
    dtn_byte_reader_t r = {block, length, 0u, true, true, true};
    if (dtn_byte_get(&r, 4u) != DTN_LINK_CONFIG_MAGIC) {
        return DTN_LINK_CONFIG_MAGIC_BAD;
    }
    if (dtn_byte_get(&r, 4u) != DTN_LINK_CONFIG_VERSION) {
        return DTN_LINK_CONFIG_VERSION_BAD;
    }
    if (dtn_byte_get(&r, 4u) != dtn_link_config_layout_id()) {
        return DTN_LINK_CONFIG_LAYOUT_BAD;
    }
    const uint64_t payload = dtn_byte_get(&r, 4u);
    if (payload != DTN_LINK_CONFIG_PAYLOAD || length != dtn_link_config_size()) {
        return DTN_LINK_CONFIG_LENGTH;
    }
    dtn_byte_reader_t crc = {block, length, length - DTN_LINK_CONFIG_CRC_BYTES, true, true, true};
    if (dtn_byte_get(&crc, DTN_LINK_CONFIG_CRC_BYTES) !=
        dtn_checkpoint_crc32(block, length - DTN_LINK_CONFIG_CRC_BYTES)) {
        return DTN_LINK_CONFIG_CRC_BAD;
    }
    return DTN_LINK_CONFIG_OK;
}

/* The first field no host writes, NULL if none. `rec` is not touched (the check pass stores nothing). */
static const char *first_bad_field(dtn_byte_reader_t *r)
{
    const char *bad = NULL;
    DTN_LINK_CONFIG_FIELDS(DTN_FIELD_CHECK_REAL, DTN_FIELD_CHECK_ENUM, DTN_FIELD_CHECK_WORD, DTN_FIELD_CHECK_WORD,
                           DTN_FIELD_CHECK_BOOL)
    return bad;
}

static void get_fields(dtn_byte_reader_t *r, dtn_link_config_t *rec){
    DTN_LINK_CONFIG_FIELDS(DTN_FIELD_GET_REAL, DTN_FIELD_GET_ENUM, DTN_FIELD_GET_I32, DTN_FIELD_GET_U32,
                           DTN_FIELD_GET_BOOL)}

dtn_link_config_outcome_t
    dtn_link_config_decode(const uint8_t *block, size_t length, dtn_link_config_t *config, const char **bad_field)
{
    if (bad_field != NULL) {
        *bad_field = NULL;
    }
    const dtn_link_config_outcome_t frame = check_frame(block, length);
    if (frame != DTN_LINK_CONFIG_OK || config == NULL) {
        return frame != DTN_LINK_CONFIG_OK ? frame : DTN_LINK_CONFIG_LENGTH;
    }
    dtn_byte_reader_t check = {block, length - DTN_LINK_CONFIG_CRC_BYTES, DTN_LINK_CONFIG_HEADER, true, true, true};
    const char *bad = first_bad_field(&check);
    if (bad != NULL) {
        if (bad_field != NULL) {
            *bad_field = bad;
        }
        return DTN_LINK_CONFIG_VALUE_BAD;
    }
    dtn_byte_reader_t store = {block, length - DTN_LINK_CONFIG_CRC_BYTES, DTN_LINK_CONFIG_HEADER, true, true, true};
    get_fields(&store, config);
    return DTN_LINK_CONFIG_OK;
}
