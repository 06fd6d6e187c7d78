#include "nmea450/sensor_gateway.hpp"

#include "nmea450/datagram.hpp"

#include <cmath>
#include <stdexcept>

namespace detune::sil::nmea450 {
namespace {

template <class Message>
Message decoded(const std::string& channel, const std::vector<uint8_t>& bytes) {
    Message m{};
    const int n = static_cast<int>(bytes.size());
    if (m.decode(bytes.data(), 0, n) != n) throw std::logic_error("nmea450 gateway: " + channel + " does not decode");
    return m;
}

}  // namespace

SensorGateway::SensorGateway(const Scenario& scenario, EventLog* log, uint16_t port_base)
    : sources_(Sources::from(scenario)),
      plane_(scenario.radians("sensors.nmea450.reference_latitude_deg"),
             scenario.radians("sensors.nmea450.reference_longitude_deg")),
      compose_(plane_),
      log_(log) {
    for (int g = 0; g < kSensorGroups; ++g)
        sockets_[static_cast<size_t>(g)] =
            std::make_unique<MulticastSocket>(static_cast<Group>(g), MulticastSocket::Role::Sender, port_base);
}

void SensorGateway::log(const std::string& channel, int64_t utime, const void* data, size_t size) {
    if (log_) log_->write(channel, utime, data, static_cast<int32_t>(size));
}

void SensorGateway::send_lines(Group group, const std::string& sfi, int64_t utime,
                               const std::vector<std::string>& sentences) {
    Datagram d;
    uint32_t& n = line_count_[sfi];
    for (const auto& s : sentences) d.add_line(sfi, "", n++ % 1000000000u, utime / 1000, s);
    sockets_[static_cast<size_t>(group)]->send(d.bytes());
    log(log_channel(group), utime, d.bytes().data(), d.bytes().size());
}

void SensorGateway::send(const std::string& channel, int64_t utime, const std::vector<uint8_t>& bytes) {
    const int c = bridge_input_index(channel);
    if (c < 0 || c >= kSensorChannels) throw std::logic_error("nmea450 gateway: " + channel + " is not a sensor");
    std::vector<std::string> sentences;
    try {
        switch (c) {
            case kMruChannel:
                sentences = compose_.mru(decoded<detune::mru_t>(channel, bytes));
                break;
            case kGyroChannel:
                sentences = compose_.gyro(decoded<detune::gyro_t>(channel, bytes));
                break;
            case kSpeedLogChannel:
                sentences = compose_.speed_log(decoded<detune::speedlog_t>(channel, bytes));
                break;
            case kGnssChannel:
                sentences = compose_.gnss(decoded<detune::gnss_t>(channel, bytes));
                break;
            case kShaftChannel:
                sentences = compose_.shaft(decoded<detune::shaft_t>(channel, bytes));
                break;
            default:
                sentences = compose_.rudder(decoded<detune::rudder_t>(channel, bytes));
                break;
        }
    } catch (const std::invalid_argument&) {
        // A value no sentence can carry (an injected NaN, a value beyond its field): a real
        // instrument sends nothing usable either, so the bridge hears nothing and calls the
        // channel stale in time. The sample is still logged: it is what the ship measured.
        log(channel, utime, bytes.data(), bytes.size());
        return;
    }
    log(channel, utime, bytes.data(), bytes.size());  // the sample, as the tools read it
    send_lines(group_of(static_cast<SensorChannel>(c)), sources_.sensor[static_cast<size_t>(c)], utime, sentences);
}

void SensorGateway::end_step(int64_t step, int64_t utime) {
    const std::vector<std::string> tick{tick_sentence(step)};
    for (int g = 0; g < kSensorGroups; ++g) send_lines(static_cast<Group>(g), kPlantTickSfi, utime, tick);
}

}  // namespace detune::sil::nmea450
