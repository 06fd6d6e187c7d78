/* Detune firmware — the bridge computer's serial-line application (docs/pil.md):
 * bytes in from the UART, lines out to it. Portable: the same code runs in the
 * target image (firmware/arm/mps2_an500/pil_main.c) and in the host build
 * (tests, replay of a PIL log, bridge.target = "host_link").
 *
 * Until configured it says $PDTN,HEL and takes only the configuration block
 * ($PDTN,CFG ... $PDTN,CFE, answered $PDTN,CFA). Then every sensor line (TAG
 * block + sentence) goes through dtn_nmea_read_sentence into its inputs, and a
 * cycle ($PDTN,CYC in lockstep, dtn_link_tick in real time) runs
 * dtn_bridge_step and writes HTC, $PDTN,SSP, $PDTN,STA, the alerts, the output
 * record ($PDTN,OUT) and $PDTN,END. No heap; all state in dtn_link_t.
 */
#ifndef DETUNE_LINK_H
#define DETUNE_LINK_H

#include <stddef.h>
#include <stdint.h>

#include "detune/bridge.h"
#include "detune/link_config.h"
#include "detune/nmea_alert.h"
#include "detune/nmea_decode.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_LINK_LINE_MAX 168u /* a TAG block (80) and a sentence (82), CR LF, with room */

/* What the board gives the application. */
typedef struct {
    void *context;
    /* Writes one whole line (CR LF included). */
    void (*write_line)(void *context, const char *line, size_t length);
    /* The processor's time, ns (under qemu -icount shift=S: 2^S ns an instruction): in real time the
     * arrival stamp of a sensor line (clock_ns / 1000 us). NULL: stamps (and costs, if busy_ns is NULL
     * too) are 0. */
    uint64_t (*clock_ns)(void *context);
    /* The processor's busy time, ns: clock_ns less the time the board spent waiting (for its
     * transmitter, for input), so that END's costs are the code's own work. NULL: clock_ns. */
    uint64_t (*busy_ns)(void *context);
} dtn_link_io_t;

/* Lines received, by what became of them. */
typedef struct {
    uint32_t sensor_accepted;
    uint32_t sensor_refused; /* dtn_nmea_read_sentence refused it (its reasons in nmea counters) */
    uint32_t framing;        /* too long, no CR LF, a bad TAG block */
    uint32_t unexpected;     /* a sentence this state does not take (e.g. CYC before the configuration, a CYC
                                whose n is not the link's cycle count) */
    uint32_t write_failed;   /* a line out whose writer failed (not sent): e.g. an HTC of a non-finite order */
} dtn_link_counters_t;

/* The output record of one cycle (the $PDTN,OUT payload, decoded). */
typedef struct {
    uint32_t cycle;           /* n of the CYC answered */
    dtn_status_t step_status; /* what dtn_bridge_step returned */
    dtn_bridge_command_t command;
    dtn_bridge_status_t status;
    dtn_link_counters_t counters;
} dtn_link_output_t;

#define DTN_LINK_OUTPUT_MAGIC   0x4F4E5444u /* "DTNO" */
#define DTN_LINK_OUTPUT_VERSION 2u          /* 2: counters.write_failed */
#define DTN_LINK_OUTPUT_MAX     1024u       /* bytes */

/* The output record as bytes (the encoding of link_config.h); 0 if `capacity` is too small. */
size_t dtn_link_output_encode(const dtn_link_output_t *output, uint8_t *out, size_t capacity);
/* Reads one back; same outcomes as the configuration block (LAYOUT_BAD is never returned). */
dtn_link_config_outcome_t dtn_link_output_decode(const uint8_t *record, size_t length, dtn_link_output_t *output);

typedef enum { DTN_LINK_AWAITING_CONFIG = 0, DTN_LINK_RUNNING = 1 } dtn_link_phase_t;

typedef struct {
    dtn_link_phase_t phase;
    dtn_link_config_t config;
    dtn_bridge_state_t bridge;
    dtn_bridge_inputs_t inputs;
    dtn_nmea_decode_state_t decode;
    dtn_nmea_counters_t nmea;
    dtn_nmea_alerts_t alerts;
    dtn_link_counters_t counters;
    uint32_t cycles;
    uint64_t cycle_busy_ns; /* clock time spent on the lines since the previous END (or CFA): END's cycle cost */
    uint64_t line_start_ns; /* clock when the line being handled was complete; NO_LINE once a cycle counted it */
    char line[DTN_LINK_LINE_MAX];
    size_t line_length;
    bool line_overflow;
    uint8_t block[DTN_LINK_CONFIG_MAX];
    size_t block_length;
    const char *block_refusal; /* a CFG's refusal (offset, hex), answered once at the block's CFE; NULL: none */
} dtn_link_t;

/* The link before its configuration; writes $PDTN,HEL. */
void dtn_link_init(dtn_link_t *link, const dtn_link_io_t *io);
/* Feeds received bytes; each complete line is handled at once (lines out through io). A sensor line
 * is stamped with its TAG block's c: (lockstep) or with io->clock_ns on arrival (real time). */
void dtn_link_receive(dtn_link_t *link, const dtn_link_io_t *io, const char *bytes, size_t count);
/* Real time: one cycle now, stamped now_us = io->clock_ns / 1000 (the clock the sensor lines are
 * stamped on), numbered by the link's own count (ignored in lockstep or unconfigured). */
void dtn_link_tick(dtn_link_t *link, const dtn_link_io_t *io, int64_t now_us);

#ifdef __cplusplus
}
#endif

#endif
