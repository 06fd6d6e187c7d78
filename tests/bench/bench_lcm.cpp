// LCM lockstep round trip between two processes, the way the plant and the bridge nodes
// exchange messages (sil/nodes/plant_node.cpp, bridge_node.cpp), without their models: the
// transport's share of a lockstep step.
//   plant role (this process): per plant step k (the default plant.dt, 0.05 s), the sensor
//     messages due at k at the scenario-default rates (sensors.*.rate_hz: MRU 20 Hz, gyro,
//     tachometer and rudder indicator 10 Hz, speed log 2 Hz, GNSS 1 Hz), PLANT_TRUTH, then
//     SIM_TICK{k}; on bridge cycles (bridge.rate_hz, 10 Hz: every 2nd step) it waits for
//     BRIDGE_CMD{k};
//   bridge role (a forked child): decodes every message (decode_exact, as the bridge node),
//     and answers each bridge-cycle tick with BRIDGE_STATUS and BRIDGE_CMD{k} (source id: the
//     default bridge.source_id).
// The start handshake is its own (ticks of step -1 until the bridge role answers), not the
// nodes' RUN_CONFIG exchange: it is not timed.
// Round trip = from the first publish of a bridge-cycle step to the decoded BRIDGE_CMD of that
// step (sensors + truth + tick out, status + command back). Steps per second = plant steps over
// the wall time of the whole run (both roles, every message).
// Both roles speak as the nodes do, every message sealed and opened by the SIL bus's
// authentication (sil/nodes/bus.hpp: HMAC-SHA-512-256 envelopes); `plain` sends bare LCM, as
// before authentication, for the cost of it.
// Usage: bench_lcm [STEPS [URL [authenticated|plain]]]   (default 4000 steps,
// udpm://239.255.76.67:7693?ttl=0 -- a port of its own, so that it cannot cross a SIL run --,
// authenticated); bench_lcm mac: the cost of sealing and opening one message of each size the
// SIL sends, ns per message, medians of 9 batches.
// Prints one JSON object on stdout.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "detune/command_t.hpp"
#include "detune/gnss_t.hpp"
#include "detune/gyro_t.hpp"
#include "detune/mru_t.hpp"
#include "detune/rudder_t.hpp"
#include "detune/shaft_t.hpp"
#include "detune/speedlog_t.hpp"
#include "detune/status_t.hpp"
#include "detune/tick_t.hpp"
#include "detune/truth_t.hpp"
#include "auth/authenticator.hpp"
#include "detune/run_config_t.hpp"
#include "nodes/bus.hpp"
#include "nodes/channels.hpp"
#include "nodes/transport.hpp"
#include "scenario/scenario.hpp"

#include <cmath>

using Clock = std::chrono::steady_clock;
namespace ch = detune::sil::channel;

namespace {

constexpr int64_t kHandshake = -1;  // tick/command step of the start handshake

// A role's link to the bus: through the SIL's authenticated Bus, or bare LCM.
class Link {
  public:
    Link(lcm::LCM& lcm, const detune::sil::RunKey& key, bool authenticated)
        : lcm_(lcm), bus_(lcm, nullptr, key), authenticated_(authenticated) {}
    template <class M>
    void publish(const char* channel, const M& m) {
        if (authenticated_) return bus_.publish(channel, m);
        const auto bytes = detune::sil::Bus::encode(m);
        lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
    }
    template <class Node>
    void subscribe(const char* channel, void (Node::*method)(const lcm::ReceiveBuffer*, const std::string&),
                   Node* node) {
        if (authenticated_)
            bus_.subscribe(channel, method, node);
        else
            lcm_.subscribe(channel, method, node);
    }

  private:
    lcm::LCM& lcm_;
    detune::sil::Bus bus_;
    bool authenticated_;
};

// The scenario defaults the nodes would run with: the plant step, plant steps per bridge
// cycle and per sample of each sensor, and the bridge's source id.
struct Rates {
    double dt;
    int64_t decimation;
    int64_t mru, gyro, shaft, rudder, speedlog, gnss;
    int32_t source_id;
};
Rates default_rates() {
    const auto s = detune::sil::Scenario::parse("", "bench");
    const double dt = s.real("plant.dt");
    auto steps_of = [&](const char* rate_key) { return std::llround(1.0 / (s.real(rate_key) * dt)); };
    return Rates{dt,
                 steps_of("bridge.rate_hz"),
                 steps_of("sensors.mru.rate_hz"),
                 steps_of("sensors.gyro.rate_hz"),
                 steps_of("sensors.shaft.rate_hz"),
                 steps_of("sensors.rudder.rate_hz"),
                 steps_of("sensors.speedlog.rate_hz"),
                 steps_of("sensors.gnss.rate_hz"),
                 static_cast<int32_t>(s.integer("bridge.source_id"))};
}

class BridgeRole {
  public:
    BridgeRole(lcm::LCM& lcm, Link& link, int32_t source_id) : lcm_(lcm), bus_(link), source_id_(source_id) {
        for (const char* c : {ch::kMru, ch::kGyro, ch::kSpeedLog, ch::kGnss, ch::kShaft, ch::kRudder, ch::kTruth})
            link.subscribe(c, &BridgeRole::on_sensor, this);
        link.subscribe(ch::kTick, &BridgeRole::on_tick, this);
    }
    int run() {
        while (!done_) {
            if (lcm_.handleTimeout(5000) <= 0) return 1;  // the plant went away
        }
        return bad_ == 0 ? 0 : 1;
    }

