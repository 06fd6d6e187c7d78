/* Detune firmware — the serial link's configuration phase: the block in
 * $PDTN,CFG fragments, $PDTN,CFE, then the checks (link_config.h), the
 * bridge's init, and the answer $PDTN,CFA. */
#include "link_private.h"

#include "detune/nmea_alert.h"
#include "detune/nmea_decode.h"
#include "detune/nmea_hex.h"

#include "../math/real_math.h"

#include <string.h>

/* The hex field into block[at ...]; false if it is not whole bytes of upper-case hex, none, too
 * many for a line, or beyond the block's bound (DTN_LINK_CONFIG_MAX). */
static bool read_hex(dtn_link_t *link, dtn_nmea_field_t field)
{
    const size_t room = DTN_LINK_CONFIG_MAX - link->block_length;
    const size_t capacity = room < DTN_LINK_HEX_BYTES_PER_LINE ? room : DTN_LINK_HEX_BYTES_PER_LINE;
    size_t count = 0u;
    if (!dtn_hex_decode(field.text, (size_t)field.length, &link->block[link->block_length], capacity, &count) ||
        count == 0u) {
        return false;
    }
    link->block_length += count;
    return true;
}

/* A CFG refused (out of order, bad hex): the block is void; the refusal is answered once, at the
 * block's CFE, and the block's remaining CFG lines are ignored until then. */
static void void_block(dtn_link_t *link, const char *reason)
{
    link->block_length = 0u;
    if (link->block_refusal == NULL) {
        link->block_refusal = reason;
    }
}

void dtn_link_config_fragment(dtn_link_t *link, const dtn_link_io_t *io, const dtn_nmea_sentence_t *sentence)
{
    (void)io; /* a CFG is never answered by itself: CFE is */
    if (link->phase != DTN_LINK_AWAITING_CONFIG) {
        link->counters.unexpected++;
        return;
    }
    if (link->block_refusal != NULL) {
        return;
    }
    uint32_t offset = 0u;
    if (sentence->field_count != 3 || dtn_nmea_field_uint(sentence, 1, DTN_LINK_CONFIG_MAX, &offset) != DTN_NMEA_OK ||
        (size_t)offset != link->block_length) {
        void_block(link, "offset");
        return;
    }
    if (!read_hex(link, sentence->field[2])) {
        void_block(link, "hex");
    }
}

/* The decoded configuration into a fresh bridge, decoder and alerts; the name of what was
 * refused, NULL if all were accepted. */
static const char *start_bridge(dtn_link_t *link)
{
    if (dtn_bridge_init(&link->bridge, &link->config.bridge) != DTN_OK) {
        return dtn_bridge_param_name(link->bridge.refused);
    }
    if (dtn_nmea_decode_init(&link->decode, &link->config.decode) != DTN_OK) {
        return "decode";
    }
    if (link->config.heartbeat_cycles == 0u) {
        return "heartbeat_cycles";
    }
    /* the HTC's limit field: a finite angle above 0 (NaN fails the comparison too) */
    if (!(link->config.rudder_limit > DTN_R(0.0)) || !DTN_ISFINITE(link->config.rudder_limit)) {
        return "rudder_limit";
    }
    dtn_nmea_alerts_init(&link->alerts);
    (void)memset(&link->inputs, 0, sizeof link->inputs);
    (void)memset(&link->nmea, 0, sizeof link->nmea);
    link->cycles = 0u;
    return NULL;
}

static void accept_config(dtn_link_t *link, const dtn_link_io_t *io)
{
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    dtn_nmea_writer_t w;
    dtn_link_begin(&w, buffer, sizeof buffer, "CFA");
    dtn_nmea_write_text(&w, "A");
    dtn_link_send(link, io, &w);
}

void dtn_link_config_end(dtn_link_t *link, const dtn_link_io_t *io, const dtn_nmea_sentence_t *sentence)
{
    if (link->phase != DTN_LINK_AWAITING_CONFIG) {
        link->counters.unexpected++;
        return;
    }
    uint32_t length = 0u;
    const size_t received = link->block_length;
    const char *fragment_refusal = link->block_refusal;
    link->block_length = 0u; /* whatever the outcome, a next block starts at offset 0 */
    link->block_refusal = NULL;
    if (fragment_refusal != NULL) {
        dtn_link_refuse_config(link, io, fragment_refusal, NULL);
        return;
    }
    if (sentence->field_count != 2 || dtn_nmea_field_uint(sentence, 1, DTN_LINK_CONFIG_MAX, &length) != DTN_NMEA_OK ||
        (size_t)length != received) {
        dtn_link_refuse_config(link, io, "length", NULL);
        return;
    }
    const char *bad_field = NULL;
    const dtn_link_config_outcome_t outcome = dtn_link_config_decode(link->block, received, &link->config, &bad_field);
    if (outcome != DTN_LINK_CONFIG_OK) {
        dtn_link_refuse_config(link, io, dtn_link_config_outcome_name(outcome), bad_field);
        return;
    }
    const char *refused = start_bridge(link);
    if (refused != NULL) {
        dtn_link_refuse_config(link, io, "init", refused);
        return;
    }
    link->phase = DTN_LINK_RUNNING;
    accept_config(link, io);
    link->cycle_busy_ns = 0u;               /* the first cycle's cost starts after CFA: */
    link->line_start_ns = DTN_LINK_NO_LINE; /* not with this line */
}
