// `detune nmea decode` (sil/nmea450/sentence_report.hpp, docs/nmea.md "detune nmea"): a
// table of valid and invalid sentences, each with the exact JSON object the firmware's
// parser and decoder make of it -- through the class and through the command line. The
// values are the firmware's conversions (docs/nmea.md, CONVERSIONS) printed as the
// shortest text that reads back to the same double: 90.0 deg = 1.5707963267948966 rad,
// 10.00 kn = 5.144444444444445 m/s, 85.2 rev/min = 1.42 rev/s, RSA -5.0 (to port) =
// +0.08726646259971647 rad (the bridge's rudder is positive to port); the GGA at the
// reference point (60 N, 5 E) is 7.9e-10 m north of it, the projection's rounding.
#include "nmea450/sentence_report.hpp"
#include "sil_test_util.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace {

const std::vector<std::pair<std::string, std::string>> kTable = {
    {"$HEHDT,90.0,T*16",
     "{\"talker\":\"HE\",\"formatter\":\"HDT\",\"channel\":\"gyro\",\"valid\":true,\"error\":null,\"heading_rad\":1."
     "5707963267948966}"},
    {"$HEHDT,,T*01",
     "{\"talker\":\"HE\",\"formatter\":\"HDT\",\"channel\":\"gyro\",\"valid\":false,\"error\":\"field_empty\"}"},
    {"$HEHDT,90.0,M*0F",
     "{\"talker\":\"HE\",\"formatter\":\"HDT\",\"channel\":\"gyro\",\"valid\":false,\"error\":\"unit\"}"},
    {"$PSXN,23,1.000,-2.000,,0.100*39",
     "{\"talker\":\"P\",\"formatter\":\"SXN\",\"channel\":\"mru\",\"valid\":true,\"error\":null,\"roll_rad\":0."
     "017453292519943295,\"pitch_rad\":-0.03490658503988659,\"heave_m\":0.1}"},
    {"$PSXN,24,0.500,0.000,-1.000,*38",
     "{\"talker\":\"P\",\"formatter\":\"SXN\",\"channel\":\"mru\",\"valid\":true,\"error\":null,\"roll_rate_rad_s\":0."
     "008726646259971648,\"pitch_rate_rad_s\":0.0,\"yaw_rate_rad_s\":-0.017453292519943295}"},
    {"$VWVBW,10.00,,A,,,V*7A",
     "{\"talker\":\"VW\",\"formatter\":\"VBW\",\"channel\":\"speedlog\",\"valid\":true,\"error\":null,\"speed_mps\":5."
     "144444444444445}"},
    {"$VWVBW,10.00,,V,,,V*6D",
     "{\"talker\":\"VW\",\"formatter\":\"VBW\",\"channel\":\"speedlog\",\"valid\":false,\"error\":\"status_invalid\"}"},
    {"$GPGGA,120000.00,6000.00000,N,00500.00000,E,1,08,1.0,0.0,M,0.0,M,,*55",
     "{\"talker\":\"GP\",\"formatter\":\"GGA\",\"channel\":\"gnss\",\"valid\":true,\"error\":null,\"north_m\":7."
     "916319152754129e-10,\"east_m\":0.0}"},
    {"$GPGGA,120000.00,6000.00000,N,00500.00000,E,0,08,1.0,0.0,M,0.0,M,,*54",
     "{\"talker\":\"GP\",\"formatter\":\"GGA\",\"channel\":\"gnss\",\"valid\":false,\"error\":\"status_invalid\"}"},
    {"$GPVTG,45.0,T,,M,10.00,N,18.52,K,A*33",
     "{\"talker\":\"GP\",\"formatter\":\"VTG\",\"channel\":\"gnss\",\"valid\":true,\"error\":null,\"sog_mps\":5."
     "144444444444445,\"cog_rad\":0.7853981633974483}"},
    {"$ERRPM,S,0,85.2,,A*47",
     "{\"talker\":\"ER\",\"formatter\":\"RPM\",\"channel\":\"shaft\",\"valid\":true,\"error\":null,\"shaft_speed_"
     "revps\":1.42}"},
    {"$RIRSA,-5.0,A,,*1C",
     "{\"talker\":\"RI\",\"formatter\":\"RSA\",\"channel\":\"rudder\",\"valid\":true,\"error\":null,\"rudder_angle_"
     "rad\":0.08726646259971647}"},
    {"$IIHTC,V,5.0,L,R,,,,,,,,,*10",
     "{\"talker\":\"II\",\"formatter\":\"HTC\",\"valid\":false,\"error\":\"unknown_sentence\"}"},
    {"$HEHDT,90.0,T*17", "{\"talker\":null,\"formatter\":null,\"valid\":false,\"error\":\"checksum\"}"},
    {"$HEHDT,90.0,T", "{\"talker\":null,\"formatter\":null,\"valid\":false,\"error\":\"no_checksum\"}"},
    {"HEHDT,90.0,T*16", "{\"talker\":null,\"formatter\":null,\"valid\":false,\"error\":\"no_start\"}"},
    {"$HEHDT,90.0000000000000000000000000000000000000000000000000000000001,T*27",
     "{\"talker\":\"HE\",\"formatter\":\"HDT\",\"channel\":\"gyro\",\"valid\":true,\"error\":null,\"heading_rad\":1."
     "5707963267948966}"},
    {"$HEHDT,90.0,T*16$HEHDT,91.0,T*17",
     "{\"talker\":null,\"formatter\":null,\"valid\":false,\"error\":\"checksum_syntax\"}"},
    {"\\s:HE0001,n:7,c:1234*7B\\$HEHDT,90.0,T*16",
     "{\"source\":\"HE0001\",\"line_count\":7,\"time\":1234,\"talker\":\"HE\",\"formatter\":\"HDT\",\"channel\":"
     "\"gyro\",\"valid\":true,\"error\":null,\"heading_rad\":1.5707963267948966}"},
    {"\\s:HE0001,n:7,c:1234*7C\\$HEHDT,90.0,T*16",
     "{\"talker\":null,\"formatter\":null,\"valid\":false,\"error\":\"tag_checksum\"}"},
};

}  // namespace

