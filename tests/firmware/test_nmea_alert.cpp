// BAM alerts: states, ALF/ALC/HBT/ARC written, ACN/ARC read (firmware/src/nmea/alert.c, alert_write.c).
#include <catch2/catch.hpp>

#include <string>

#include "detune/nmea_alert.h"
#include "nmea_test_util.hpp"

using nmeatest::framed;
using nmeatest::parse;

namespace {
constexpr int64_t kT = (12 * 3600 + 35 * 60 + 19) * 1000000LL + 500000;  // 12:35:19.50

std::string alf(dtn_nmea_alerts_t& a, int i) {
    char b[83];
    size_t n = 0;
    REQUIRE(dtn_nmea_write_alf(&a, i, "II", b, sizeof b, &n) == DTN_NMEA_OK);
    return std::string(b, n);
}

dtn_nmea_alert_command_t command(uint32_t id, char c) {
    dtn_nmea_alert_command_t cmd{{'D', 'T', 'N', '\0'}, id, 1u, c};
    return cmd;
}
}  // namespace

TEST_CASE("nmea alerts: parametric roll raised, acknowledged, rectified") {
    dtn_nmea_alerts_t a;
    dtn_nmea_alerts_init(&a);
    CHECK(dtn_nmea_alerts_update(&a, DTN_ALARM_PARAMETRIC_ROLL, DTN_MODE_MONITOR, kT) == 0x1u);
    CHECK(a.alert[0].state == DTN_ALERT_ACTIVE_UNACKNOWLEDGED);
    CHECK(alf(a, 0) == framed("$IIALF,1,1,0,123519.50,B,A,V,DTN,10001,1,2,0,PARAMETRIC ROLL"));
    CHECK(dtn_nmea_alerts_update(&a, DTN_ALARM_PARAMETRIC_ROLL, DTN_MODE_ACTIVE, kT + 100000) == 0x2u);
    CHECK(alf(a, 1) == framed("$IIALF,1,1,1,123519.60,B,W,V,DTN,10002,1,2,0,DETUNING ACTIVE"));
    uint32_t changed = 0;
    const auto ack = command(10001, 'A');
    CHECK(dtn_nmea_alerts_command(&a, &ack, kT + 200000, &changed));
    CHECK(changed == 0x1u);
    CHECK(a.alert[0].state == DTN_ALERT_ACTIVE_ACKNOWLEDGED);
    CHECK(a.alert[0].revision == 3u);
    CHECK(dtn_nmea_alerts_update(&a, 0u, DTN_MODE_ACTIVE, kT + 300000) == 0x1u);
    CHECK(a.alert[0].state == DTN_ALERT_NORMAL);  // acknowledged, then rectified: normal
    // detuning active ends before it is acknowledged: rectified-unacknowledged, then acknowledged: normal
    CHECK(dtn_nmea_alerts_update(&a, 0u, DTN_MODE_MONITOR, kT + 400000) == 0x2u);
    CHECK(a.alert[1].state == DTN_ALERT_RECTIFIED_UNACKNOWLEDGED);
    const auto ack2 = command(10002, 'A');
    CHECK(dtn_nmea_alerts_command(&a, &ack2, kT, &changed));
    CHECK(a.alert[1].state == DTN_ALERT_NORMAL);
    CHECK(dtn_nmea_alerts_update(&a, 0u, DTN_MODE_MONITOR, kT) == 0u);  // nothing changes twice
}