  private:
    void on_sensor(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
        bool ok = true;
        if (channel == ch::kMru)
            ok = detune::sil::decode_exact(rbuf, mru_);
        else if (channel == ch::kGyro)
            ok = detune::sil::decode_exact(rbuf, gyro_);
        else if (channel == ch::kSpeedLog)
            ok = detune::sil::decode_exact(rbuf, speedlog_);
        else if (channel == ch::kGnss)
            ok = detune::sil::decode_exact(rbuf, gnss_);
        else if (channel == ch::kShaft)
            ok = detune::sil::decode_exact(rbuf, shaft_);
        else if (channel == ch::kRudder)
            ok = detune::sil::decode_exact(rbuf, rudder_);
        else
            ok = detune::sil::decode_exact(rbuf, truth_);
        bad_ += ok ? 0 : 1;
    }
    void on_tick(const lcm::ReceiveBuffer* rbuf, const std::string&) {
        detune::tick_t tick{};
        if (!detune::sil::decode_exact(rbuf, tick)) {
            ++bad_;
            return;
        }
        if (!tick.bridge_cycle) return;
        detune::status_t status{};
        status.utime = tick.utime;
        status.seq = seq_;
        status.step = tick.step;
        status.roll_amplitude = mru_.roll;
        bus_.publish(ch::kStatus, status);
        detune::command_t command{};
        command.utime = tick.utime;
        command.seq = seq_++;
        command.step = tick.step;
        command.source_id = source_id_;
        command.shaft_speed_setpoint = shaft_.shaft_speed;
        command.rudder_angle_setpoint = rudder_.angle;
        bus_.publish(ch::kCommand, command);
        if (tick.last) done_ = true;
    }

    lcm::LCM& lcm_;
    Link& bus_;
    int32_t source_id_;
    detune::mru_t mru_{};
    detune::gyro_t gyro_{};
    detune::speedlog_t speedlog_{};
    detune::gnss_t gnss_{};
    detune::shaft_t shaft_{};
    detune::rudder_t rudder_{};
    detune::truth_t truth_{};
    int64_t seq_ = 0;
    long bad_ = 0;
    bool done_ = false;
};

class PlantRole {
  public:
    PlantRole(lcm::LCM& lcm, Link& link, const Rates& rates) : lcm_(lcm), bus_(link), rates_(rates) {
        link.subscribe(ch::kCommand, &PlantRole::on_command, this);
    }

    // Ticks of the handshake until the bridge answers (its subscriptions are then in place).
    void handshake() {
        const auto deadline = Clock::now() + std::chrono::seconds(10);
        while (answered_ != kHandshake) {
            if (Clock::now() > deadline) throw std::runtime_error("the bridge role did not answer in 10 s");
            detune::tick_t tick{0, 0, kHandshake, true, false};
            bus_.publish(ch::kTick, tick);
            lcm_.handleTimeout(20);
        }
        while (lcm_.handleTimeout(0) > 0) {
        }
    }

    void run(int64_t steps, std::vector<double>& rtt_us) {
        for (int64_t k = 0; k < steps; ++k) {
            const bool cycle = k % rates_.decimation == 0 || k == steps - 1;
            const bool last = k == steps - 1;
            const int64_t utime = std::llround(static_cast<double>(k) * rates_.dt * 1e6);
            const auto t0 = Clock::now();
            publish_sensors(k, utime);
            detune::truth_t truth{};
            truth.utime = utime;
            truth.seq = k;
            truth.step = k;
            bus_.publish(ch::kTruth, truth);
            detune::tick_t tick{utime, seq_tick_++, k, cycle, last};
            bus_.publish(ch::kTick, tick);
            if (!cycle) continue;
            const auto deadline = t0 + std::chrono::seconds(5);
            while (answered_ != k) {
                if (Clock::now() > deadline)
                    throw std::runtime_error("no BRIDGE_CMD for step " + std::to_string(k) + " within 5 s");
                lcm_.handleTimeout(100);
            }
            rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        }
    }

  private:
    void on_command(const lcm::ReceiveBuffer* rbuf, const std::string&) {
        detune::command_t c{};
        if (detune::sil::decode_exact(rbuf, c)) answered_ = c.step;
    }
    template <class M>
    void stamp_publish(const char* channel, M m, int64_t utime, int64_t& seq) {
        m.utime = utime;
        m.seq = seq++;
        bus_.publish(channel, m);
    }
    void publish_sensors(int64_t k, int64_t utime) {
        detune::mru_t mru{};
        mru.roll = 0.1;
        if (k % rates_.mru == 0) stamp_publish(ch::kMru, mru, utime, seq_[0]);
        if (k % rates_.gyro == 0) stamp_publish(ch::kGyro, detune::gyro_t{}, utime, seq_[1]);
        if (k % rates_.shaft == 0) stamp_publish(ch::kShaft, detune::shaft_t{}, utime, seq_[2]);
        if (k % rates_.rudder == 0) stamp_publish(ch::kRudder, detune::rudder_t{}, utime, seq_[3]);
        if (k % rates_.speedlog == 0) stamp_publish(ch::kSpeedLog, detune::speedlog_t{}, utime, seq_[4]);
        if (k % rates_.gnss == 0) stamp_publish(ch::kGnss, detune::gnss_t{}, utime, seq_[5]);
    }

