/* Detune firmware — the serial link's output record (link.h): magic "DTNO",
 * version, payload length, the table's fields (output_fields.h), CRC-32. */
#include "detune/link.h"

#include "detune/checkpoint.h"

#include "field_codec.h"
#include "output_fields.h"

#define DTN_LINK_OUTPUT_HEADER    12u /* magic, version, payload length */
#define DTN_LINK_OUTPUT_CRC_BYTES 4u
#define DTN_LINK_OUTPUT_PAYLOAD                                                                                    \
    (0u DTN_LINK_OUTPUT_FIELDS(DTN_FIELD_SIZE_REAL, DTN_FIELD_SIZE_ENUM, DTN_FIELD_SIZE_WORD, DTN_FIELD_SIZE_WORD, \
                               DTN_FIELD_SIZE_BOOL))
#define DTN_LINK_OUTPUT_SIZE (DTN_LINK_OUTPUT_HEADER + DTN_LINK_OUTPUT_PAYLOAD + DTN_LINK_OUTPUT_CRC_BYTES)

static void put_fields(dtn_byte_writer_t *w, const dtn_link_output_t *rec){
    DTN_LINK_OUTPUT_FIELDS(DTN_FIELD_PUT_REAL, DTN_FIELD_PUT_ENUM, DTN_FIELD_PUT_I32, DTN_FIELD_PUT_U32,
                           DTN_FIELD_PUT_BOOL)}

size_t dtn_link_output_encode(const dtn_link_output_t *output, uint8_t *out, size_t capacity)
{
    if (output == NULL || out == NULL || capacity < DTN_LINK_OUTPUT_SIZE) {
        return 0u;
    }
    dtn_byte_writer_t w = {out, capacity, 0u};
    dtn_byte_put(&w, DTN_LINK_OUTPUT_MAGIC, 4u);
    dtn_byte_put(&w, DTN_LINK_OUTPUT_VERSION, 4u);
    dtn_byte_put(&w, DTN_LINK_OUTPUT_PAYLOAD, 4u);
    put_fields(&w, output);
    dtn_byte_put(&w, dtn_checkpoint_crc32(out, w.at), DTN_LINK_OUTPUT_CRC_BYTES);
    return w.at;
}

static dtn_link_config_outcome_t check_frame(const uint8_t *record, size_t length)
{
    if (record == NULL || length < DTN_LINK_OUTPUT_HEADER + DTN_LINK_OUTPUT_CRC_BYTES) {
        return DTN_LINK_CONFIG_LENGTH;
    }
    dtn_byte_reader_t r = {record, length, 0u, true, true, true};
    if (dtn_byte_get(&r, 4u) != DTN_LINK_OUTPUT_MAGIC) {
        return DTN_LINK_CONFIG_MAGIC_BAD;
    }
    if (dtn_byte_get(&r, 4u) != DTN_LINK_OUTPUT_VERSION) {
        return DTN_LINK_CONFIG_VERSION_BAD;
    }
    if (dtn_byte_get(&r, 4u) != DTN_LINK_OUTPUT_PAYLOAD || length != DTN_LINK_OUTPUT_SIZE) {
        return DTN_LINK_CONFIG_LENGTH;
    }
    dtn_byte_reader_t crc = {record, length, length - DTN_LINK_OUTPUT_CRC_BYTES, true, true, true};
    if (dtn_byte_get(&crc, DTN_LINK_OUTPUT_CRC_BYTES) !=
        dtn_checkpoint_crc32(record, length - DTN_LINK_OUTPUT_CRC_BYTES)) {
        return DTN_LINK_CONFIG_CRC_BAD;
    }
    return DTN_LINK_CONFIG_OK;
}

static const char *first_bad_field(dtn_byte_reader_t *r)
{
    const char *bad = NULL;
    DTN_LINK_OUTPUT_FIELDS(DTN_FIELD_CHECK_REAL, DTN_FIELD_CHECK_ENUM, DTN_FIELD_CHECK_WORD, DTN_FIELD_CHECK_WORD,
                           DTN_FIELD_CHECK_BOOL)
    return bad;
}

static void get_fields(dtn_byte_reader_t *r, dtn_link_output_t *rec){
    DTN_LINK_OUTPUT_FIELDS(DTN_FIELD_GET_REAL, DTN_FIELD_GET_ENUM, DTN_FIELD_GET_I32, DTN_FIELD_GET_U32,
                           DTN_FIELD_GET_BOOL)}

dtn_link_config_outcome_t dtn_link_output_decode(const uint8_t *record, size_t length, dtn_link_output_t *output)
{
    const dtn_link_config_outcome_t frame = check_frame(record, length);
    if (frame != DTN_LINK_CONFIG_OK || output == NULL) {
        return frame != DTN_LINK_CONFIG_OK ? frame : DTN_LINK_CONFIG_LENGTH;
    }
    dtn_byte_reader_t check = {record, length - DTN_LINK_OUTPUT_CRC_BYTES, DTN_LINK_OUTPUT_HEADER, true, true, true};
    if (first_bad_field(&check) != NULL) {
        return DTN_LINK_CONFIG_VALUE_BAD;
    }
    dtn_byte_reader_t store = {record, length - DTN_LINK_OUTPUT_CRC_BYTES, DTN_LINK_OUTPUT_HEADER, true, true, true};
    get_fields(&store, output);
    return DTN_LINK_CONFIG_OK;
}
