#include "pil/sample_lines.hpp"

#include "pil/serial_line.hpp"

namespace detune::sil::pil {
namespace {

// The LCM message each composer takes, from the firmware's sample (the inverse of BridgeNode::on_sensor).
detune::mru_t mru_of(const dtn_mru_sample_t& s) {
    detune::mru_t m{};
    m.utime = s.h.utime_us;
    m.roll = s.roll;
    m.pitch = s.pitch;
    m.heave = s.heave;
    m.roll_rate = s.roll_rate;
    m.pitch_rate = s.pitch_rate;
    m.yaw_rate = s.yaw_rate;
    return m;
}
detune::gnss_t gnss_of(const dtn_gnss_sample_t& s) {
    detune::gnss_t m{};
    m.utime = s.h.utime_us;
    m.north = s.north;
    m.east = s.east;
    m.sog = s.sog;
    m.cog = s.cog;
    return m;
}
template <class Message, class Sample, class Field>
Message one_value(const Sample& s, Field Message::*field, double value) {
    Message m{};
    m.utime = s.h.utime_us;
    m.*field = value;
    return m;
}

}  // namespace

SampleLines::SampleLines(const Scenario& scenario)
    : sources_(nmea450::Sources::from(scenario)),
      plane_(scenario.radians("sensors.nmea450.reference_latitude_deg"),
             scenario.radians("sensors.nmea450.reference_longitude_deg")),
      sentences_(plane_) {}

std::vector<std::string> SampleLines::of(const dtn_bridge_inputs_t& in) const {
    std::vector<std::string> lines;
    auto add = [&](int channel, const dtn_sample_header_t& h, const std::vector<std::string>& sentences) {
        for (const auto& s : sentences) lines.push_back(tagged_line(sources_.sensor[channel], h.utime_us, s));
    };
    if (in.mru.h.fresh) add(kMruChannel, in.mru.h, sentences_.mru(mru_of(in.mru)));
    if (in.gyro.h.fresh)
        add(kGyroChannel, in.gyro.h,
            sentences_.gyro(one_value(in.gyro, &detune::gyro_t::heading, static_cast<double>(in.gyro.heading))));
    if (in.speedlog.h.fresh)
        add(kSpeedLogChannel, in.speedlog.h,
            sentences_.speed_log(
                one_value(in.speedlog, &detune::speedlog_t::speed, static_cast<double>(in.speedlog.speed))));
    if (in.gnss.h.fresh) add(kGnssChannel, in.gnss.h, sentences_.gnss(gnss_of(in.gnss)));
    if (in.shaft.h.fresh)
        add(kShaftChannel, in.shaft.h,
            sentences_.shaft(
                one_value(in.shaft, &detune::shaft_t::shaft_speed, static_cast<double>(in.shaft.shaft_speed))));
    if (in.rudder.h.fresh)
        add(kRudderChannel, in.rudder.h,
            sentences_.rudder(one_value(in.rudder, &detune::rudder_t::angle, static_cast<double>(in.rudder.angle))));
    return lines;
}

}  // namespace detune::sil::pil