    lcm::LCM& lcm_;
    Link& bus_;
    Rates rates_;
    int64_t answered_ = -2;
    int64_t seq_tick_ = 0;
    int64_t seq_[6] = {};
};

double percentile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

// Seal + open of one message of `size` bytes, ns: median of 9 batches.
double mac_ns(size_t size) {
    const auto key = detune::sil::generate_run_key();
    detune::sil::Authenticator sender(key), receiver(key);
    const std::vector<uint8_t> payload(size, 0x5a);
    std::vector<uint8_t> sealed;
    constexpr int kPerBatch = 20000;
    std::vector<double> batches;
    for (int b = 0; b < 9; ++b) {
        const auto t0 = Clock::now();
        for (int i = 0; i < kPerBatch; ++i) {
            sender.seal(ch::kMru, payload.data(), payload.size(), sealed);
            const uint8_t* p = nullptr;
            size_t n = 0;
            if (receiver.open(ch::kMru, sealed.data(), sealed.size(), p, n) != detune::sil::AuthVerdict::Accepted)
                throw std::runtime_error("a sealed message did not open");
        }
        batches.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / kPerBatch);
    }
    std::sort(batches.begin(), batches.end());
    return batches[batches.size() / 2];
}

int mac_cost() {
    const size_t mru = static_cast<size_t>(detune::mru_t{}.getEncodedSize());
    const size_t command = static_cast<size_t>(detune::command_t{}.getEncodedSize());
    const size_t truth = static_cast<size_t>(detune::truth_t{}.getEncodedSize());
    const size_t status = static_cast<size_t>(detune::status_t{}.getEncodedSize());
    const size_t config = static_cast<size_t>(detune::run_config_t{}.getEncodedSize());
    std::printf(
        "{\"mac_ns\": {\"mru_%zu_B\": %.1f, \"command_%zu_B\": %.1f, \"truth_%zu_B\": %.1f, "
        "\"status_%zu_B\": %.1f, \"run_config_%zu_B\": %.1f}, \"envelope_bytes\": %zu}\n",
        mru, mac_ns(mru), command, mac_ns(command), truth, mac_ns(truth), status, mac_ns(status), config,
        mac_ns(config), detune::sil::Authenticator::kOverheadBytes);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::string(argv[1]) == "mac") return mac_cost();
    const int64_t steps = argc > 1 ? std::atoll(argv[1]) : 4000;
    const std::string url = argc > 2 ? argv[2] : "udpm://239.255.76.67:7693?ttl=0";
    const std::string mode = argc > 3 ? argv[3] : "authenticated";
    if (steps < 2 || (mode != "authenticated" && mode != "plain")) {
        std::fprintf(stderr, "usage: %s [STEPS >= 2 [URL [authenticated|plain]]] | mac\n", argv[0]);
        return 2;
    }
    const bool authenticated = mode == "authenticated";
    const auto key = detune::sil::generate_run_key();  // drawn before the fork: both roles hold it
    std::fflush(stdout);
    const pid_t child = fork();
    if (child < 0) {
        std::perror("fork");
        return 1;
    }
    try {
        const Rates rates = default_rates();
        auto lcm = detune::sil::open_lcm(url);
        Link link(*lcm, key, authenticated);
        if (child == 0) {
            BridgeRole bridge(*lcm, link, rates.source_id);
            std::_Exit(bridge.run());
        }
        PlantRole plant(*lcm, link, rates);
        plant.handshake();
        std::vector<double> rtt;
        rtt.reserve(static_cast<std::size_t>(steps));
        const auto t0 = Clock::now();
        plant.run(steps, rtt);
        const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
        int status = 0;
        waitpid(child, &status, 0);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            std::fprintf(stderr, "bench_lcm: the bridge role failed (status %d)\n", status);
            return 1;
        }
        std::printf(
            "{\"url\": \"%s\", \"mode\": \"%s\", \"steps\": %lld, \"bridge_cycles\": %zu, \"wall_s\": %.6f, "
            "\"steps_per_s\": %.1f, \"roundtrip_us_median\": %.2f, \"roundtrip_us_p99\": %.2f, "
            "\"roundtrip_us_max\": %.2f}\n",
            url.c_str(), mode.c_str(), static_cast<long long>(steps), rtt.size(), wall,
            static_cast<double>(steps) / wall, percentile(rtt, 0.5), percentile(rtt, 0.99), percentile(rtt, 1.0));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_lcm: %s\n", e.what());
        if (child > 0) {
            kill(child, SIGTERM);
            waitpid(child, nullptr, 0);
        }
        return 1;
    }
    return 0;
}
