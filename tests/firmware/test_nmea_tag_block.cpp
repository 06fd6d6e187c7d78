// IEC 61162-450 datagrams: header, lines, TAG blocks (firmware/src/nmea/tag_block.c).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "detune/nmea_tag_block.h"
#include "nmea_test_util.hpp"

using nmeatest::framed;
using nmeatest::tag_block;

namespace {
const std::string kHeader("UdPbC\0", 6);

struct Line {
    dtn_nmea_error_t error;
    dtn_nmea450_line_t line;
};

std::vector<Line> lines_of(const std::string& datagram) {
    std::vector<Line> out;
    size_t offset = DTN_NMEA450_HEADER_LENGTH;
    Line l{};
    while (dtn_nmea450_next_line(datagram.data(), datagram.size(), &offset, &l.line, &l.error)) {
        out.push_back(l);
    }
    return out;
}
}  // namespace

TEST_CASE("nmea 61162-450: a datagram of two lines with their TAG blocks") {
    const std::string hdt = framed("$HEHDT,123.4,T"), rot = framed("$TIROT,-3.0,A");
    const std::string datagram = kHeader + tag_block("s:HE0001,d:DT0001,n:12,c:1700000000") + hdt +
                                 tag_block("g:1-2-34,s:TI0002,n:999999999") + rot;
    REQUIRE(dtn_nmea450_check_header(datagram.data(), datagram.size()) == DTN_NMEA_OK);
    const auto lines = lines_of(datagram);
    REQUIRE(lines.size() == 2);
    REQUIRE(lines[0].error == DTN_NMEA_OK);
    CHECK(std::string(lines[0].line.source) == "HE0001");
    CHECK(lines[0].line.has_destination);
    CHECK(std::string(lines[0].line.destination) == "DT0001");
    CHECK(lines[0].line.has_line_count);
    CHECK(lines[0].line.line_count == 12u);
    CHECK(lines[0].line.has_time);
    CHECK(lines[0].line.time == 1700000000);
    CHECK(std::string(lines[0].line.sentence, lines[0].line.sentence_length) == hdt);
    REQUIRE(lines[1].error == DTN_NMEA_OK);
    CHECK(std::string(lines[1].line.source) == "TI0002");
    CHECK_FALSE(lines[1].line.has_destination);
    CHECK_FALSE(lines[1].line.has_time);
    CHECK(lines[1].line.line_count == 999999999u);
    CHECK(std::string(lines[1].line.sentence, lines[1].line.sentence_length) == rot);
}

TEST_CASE("nmea 61162-450: what a listener must drop, each with its reason") {
    const std::string hdt = framed("$HEHDT,123.4,T");
    std::string bad_sum = tag_block("s:HE0001,n:1");
    bad_sum[bad_sum.size() - 2] = bad_sum[bad_sum.size() - 2] == '0' ? '1' : '0';
    const std::vector<std::pair<std::string, dtn_nmea_error_t>> table = {
        {bad_sum + hdt, DTN_NMEA_ERR_TAG_CHECKSUM},  // Signal K does not check it
        {tag_block("n:1,c:17") + hdt, DTN_NMEA_ERR_TAG_NO_SOURCE},
        {hdt, DTN_NMEA_ERR_TAG_NO_SOURCE},  // no TAG block at all
        {tag_block("s:HE01,n:1") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {tag_block("s:he0001") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {tag_block("s:HE0001,d:X") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {tag_block("s:HE0001,n:1234567890") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {tag_block("s:HE0001,n:-1") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {tag_block("s:HE0001,c:1234567890123456") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {tag_block("s:HE0001,,n:1") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {tag_block("s:HE0001,x1") + hdt, DTN_NMEA_ERR_TAG_SYNTAX},
        {"\\s:HE0001" + hdt, DTN_NMEA_ERR_TAG_SYNTAX},    // never closed
        {"\\s:HE0001\\" + hdt, DTN_NMEA_ERR_TAG_SYNTAX},  // no checksum
        {tag_block("s:HE0001,t:" + std::string(80, 'x')) + hdt, DTN_NMEA_ERR_TOO_LONG},
        {tag_block("s:HE0001") + "$HEHDT,123.4,T*2B\n", DTN_NMEA_ERR_NO_CRLF},
    };
    for (const auto& [line, expected] : table) {
        INFO(line);
        const auto lines = lines_of(kHeader + line);
        REQUIRE(lines.size() == 1);
        CHECK(lines[0].error == expected);
    }
    // the last line of a datagram without its LF, after a good one
    const auto lines = lines_of(kHeader + tag_block("s:HE0001") + hdt + tag_block("s:HE0001") + "$HEHDT,1,T*00\r");
    REQUIRE(lines.size() == 2);
    CHECK(lines[0].error == DTN_NMEA_OK);
    CHECK(lines[1].error == DTN_NMEA_ERR_NO_CRLF);
}

TEST_CASE("nmea 61162-450: the header") {
    const std::string hdt = tag_block("s:HE0001") + framed("$HEHDT,123.4,T");
    CHECK(dtn_nmea450_check_header(("UdPbC" + hdt).data(), 5 + hdt.size()) == DTN_NMEA_ERR_NO_HEADER);
    const std::string raudp = std::string("RaUdP\0", 6) + hdt;  // binary file transfer: not sentences
    CHECK(dtn_nmea450_check_header(raudp.data(), raudp.size()) == DTN_NMEA_ERR_NO_HEADER);
    CHECK(dtn_nmea450_check_header(kHeader.data(), 5) == DTN_NMEA_ERR_NO_HEADER);
    CHECK(dtn_nmea450_check_header(nullptr, 6) == DTN_NMEA_ERR_NO_HEADER);
    CHECK(lines_of(kHeader).empty());
}
