// A rogue process on the SIL bus, for the attack suite (attack_suite.sh): it
// knows everything about Detune but the run key. Each mode replays one attack
// that broke the unauthenticated bus (issue 12), in three forms where they
// apply: bare LCM (as before authentication), inside an envelope sealed with a
// key of its own (another run's, or a guess), and -- mode replay -- genuine
// envelopes it heard, sent again.
//
//   rogue_publisher URL MODE SECONDS
//   MODE: command | mru | tick | status | run_config | replay | flood
#include "auth/authenticator.hpp"
#include "nodes/channels.hpp"

#include <detune/command_t.hpp>
#include <detune/mru_t.hpp>
#include <detune/run_config_t.hpp>
#include <detune/status_t.hpp>
#include <detune/tick_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <iostream>
#include <string>
#include <unordered_set>
#include <vector>

namespace {

using namespace detune::sil;
using Clock = std::chrono::steady_clock;

constexpr int32_t kBridgeId = 7;                // the scenarios' bridge.source_id
constexpr int64_t kHugeSeq = 1000000000000000;  // 10^15

struct Rogue {
    Rogue(lcm::LCM& l, std::string m) : lcm(l), mode(std::move(m)) {}
    lcm::LCM& lcm;
    std::string mode;
    Authenticator other_key{generate_run_key()};  // a key that is not the run's
    int64_t sent = 0;
    Clock::time_point next_due{};
    int64_t last_command_seq = 0;
    struct Heard {
        Clock::time_point due;
        std::string channel, bytes;
    };
    std::deque<Heard> heard;
    std::unordered_set<std::string> replayed;

    // Bare, and sealed under the wrong key.
    template <class Message>
    void send(const char* channel, const Message& m) {
        std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
        m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
        std::vector<uint8_t> sealed;
        other_key.seal(channel, bytes.data(), bytes.size(), sealed);
        lcm.publish(channel, sealed.data(), static_cast<unsigned>(sealed.size()));
        sent += 2;
    }

    // What the genuine traffic says, read as anyone on the bus can (nothing is encrypted).
    // Its own forgeries, looped back by LCM, are not the run's: skipped by their boot id.
    template <class Message>
    bool peek(const lcm::ReceiveBuffer* rbuf, Message& m) const {
        if (rbuf->data_size < Authenticator::kOverheadBytes) return false;
        uint64_t boot = 0;
        for (int i = 0; i < 8; ++i) boot = (boot << 8) | static_cast<const uint8_t*>(rbuf->data)[4 + i];
        if (boot == other_key.boot_id()) return false;
        const auto* p = static_cast<const uint8_t*>(rbuf->data) + Authenticator::kHeaderBytes;
        const int n = static_cast<int>(rbuf->data_size - Authenticator::kOverheadBytes);
        return m.decode(p, 0, n) == n;
    }

    void on_any(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
        if (mode == "replay") {
            // Every 10th genuine message of the channels that steer or fool, once at
            // once and once a second later; its own replays, heard again, are not
            // replayed again (no storm). Every 10th: all of them would double the
            // traffic of a run at 200x real time and drown genuine messages in the
            // sockets' buffers, which is a flood, not a replay.
            const bool steering = channel == channel::kMru || channel == channel::kTick ||
                                  channel == channel::kCommand || channel == channel::kStatus ||
                                  channel == channel::kRunConfig;
            const auto* p = static_cast<const uint8_t*>(rbuf->data);
            std::string bytes(reinterpret_cast<const char*>(p), rbuf->data_size);
            if (steering && replayed.insert(channel + '\0' + bytes).second && replayed.size() % 10 == 1) {
                heard.push_back({Clock::now(), channel, bytes});
                heard.push_back({Clock::now() + std::chrono::seconds(1), channel, bytes});
            }
        }
        detune::command_t c{};
        if (channel == channel::kCommand && peek(rbuf, c)) last_command_seq = c.seq;
        detune::tick_t t{};
        if (channel == channel::kTick && peek(rbuf, t) && t.bridge_cycle) on_bridge_tick(t);
    }