TEST_CASE("nmea alerts: silence, request and the refused commands (ARC)") {
    dtn_nmea_alerts_t a;
    dtn_nmea_alerts_init(&a);
    dtn_nmea_alerts_update(&a, DTN_ALARM_RUDDER_FAULT, DTN_MODE_MONITOR, kT);
    uint32_t changed = 0;
    const auto silence = command(10008, 'S');
    CHECK(dtn_nmea_alerts_command(&a, &silence, kT, &changed));
    CHECK(a.alert[7].state == DTN_ALERT_ACTIVE_SILENCED);
    CHECK_FALSE(dtn_nmea_alerts_command(&a, &silence, kT, &changed));  // already silenced
    const auto request = command(10008, 'Q');
    CHECK(dtn_nmea_alerts_command(&a, &request, kT, &changed));
    CHECK(changed == 0u);
    const auto transfer = command(10008, 'O');
    CHECK_FALSE(dtn_nmea_alerts_command(&a, &transfer, kT, &changed));
    const auto normal_ack = command(10003, 'A');
    CHECK_FALSE(dtn_nmea_alerts_command(&a, &normal_ack, kT, &changed));  // nothing to acknowledge
    auto other = command(10001, 'A');
    other.maker[0] = 'X';
    CHECK_FALSE(dtn_nmea_alerts_command(&a, &other, kT, &changed));
    const auto unknown = command(10009, 'A');
    CHECK_FALSE(dtn_nmea_alerts_command(&a, &unknown, kT, &changed));
    auto instance = command(10008, 'A');
    instance.instance = 2;
    CHECK_FALSE(dtn_nmea_alerts_command(&a, &instance, kT, &changed));
    CHECK(a.alert[7].state == DTN_ALERT_ACTIVE_SILENCED);
    char b[83];
    size_t n = 0;
    REQUIRE(dtn_nmea_write_arc(&transfer, kT, "II", b, sizeof b, &n) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$IIARC,123519.50,DTN,10008,1,O"));
    dtn_nmea_sentence_t s;
    const std::string arc(b, n);
    REQUIRE(parse(arc, s) == DTN_NMEA_OK);
    dtn_nmea_alert_command_t back;
    REQUIRE(dtn_nmea_read_arc(&s, &back) == DTN_NMEA_OK);
    CHECK(std::string(back.maker) == "DTN");
    CHECK(back.alert_id == 10008u);
    CHECK(back.instance == 1u);
    CHECK(back.command == 'O');
}

TEST_CASE("nmea alerts: ACN read, with its reasons") {
    dtn_nmea_sentence_t s;
    dtn_nmea_alert_command_t c;
    const std::string acn = framed("$CAACN,123519.50,DTN,10001,1,A,C");
    REQUIRE(parse(acn, s) == DTN_NMEA_OK);
    REQUIRE(dtn_nmea_read_acn(&s, &c) == DTN_NMEA_OK);
    CHECK(std::string(c.maker) == "DTN");
    CHECK(c.alert_id == 10001u);
    CHECK(c.instance == 1u);
    CHECK(c.command == 'A');
    CHECK(dtn_nmea_read_arc(&s, &c) == DTN_NMEA_ERR_UNKNOWN_SENTENCE);
    const std::vector<std::pair<std::string, dtn_nmea_error_t>> table = {
        {"$CAACN,,DTN,10001,1,S,C", DTN_NMEA_OK},
        {"$CAACN,,DTN,10001,1,A,V", DTN_NMEA_ERR_FIELD_SYNTAX},
        {"$CAACN,,DTN,10001,1,X,C", DTN_NMEA_ERR_FIELD_SYNTAX},
        {"$CAACN,,,10001,1,A,C", DTN_NMEA_ERR_FIELD_EMPTY},
        {"$CAACN,,DTNX,10001,1,A,C", DTN_NMEA_ERR_FIELD_SYNTAX},
        {"$CAACN,,DTN,99999999,1,A,C", DTN_NMEA_ERR_FIELD_RANGE},
        {"$CAACN,,DTN,10001,,A,C", DTN_NMEA_ERR_FIELD_EMPTY},
        {"$CAACN,,DTN,10001,1,A", DTN_NMEA_ERR_FIELD_COUNT},
        {"$CAACN,,DTN", DTN_NMEA_ERR_FIELD_COUNT},
    };
    for (const auto& [body, expected] : table) {
        INFO(body);
        const std::string line = framed(body);
        REQUIRE(parse(line, s) == DTN_NMEA_OK);
        CHECK(dtn_nmea_read_acn(&s, &c) == expected);
    }
}

TEST_CASE("nmea alerts: ALC lists the active alerts four per sentence, HBT, every ALF fits") {
    dtn_nmea_alerts_t a;
    dtn_nmea_alerts_init(&a);
    char b[83];
    size_t n = 0;
    int pages = 0;
    REQUIRE(dtn_nmea_write_alc(&a, 0, "II", b, sizeof b, &n, &pages) == DTN_NMEA_OK);
    CHECK(pages == 1);
    CHECK(std::string(b, n) == framed("$IIALC,01,01,0,0"));
    const uint32_t all = DTN_ALARM_PARAMETRIC_ROLL | DTN_ALARM_MRU_FAULT | DTN_ALARM_GYRO_FAULT |
                         DTN_ALARM_SPEEDLOG_FAULT | DTN_ALARM_GNSS_FAULT;
    dtn_nmea_alerts_update(&a, all, DTN_MODE_ACTIVE, kT);
    REQUIRE(dtn_nmea_write_alc(&a, 0, "II", b, sizeof b, &n, &pages) == DTN_NMEA_OK);
    CHECK(pages == 2);
    CHECK(std::string(b, n) == framed("$IIALC,02,01,1,4,DTN,10001,1,2,DTN,10002,1,2,DTN,10003,1,2,DTN,10004,1,2"));
    REQUIRE(dtn_nmea_write_alc(&a, 1, "II", b, sizeof b, &n, &pages) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$IIALC,02,02,2,2,DTN,10005,1,2,DTN,10006,1,2"));
    CHECK(dtn_nmea_write_alc(&a, 2, "II", b, sizeof b, &n, &pages) == DTN_NMEA_ERR_FIELD_RANGE);
    for (int k = 0; k < 12; ++k) {
        REQUIRE(dtn_nmea_write_hbt(&a, 30, "II", b, sizeof b, &n) == DTN_NMEA_OK);
        CHECK(std::string(b, n) == framed("$IIHBT,30,A," + std::to_string(k % 10)));
    }
    CHECK(dtn_nmea_write_hbt(&a, 0, "II", b, sizeof b, &n) == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(dtn_nmea_write_hbt(&a, 1000, "II", b, sizeof b, &n) == DTN_NMEA_ERR_FIELD_RANGE);
    // the longest ALF: revision 99 at 23:59:59.99 of each alert
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i) {
        a.alert[i].revision = 99;
        a.alert[i].changed_utime = 86399990000LL;
        const std::string s = alf(a, i);
        CHECK(s.size() <= 82u);
        CHECK(s.find(",235959.99,") != std::string::npos);
    }
    CHECK(dtn_nmea_write_alf(&a, 8, "II", b, sizeof b, &n) == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(std::string(dtn_nmea_alert_text(4)) == "SPEED LOG FAULT");  // 15 characters + NUL in 16
    CHECK(std::string(dtn_nmea_alert_text(8)).empty());
}