TEST_CASE("detune nmea decode: a table of valid and invalid sentences gives the exact JSON of each") {
    detune::sil::nmea450::SentenceReport report(60.0 * M_PI / 180.0, 5.0 * M_PI / 180.0);
    for (const auto& [sentence, json] : kTable) {
        INFO(sentence);
        CHECK(report.json(sentence + "\r\n") == json);
    }
}

TEST_CASE("detune nmea decode: the command line prints one object per input line, LF or CR LF") {
    const std::string input = siltest::out_path("nmea-decode-table") + ".txt";
    {
        std::ofstream out(input, std::ios::binary);
        for (size_t i = 0; i < kTable.size(); ++i) out << kTable[i].first << (i % 2 ? "\r\n" : "\n");
    }
    FILE* p = ::popen((std::string(DETUNE_CLI) + " nmea decode " + input).c_str(), "r");
    REQUIRE(p != nullptr);
    std::string output;
    char buffer[4096];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, p)) > 0;) output.append(buffer, n);
    CHECK(::pclose(p) == 0);
    std::string expected;
    for (const auto& row : kTable) expected += row.second + "\n";
    CHECK(output == expected);
}

TEST_CASE("detune nmea decode: an input that cannot be read is refused naming it") {
    const std::string missing = siltest::out_path("nmea-decode-missing") + ".txt";
    std::remove(missing.c_str());
    FILE* p = ::popen((std::string(DETUNE_CLI) + " nmea decode " + missing + " 2>&1").c_str(), "r");
    REQUIRE(p != nullptr);
    std::string output;
    char buffer[4096];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, p)) > 0;) output.append(buffer, n);
    CHECK(WEXITSTATUS(::pclose(p)) == 1);
    CHECK(output == "detune: error: " + missing + ": cannot be read\n");
}
