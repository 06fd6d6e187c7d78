#include "nodes/replay.hpp"

#include "cli/output_paths.hpp"
#include "log/event_log.hpp"
#include "log/recorded_log.hpp"
#include "nodes/bridge_node.hpp"
#include "nodes/bus.hpp"
#include "nodes/channels.hpp"
#include "nodes/rejections.hpp"
#include "nodes/run_config.hpp"
#include "nodes/tolerance_compare.hpp"
#include "nodes/transport.hpp"
#include "nmea450/groups.hpp"
#include "pil/serial_line.hpp"
#include "pil/serial_traffic.hpp"
#include "scenario/scenario.hpp"

#include <detune/command_t.hpp>
#include <detune/pil_serial_t.hpp>
#include <detune/run_config_t.hpp>
#include <detune/status_t.hpp>

#include <cstring>
#include <deque>
#include <functional>
#include <iomanip>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace detune::sil {
namespace {

struct Message {
    std::string channel;
    int64_t utime = 0;
    std::vector<uint8_t> bytes;
};

bool is_bridge_output(const std::string& c) {
    return c == channel::kStatus || c == channel::kCommand;
}

// Every input type starts with int64 utime and int64 seq after the 8-byte fingerprint (big-endian).
int64_t int64_at(const std::vector<uint8_t>& bytes, size_t offset) {
    int64_t v = 0;
    for (size_t i = 0; i < 8 && offset + i < bytes.size(); ++i)
        v = static_cast<int64_t>((static_cast<uint64_t>(v) << 8) | bytes[offset + i]);
    return v;
}

// One printable field of a message, for the first-divergence report.
template <class M>
struct Field {
    const char* name;
    std::function<std::string(const M&)> get;
};

template <class T>
std::string exact(T v) {
    std::ostringstream s;
    s << std::setprecision(17) << v;
    return s.str();
}

template <class T>
std::string join(const T* v, int n) {
    std::string s = "[";
    for (int i = 0; i < n; ++i) s += (i ? ", " : "") + exact(v[i]);
    return s + "]";
}

#define DETUNE_FIELD(M, f)                        \
    Field<M> {                                    \
#f, [](const M& m) { return exact(m.f); } \
    }

const std::vector<Field<detune::status_t>>& status_fields() {
    using S = detune::status_t;
    static const std::vector<Field<S>> f{
        DETUNE_FIELD(S, utime),
        DETUNE_FIELD(S, seq),
        DETUNE_FIELD(S, step),
        DETUNE_FIELD(S, source_id),
        Field<S>{"mode", [](const S& m) { return exact(int(m.mode)); }},
        DETUNE_FIELD(S, alarms),
        DETUNE_FIELD(S, firmware_status),
        DETUNE_FIELD(S, roll_amplitude),
        DETUNE_FIELD(S, omega_e_estimate),
        DETUNE_FIELD(S, omega_e_desired),
        DETUNE_FIELD(S, omega_0),
        DETUNE_FIELD(S, freq_ratio_estimate),
        DETUNE_FIELD(S, speed_setpoint),
        DETUNE_FIELD(S, heading_setpoint),
        DETUNE_FIELD(S, thrust_demand),
        DETUNE_FIELD(S, activation_time),
        DETUNE_FIELD(S, rejected_messages),
        DETUNE_FIELD(S, detuning_cost),
        Field<S>{"estimate_source", [](const S& m) { return exact(int(m.estimate_source)); }},
        DETUNE_FIELD(S, omega_e_ekf),
        DETUNE_FIELD(S, omega_e_ekf_bound),
        DETUNE_FIELD(S, omega_0_ekf),
        DETUNE_FIELD(S, omega_0_ekf_bound),
        DETUNE_FIELD(S, omega_e_aranovskii),
        Field<S>{"aranovskii_parametric", [](const S& m) { return exact(int(m.aranovskii_parametric)); }},
        Field<S>{"input_faults", [](const S& m) { return join(m.input_faults, 6); }},
        Field<S>{"input_fault_count", [](const S& m) { return join(m.input_fault_count, 6); }},
        Field<S>{"consumed_seq", [](const S& m) { return join(m.consumed_seq, kBridgeInputChannels); }},
        Field<S>{"rejected_by_reason", [](const S& m) { return join(m.rejected_by_reason, kRejectionReasons); }}};
    return f;
}

const std::vector<Field<detune::command_t>>& command_fields() {
    using C = detune::command_t;
    static const std::vector<Field<C>> f{
        DETUNE_FIELD(C, utime),
        DETUNE_FIELD(C, seq),
        DETUNE_FIELD(C, step),
        DETUNE_FIELD(C, source_id),
        Field<C>{"mode", [](const C& m) { return exact(int(m.mode)); }},
        DETUNE_FIELD(C, shaft_speed_setpoint),
        DETUNE_FIELD(C, rudder_angle_setpoint),
        Field<C>{"command_mode", [](const C& m) { return exact(int(m.command_mode)); }},
        DETUNE_FIELD(C, surge_force),
        DETUNE_FIELD(C, yaw_moment)};
    return f;
}

#undef DETUNE_FIELD

template <class M>
std::string field_difference(const Message& recorded, const Message& replayed, const std::vector<Field<M>>& fields) {
    M a{}, b{};
    const int na = static_cast<int>(recorded.bytes.size()), nb = static_cast<int>(replayed.bytes.size());
    if (a.decode(recorded.bytes.data(), 0, na) != na) return "the recorded message does not decode";
    if (b.decode(replayed.bytes.data(), 0, nb) != nb) return "the replayed message does not decode";
    for (const auto& f : fields) {
        const std::string x = f.get(a), y = f.get(b);
        if (x != y) return std::string("field ") + f.name + ": recorded " + x + ", replayed " + y;
    }
    return "same fields, different bytes";
}

// A status without what its bus refused as foreign (no envelope, bad MAC, replay): that
// traffic is in no log -- it never reached the bridge -- so a replay cannot see it, and the
// run's summary reports it. Everything else of the status stays.
Message without_foreign_counts(const Message& m) {
    detune::status_t s{};
    const int n = static_cast<int>(m.bytes.size());
    if (m.channel != channel::kStatus || s.decode(m.bytes.data(), 0, n) != n) return m;
    for (int i = 0; i < kForeignReasons; ++i) {
        s.rejected_messages -= s.rejected_by_reason[i];
        s.rejected_by_reason[i] = 0;
    }
    Message out = m;
    s.encode(out.bytes.data(), 0, n);
    return out;
}

// The keys an effective scenario sets ("section.key", one per line "key = value" under
// its [section]): a schema that grew since the recording has more of them, while a
// recording whose numbers are merely printed differently has the same.
std::set<std::string> keys_of(const std::string& toml) {
    std::set<std::string> keys;
    std::istringstream lines(toml);
    std::string line, section;
    while (std::getline(lines, line)) {
        if (!line.empty() && line[0] == '[') {
            section = line.substr(line.find_first_not_of('['));
            section = section.substr(0, section.find(']'));
        } else if (const auto eq = line.find(" = "); eq != std::string::npos) {
            keys.insert(section + "." + line.substr(0, eq));
        }
    }
    return keys;
}

// Recorded and replayed output equal bit for bit (statuses: but for their foreign counts).
bool same_output(const Message& recorded, const Message& replayed) {
    if (recorded.bytes == replayed.bytes) return true;
    return recorded.channel == replayed.channel &&
           without_foreign_counts(recorded).bytes == without_foreign_counts(replayed).bytes;
}

std::string describe_divergence(const Message& recorded, const Message& replayed, int64_t index) {
    std::ostringstream s;
    s << "first divergence at t = " << std::fixed << std::setprecision(3) << recorded.utime * 1e-6 << " s, output #"
      << index << " ";
    if (recorded.channel != replayed.channel) {
        s << "channel: recorded " << recorded.channel << ", replayed " << replayed.channel;
    } else if (recorded.channel == channel::kStatus) {
        s << recorded.channel << ": " << field_difference(recorded, replayed, status_fields());
    } else {
        s << recorded.channel << ": " << field_difference(recorded, replayed, command_fields());
    }
    return s.str();
}

// The text of the bridge's RUN_CONFIG in the sound part of the log.
std::string recorded_bridge_config(const RecordedLog& log) {
    std::optional<std::string> text;
    log.for_each_sound_message([&](const LogFrame& e) {
        if (text || e.channel != channel::kRunConfig) return;
        auto m = std::make_unique<detune::run_config_t>();  // 16 KiB
        if (m->decode(e.data, 0, e.size) != e.size) return;
        if (m->source_id != kPlantSourceId)
            text = std::string(reinterpret_cast<const char*>(m->text), static_cast<size_t>(m->text_length));
    });
    if (!text)
        throw std::runtime_error(log.path() + ": the log has no RUN_CONFIG from a bridge (is it a Detune run log?)");
    return *text;
}

// A what-if replay's output log carries the configuration its bridge ran, not the
// recorded one: the bridge's RUN_CONFIG is rewritten from the what-if scenario
// (the plant's is what the plant ran and stays). Nullopt for any other message.
std::optional<Message> what_if_run_config(const Scenario& scenario, const LogFrame& e) {
    if (e.channel != channel::kRunConfig) return std::nullopt;
    auto m = std::make_unique<detune::run_config_t>();  // 16 KiB
    if (m->decode(e.data, 0, e.size) != e.size || m->source_id == kPlantSourceId) return std::nullopt;
    *m = make_run_config(scenario, m->source_id, m->utime, m->seq);
    Message out{std::string(e.channel), e.utime, std::vector<uint8_t>(static_cast<size_t>(m->getEncodedSize()))};
    m->encode(out.bytes.data(), 0, static_cast<int>(out.bytes.size()));
    return out;
}

// Which part of a damaged log --allow-truncated replays.
std::string sound_part(const LogVerification& v) {
    std::ostringstream s;
    s << "only the verified part was replayed: " << v.sound_messages << " of " << v.messages << " messages read, up to "
      << describe(v.sound_end);
    return s.str();
}

// Captures what the replayed bridge publishes.
struct Capture {
    std::deque<Message> outputs;
    void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
        Message m;
        m.channel = channel;
        const auto* p = static_cast<const uint8_t*>(rbuf->data);
        m.bytes.assign(p, p + rbuf->data_size);
        m.utime = int64_at(m.bytes, 8);
        outputs.push_back(std::move(m));
    }
};

