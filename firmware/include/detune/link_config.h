/* Detune firmware — the configuration block of the serial link (docs/pil.md):
 * everything a bridge computer on its own processor must be told before its
 * first cycle, as bytes that mean the same on every processor and compiler.
 *
 * Never a copy of a struct: the host's and the target's layouts (padding, enum
 * sizes, dtn_real_t float or double) may differ. Instead a header (magic
 * "DTNL", format version, layout id, payload length), then every field of
 * dtn_link_config_t in the order of one table (src/link/config_fields.h): a
 * real as an IEEE-754 double, an enum or integer as 32 bits, a bool as one
 * byte 0 or 1, all little-endian; then the CRC-32 (dtn_checkpoint_crc32) of
 * everything before it. The layout id is the FNV-1a 32 of the table's field
 * names and kinds, so a target built with another table refuses the block
 * even at the same version.
 */
#ifndef DETUNE_LINK_CONFIG_H
#define DETUNE_LINK_CONFIG_H

#include <stddef.h>
#include <stdint.h>

#include "detune/bridge.h"
#include "detune/nmea_decode.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_LINK_CONFIG_MAGIC   0x4C4E5444u /* "DTNL" in the block's first four bytes */
#define DTN_LINK_CONFIG_VERSION 1u
#define DTN_LINK_CONFIG_HEADER  16u   /* magic, version, layout id, payload length */
#define DTN_LINK_CONFIG_MAX     8192u /* bytes: a bound on the whole block, CRC included */

/* How the target's cycles are timed. */
typedef enum {
    DTN_LINK_LOCKSTEP = 0, /* one cycle per $PDTN,CYC, stamped with its time; samples with their TAG c: time */
    DTN_LINK_REALTIME = 1  /* one cycle per dt of its own clock; samples stamped on arrival */
} dtn_link_timing_t;

typedef struct {
    dtn_bridge_params_t bridge;      /* as dtn_bridge_init takes them (derived already) */
    dtn_nmea_decode_params_t decode; /* the sensor sentences' reference point, rudder scale, shaft */
    dtn_link_timing_t timing;
    uint32_t heartbeat_cycles; /* ALC + HBT every this many cycles, >= 1 */
    dtn_real_t rudder_limit;   /* rad, the HTC's commanded rudder limit field */
} dtn_link_config_t;

typedef enum {
    DTN_LINK_CONFIG_OK = 0,
    DTN_LINK_CONFIG_LENGTH = 1,    /* shorter than its header and CRC, longer than MAX, or not its payload length */
    DTN_LINK_CONFIG_MAGIC_BAD = 2, /* not DTNL */
    DTN_LINK_CONFIG_VERSION_BAD = 3,
    DTN_LINK_CONFIG_LAYOUT_BAD = 4, /* another field table */
    DTN_LINK_CONFIG_CRC_BAD = 5,
    DTN_LINK_CONFIG_VALUE_BAD = 6 /* a bool not 0/1, an enum outside its kinds, a real not representable */
} dtn_link_config_outcome_t;

/* Short static name ("version", "crc", ...), never NULL: the reason field of $PDTN,CFA,V. */
const char *dtn_link_config_outcome_name(dtn_link_config_outcome_t outcome);

/* The layout id of this build's field table. */
uint32_t dtn_link_config_layout_id(void);

/* The whole block's size for this build's table. */
size_t dtn_link_config_size(void);

/* Writes the block; returns its length, 0 if `capacity` is too small. */
size_t dtn_link_config_encode(const dtn_link_config_t *config, uint8_t *out, size_t capacity);

/* Reads a block into `config` (untouched unless OK). On VALUE_BAD, *bad_field (if not NULL)
 * names the field. */
dtn_link_config_outcome_t dtn_link_config_decode(const uint8_t *block, size_t length, dtn_link_config_t *config,
                                                 const char **bad_field);

#ifdef __cplusplus
}
#endif

#endif
