/* Detune firmware — the serial link's cycle: dtn_bridge_step on the inputs
 * received, then, in the order the host's command gateway sends them
 * (sil/nmea450/command_gateway.cpp): the rudder order (HTC), the shaft
 * set-point ($PDTN,SSP), the status ($PDTN,STA), ALF for each alert whose
 * state changed, ALC and HBT on heartbeat cycles; then the output record
 * ($PDTN,OUT) and $PDTN,END with the step's and the cycle's cost. The cycle's cost is the
 * clock's time spent handling the lines since the previous END (each timed from its LF to
 * its end), the step and the writing: not the time between bytes, which is the host's (under
 * qemu -icount the guest's polling between two bytes depends on the host's scheduling). */
#include "link_private.h"

#include "detune/nmea_alert.h"

#define DTN_LINK_TALKER "II" /* integrated instrumentation: the bridge's sentences */

static void write_setpoints(dtn_link_t *link, const dtn_link_io_t *io, const dtn_link_output_t *out)
{
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    size_t length = 0u;
    dtn_nmea_error_t e = dtn_nmea_write_htc_rudder(buffer, sizeof buffer, &length, DTN_LINK_TALKER,
                                                   out->command.rudder_angle_setpoint, link->config.rudder_limit);
    dtn_link_send_written(link, io, buffer, length, e);
    e = dtn_nmea_write_shaft_setpoint(buffer, sizeof buffer, &length, 0u, out->command.shaft_speed_setpoint, true);
    dtn_link_send_written(link, io, buffer, length, e);
    e = dtn_nmea_write_status(buffer, sizeof buffer, &length, &out->status);
    dtn_link_send_written(link, io, buffer, length, e);
}

/* ALF on a change, ALC and HBT every heartbeat_cycles (the first cycle included): the command
 * gateway's very sentences (dtn_nmea_cycle_alerts). */
static void write_alerts(dtn_link_t *link, const dtn_link_io_t *io, const dtn_link_output_t *out, int64_t utime_us)
{
    dtn_nmea_alert_lines_t lines;
    const bool heartbeat = link->cycles % link->config.heartbeat_cycles == 0u;
    const uint32_t interval_s =
        dtn_nmea_heartbeat_interval_s(link->config.heartbeat_cycles, (double)link->config.bridge.dt);
    dtn_nmea_cycle_alerts(&link->alerts, out->status.alarms, out->status.mode, utime_us, heartbeat, interval_s,
                          DTN_LINK_TALKER, &lines);
    link->counters.write_failed += lines.failed;
    for (int i = 0; i < lines.count; ++i) {
        dtn_link_send_written(link, io, lines.text[i], lines.length[i], DTN_NMEA_OK);
    }
}

static void write_record(dtn_link_t *link, const dtn_link_io_t *io, const dtn_link_output_t *out)
{
    uint8_t record[DTN_LINK_OUTPUT_MAX];
    const size_t size = dtn_link_output_encode(out, record, sizeof record);
    for (size_t at = 0u; at < size; at += DTN_LINK_HEX_BYTES_PER_LINE) {
        const size_t rest = size - at;
        char buffer[DTN_NMEA_MAX_LENGTH + 1];
        dtn_nmea_writer_t w;
        dtn_link_begin(&w, buffer, sizeof buffer, "OUT");
        dtn_nmea_write_uint(&w, (uint32_t)at, 0);
        dtn_link_write_hex(&w, &record[at], rest < DTN_LINK_HEX_BYTES_PER_LINE ? rest : DTN_LINK_HEX_BYTES_PER_LINE);
        dtn_link_send(link, io, &w);
    }
}

/* The costs in full, 64-bit decimal (at most 20 digits; the line stays within 82 characters). */
static void write_end(dtn_link_t *link, const dtn_link_io_t *io, uint32_t n, uint64_t step_ns, uint64_t cycle_ns)
{
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    dtn_nmea_writer_t w;
    dtn_link_begin(&w, buffer, sizeof buffer, "END");
    dtn_nmea_write_uint(&w, n, 0);
    dtn_nmea_write_uint64(&w, step_ns);
    dtn_nmea_write_uint64(&w, cycle_ns);
    dtn_link_send(link, io, &w);
}

/* After the step: a sample counts as fresh for one cycle only (as the SIL's bridge node). */
static void clear_fresh(dtn_bridge_inputs_t *inputs)
{
    inputs->mru.h.fresh = false;
    inputs->gyro.h.fresh = false;
    inputs->speedlog.h.fresh = false;
    inputs->gnss.h.fresh = false;
    inputs->shaft.h.fresh = false;
    inputs->rudder.h.fresh = false;
}

void dtn_link_run_cycle(dtn_link_t *link, const dtn_link_io_t *io, uint32_t n, int64_t utime_us)
{
    dtn_link_output_t out = {0};
    out.cycle = n;
    link->inputs.utime_us = utime_us;
    const uint64_t step_start = dtn_link_busy_ns(io);
    out.step_status = dtn_bridge_step(&link->bridge, &link->config.bridge, &link->inputs, &out.command, &out.status);
    const uint64_t step_ns = dtn_link_busy_ns(io) - step_start;
    clear_fresh(&link->inputs);
    write_setpoints(link, io, &out);
    write_alerts(link, io, &out, utime_us);
    out.counters = link->counters;
    write_record(link, io, &out);
    link->cycles++;
    /* the lines since the last END, and this one (CYC, or the tick) up to END */
    const uint64_t cycle_ns = link->cycle_busy_ns + (dtn_link_busy_ns(io) - link->line_start_ns);
    write_end(link, io, n, step_ns, cycle_ns);
    link->cycle_busy_ns = 0u;
    link->line_start_ns = DTN_LINK_NO_LINE;
}