// A replayed serial target's exchanges against the recorded ones (PIL_SERIAL, exchange by
// exchange): the cycle number and every line both ways byte for byte, except END's two cost
// fields, which are the target's clock (the host twin has none: 0), and, in tolerance mode (a
// qemu log on the host twin), the OUT records' bytes: their reals are compared field by field
// within tolerance as the status and command (measured: omega_e_aranovskii one ulp apart in
// some records, docs/pil.md "Replay"). The first difference kept.
struct SerialLineCheck {
    struct Exchange {
        int64_t cycle = 0;
        std::vector<std::string> to_target, from_target;
    };
    std::deque<Exchange> recorded, replayed;
    int64_t cycles_compared = 0;
    std::string first_difference;
    bool records_in_tolerance = false;

    Exchange exchange_of(const std::vector<uint8_t>& bytes) const {
        auto m = std::make_unique<detune::pil_serial_t>();
        const int n = static_cast<int>(bytes.size());
        Exchange x;
        if (m->decode(bytes.data(), 0, n) != n ||
            !pil::get_lines(m->to_target, sizeof m->to_target, m->to_target_length, x.to_target) ||
            !pil::get_lines(m->from_target, sizeof m->from_target, m->from_target_length, x.from_target))
            return {-2, {"(a PIL_SERIAL message that does not decode)"}, {}};
        x.cycle = m->cycle;
        for (std::string& line : x.from_target)
            line = records_in_tolerance ? without_record(without_costs(line)) : without_costs(line);
        return x;
    }
    // $PDTN,OUT,<offset>,<hex>*hh as $PDTN,OUT,<offset>,(record).
    static std::string without_record(const std::string& line) {
        if (line.rfind("$PDTN,OUT,", 0) != 0) return line;
        const size_t offset_end = line.find(',', 10);
        return offset_end == std::string::npos ? line : line.substr(0, offset_end) + ",(record)";
    }
    // $PDTN,END,<n>,<step ns>,<cycle ns>*hh as $PDTN,END,<n>,(costs): what both twins agree on.
    static std::string without_costs(const std::string& line) {
        if (line.rfind("$PDTN,END,", 0) != 0) return line;
        const size_t n_end = line.find(',', 10);
        return n_end == std::string::npos ? line : line.substr(0, n_end) + ",(costs)";
    }
    void compare(const char* direction, const std::vector<std::string>& a, const std::vector<std::string>& b) {
        for (size_t i = 0; first_difference.empty() && i < std::max(a.size(), b.size()); ++i) {
            const std::string x = i < a.size() ? a[i] : "(none)", y = i < b.size() ? b[i] : "(none)";
            if (x != y)
                first_difference = "exchange #" + std::to_string(cycles_compared) + ", " + direction + " line " +
                                   std::to_string(i) + ": recorded '" + pil::printable(x) + "', replayed '" +
                                   pil::printable(y) + "'";
        }
    }
    void settle() {
        while (!recorded.empty() && !replayed.empty()) {
            const Exchange& a = recorded.front();
            const Exchange& b = replayed.front();
            if (first_difference.empty() && a.cycle != b.cycle)
                first_difference = "exchange #" + std::to_string(cycles_compared) + ": recorded cycle " +
                                   std::to_string(a.cycle) + ", replayed cycle " + std::to_string(b.cycle);
            compare("to the target,", a.to_target, b.to_target);
            compare("from the target,", a.from_target, b.from_target);
            ++cycles_compared;
            recorded.pop_front();
            replayed.pop_front();
        }
    }
    // After the run: exchanges one side has and the other has not.
    std::string leftovers() const {
        if (!recorded.empty())
            return std::to_string(recorded.size()) + " recorded serial exchanges have no replayed counterpart";
        if (!replayed.empty())
            return std::to_string(replayed.size()) + " replayed serial exchanges have no recorded counterpart";
        return "";
    }
};

}  // namespace