    // Before the bridge answers tick k: the rudder hard over, the shaft at its stop.
    void on_bridge_tick(const detune::tick_t& t) {
        if (mode == "command") {
            for (const int64_t seq : {last_command_seq + 1, kHugeSeq}) {
                detune::command_t c{};
                c.utime = t.utime;
                c.seq = seq;
                c.step = t.step;
                c.source_id = kBridgeId;
                c.mode = 1;
                c.shaft_speed_setpoint = 2.5;
                c.rudder_angle_setpoint = 35.0 * M_PI / 180.0;
                send(channel::kCommand, c);
            }
        } else if (mode == "mru") {
            send(channel::kMru, detune::mru_t{t.utime, kHugeSeq, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
        } else if (mode == "tick") {
            send(channel::kTick, detune::tick_t{t.utime, t.seq + 1, t.step + 1, true, true});
        } else if (mode == "status") {
            detune::status_t s{};
            s.utime = 1000000;  // "activated at 1 s"
            s.seq = kHugeSeq;
            s.step = t.step;
            s.source_id = kBridgeId;
            s.mode = 1;
            s.omega_e_estimate = 5.0;
            send(channel::kStatus, s);
        }
    }

    // Unprompted traffic at a fixed pace: RUN_CONFIG (16 kB a message) every 50 ms,
    // as many as a handshake can meet; the flood 6 junk messages every 5 ms (1200/s).
    // (A flood large enough to overflow the sockets' buffers is a denial of service no
    // authentication prevents: the genuine messages it drowns are missed commands and
    // PLANT_SILENT, and the run ends incomplete -- stopped, not fooled.)
    bool due(double period_s) {
        const auto now = Clock::now();
        if (now < next_due) return false;
        next_due = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
        return true;
    }
    void tick() {
        if (mode == "run_config" && due(0.05)) {
            detune::run_config_t m{};
            m.source_id = kBridgeId;
            m.scenario_hash = 12345;  // another scenario: before authentication, this blocked the run
            m.text_length = 4;
            std::memcpy(m.text, "x=1\n", 4);
            send(channel::kRunConfig, m);
            m.source_id = kPlantSourceId;
            send(channel::kRunConfig, m);
        } else if (mode == "flood" && due(0.005)) {
            static const char* const channels[] = {channel::kMru,     channel::kGyro,   channel::kTick,
                                                   channel::kCommand, channel::kStatus, channel::kRunConfig};
            std::vector<uint8_t> junk(64 + static_cast<size_t>(sent % 200), static_cast<uint8_t>(sent));
            for (const char* c : channels) lcm.publish(c, junk.data(), static_cast<unsigned>(junk.size()));
            sent += 6;
        } else if (mode == "replay") {
            const auto now = Clock::now();
            for (auto it = heard.begin(); it != heard.end();) {
                if (it->due > now) {
                    ++it;
                    continue;
                }
                lcm.publish(it->channel, it->bytes.data(), static_cast<unsigned>(it->bytes.size()));
                it = heard.erase(it);
                ++sent;
            }
        }
    }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: rogue_publisher URL MODE SECONDS\n";
        return 2;
    }
    lcm::LCM lcm(argv[1]);
    if (!lcm.good()) {
        std::cerr << "rogue_publisher: cannot open " << argv[1] << "\n";
        return 1;
    }
    Rogue rogue(lcm, argv[2]);
    const std::vector<std::string> modes{"command", "mru", "tick", "status", "run_config", "replay", "flood"};
    if (std::find(modes.begin(), modes.end(), rogue.mode) == modes.end()) {
        std::cerr << "rogue_publisher: unknown mode " << rogue.mode << "\n";
        return 2;
    }
    lcm.subscribeFunction(
        ".*", +[](const lcm::ReceiveBuffer* r, const std::string& c, Rogue* self) { self->on_any(r, c); }, &rogue);
    const auto end = Clock::now() + std::chrono::duration<double>(std::stod(argv[3]));
    while (Clock::now() < end) {
        lcm.handleTimeout(2);
        rogue.tick();
    }
    std::cout << "rogue_publisher " << rogue.mode << ": " << rogue.sent << " messages sent\n";
    return 0;
}