// The scenario the replayed bridge runs: the what-if's, or the recorded one (its retired keys
// ignored); `note` says how it differs from the recording's.
// pil_log: the recording's bridge was bridge.target = "qemu" (then replayed on "host_link").
static Scenario replayed_scenario(const ReplayOptions& o, const RecordedLog& log, std::string& note, bool& pil_log) {
    const std::string recorded_text = recorded_bridge_config(log);
    const bool what_if = o.config_path.has_value() || !o.overrides.empty();
    std::vector<std::string> retired;
    Scenario scenario =
        o.config_path ? Scenario::load(*o.config_path, o.overrides)
                      : Scenario::parse_recorded(recorded_text, o.log_path + " (RUN_CONFIG)", o.overrides, retired);
    // A bridge on the emulated processor is replayed by its host twin (docs/pil.md), a what-if's
    // too: a replay never launches qemu.
    if (scenario.string("bridge.target") == "qemu") {
        std::vector<std::string> host_twin = o.overrides;
        host_twin.push_back("bridge.target=host_link");
        retired.clear();
        scenario = o.config_path
                       ? Scenario::load(*o.config_path, host_twin)
                       : Scenario::parse_recorded(recorded_text, o.log_path + " (RUN_CONFIG)", host_twin, retired);
        pil_log = !what_if;
    }
    if (!what_if && keys_of(scenario.effective_toml()) != keys_of(recorded_text))
        note = "the scenario schema has keys the recording did not have; they take their defaults";
    for (const std::string& r : retired)
        note += std::string(note.empty() ? "" : "; ") + "the recording's retired key " + r + " is ignored";
    return scenario;
}

ReplayResult replay(const ReplayOptions& o) {
    // Before anything runs: --out must destroy neither the log nor the what-if scenario.
    if (!o.out_path.empty())
        cli::refuse_colliding_paths(
            {{"output log (--out)", o.out_path}},
            {{"log being replayed", o.log_path}, {"what-if scenario (--config)", o.config_path.value_or("")}});
    const RecordedLog log(o.log_path);
    ReplayResult result;
    result.log_problem = log.problem();
    if (!result.log_problem.empty()) {
        if (!o.allow_truncated) {
            result.refused = true;
            return result;
        }
        result.replayed_part = sound_part(log.verification());
    }
    const bool what_if = o.config_path.has_value() || !o.overrides.empty();
    bool pil_log = false;
    const Scenario scenario = replayed_scenario(o, log, result.note, pil_log);
    result.tolerance_mode = pil_log;
    ToleranceComparison tolerance;
    SerialLineCheck lines;
    lines.records_in_tolerance = pil_log;

    auto lcm = open_lcm("memq://");
    std::unique_ptr<EventLog> out;
    if (!o.out_path.empty()) out = std::make_unique<EventLog>(o.out_path);
    // The replayed bridge hears the recorded inputs from a feeder of its own, on a
    // key of this replay (the run's key is in no log).
    const RunKey key = generate_run_key();
    Bus bus(*lcm, nullptr, key);
    Bus feeder(*lcm, nullptr, key);
    Capture capture;
    feeder.subscribe(channel::kStatus, &Capture::on, &capture);
    feeder.subscribe(channel::kCommand, &Capture::on, &capture);
    Capture serial_capture;
    feeder.subscribe(channel::kPilSerial, &Capture::on, &serial_capture);
    BridgeNode bridge(scenario, bus, {}, BridgeNode::Datagrams::Pushed);
    const bool realtime = scenario.string("run.mode") == "realtime";

    std::deque<Message> recorded;
    auto drain = [&] {
        while (lcm->handleTimeout(0) > 0) {
        }
    };
    std::deque<Message> pending;  // replayed, waiting for their recorded counterpart
    auto settle = [&] {
        for (auto& mine : capture.outputs) {
            if (out) out->write(mine.channel, mine.utime, mine.bytes.data(), static_cast<int32_t>(mine.bytes.size()));
            ++result.replayed_outputs;
            if (o.compare) pending.push_back(std::move(mine));
        }
        capture.outputs.clear();
        for (auto& mine : serial_capture.outputs) {
            if (out) out->write(mine.channel, mine.utime, mine.bytes.data(), static_cast<int32_t>(mine.bytes.size()));
            if (o.compare) lines.replayed.push_back(lines.exchange_of(mine.bytes));
        }
        serial_capture.outputs.clear();
        lines.settle();
        // Pair recorded and replayed outputs in order.
        while (!pending.empty() && !recorded.empty()) {
            if (pil_log) {
                if (!tolerance.compare(recorded.front().channel, recorded.front().bytes, pending.front().bytes) &&
                    result.identical) {
                    result.identical = false;
                    result.first_divergence = tolerance.first_failure();
                }
            } else if (result.identical && !same_output(recorded.front(), pending.front())) {
                result.identical = false;
                result.first_divergence = describe_divergence(recorded.front(), pending.front(), result.compared);
            }
            ++result.compared;
            recorded.pop_front();
            pending.pop_front();
        }
    };

    auto feed = [&](const Message& m) {
        feeder.publish_raw(m.channel, m.utime, m.bytes);
        ++result.input_events;
        drain();
    };
    // Real time: inputs reach the bridge asynchronously, so the log order is not
    // what a cycle saw; each recorded status says which inputs it had taken.
    std::deque<Message> waiting;

    log.for_each_sound_message([&](const LogFrame& e) {
        const std::string channel_name(e.channel);
        Message m{channel_name, e.utime, {e.data, e.data + e.size}};
        if (is_bridge_output(channel_name)) {
            ++result.recorded_outputs;
            detune::status_t s{};
            if (realtime && channel_name == channel::kStatus && s.decode(e.data, 0, e.size) == e.size) {
                for (auto it = waiting.begin(); it != waiting.end();) {
                    const bool readable = it->bytes.size() >= 24;
                    if (!readable || int64_at(it->bytes, 16) <= s.consumed_seq[bridge_input_index(it->channel)]) {
                        feed(*it);
                        it = waiting.erase(it);
                    } else {
                        ++it;
                    }
                }
                bridge.cycle_now(s.utime, s.step);
                drain();
            }
            if (o.compare) recorded.push_back(std::move(m));
        } else if (channel_name == channel::kPilSerial) {
            // The replayed target's own traffic goes to --out; the recorded one is compared.
            if (o.compare) lines.recorded.push_back(lines.exchange_of(m.bytes));
        } else {
            const auto rewritten = out && what_if ? what_if_run_config(scenario, e) : std::nullopt;
            if (rewritten)
                out->write(channel_name, e.utime, rewritten->bytes.data(),
                           static_cast<int32_t>(rewritten->bytes.size()));
            else if (out)
                out->write(channel_name, e.utime, e.data, e.size);
            if (const int group = nmea450::group_of_log_channel(channel_name); group >= 0) {
                // sensors.interface = "nmea450": the datagrams the plant sent, read by the
                // bridge's listener at the tick that follows them in the log, as in the run.
                if (bridge.push_datagram(static_cast<nmea450::Group>(group),
                                         std::string(m.bytes.begin(), m.bytes.end())))
                    ++result.input_events;
            } else if (bridge_input_index(channel_name) >= 0) {
                if (realtime)
                    waiting.push_back(std::move(m));
                else
                    feed(m);
            }
        }
        settle();
    });
    settle();
    // Replayed outputs past the end of the recording (a real-time plant stops
    // listening before the bridge's last answer) are reported, not a divergence;
    // a recorded output the replay did not produce is one.
    result.unmatched_replayed = static_cast<int64_t>(pending.size());
    result.serial_exchanges_compared = lines.cycles_compared;
    result.serial_difference = lines.first_difference;
    if (o.compare && lines.first_difference.empty()) result.serial_difference = lines.leftovers();
    if (!result.serial_difference.empty()) {
        if (result.identical) result.first_divergence = "the serial lines differ: " + result.serial_difference;
        result.identical = false;
    }
    if (pil_log) result.largest_differences = tolerance.largest();
    if (o.compare && result.identical && !recorded.empty()) {
        result.identical = false;
        std::ostringstream s;
        s << "the replay produced " << result.replayed_outputs << " outputs, the recording has "
          << result.recorded_outputs << ": " << recorded.size() << " recorded outputs from t = " << std::fixed
          << std::setprecision(3) << recorded.front().utime * 1e-6 << " s on have no replayed counterpart";
        result.first_divergence = s.str();
    }
    if (out) out->close();
    return result;
}

}  // namespace detune::sil
