// NMEA 0183 framing, checksum and fields (firmware/src/nmea/sentence.c, field.c).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "detune/nmea_sentence.h"
#include "nmea_test_util.hpp"

using nmeatest::field;
using nmeatest::framed;
using nmeatest::parse;

TEST_CASE("nmea sentence: a standard sentence is split into talker, formatter and fields") {
    const std::string line = framed("$HEHDT,123.4,T");
    REQUIRE(line == "$HEHDT,123.4,T*2B\r\n");  // the checksum of a published HDT example
    dtn_nmea_sentence_t s;
    REQUIRE(parse(line, s) == DTN_NMEA_OK);
    CHECK(s.start == '$');
    CHECK_FALSE(s.proprietary);
    CHECK(std::string(s.talker, 2) == "HE");
    CHECK(std::string(s.formatter) == "HDT");
    CHECK(s.field_count == 2);
    CHECK(field(s, 0) == "123.4");
    CHECK(field(s, 1) == "T");
    CHECK(s.field[0].text == line.data() + 7);  // a view into the caller's buffer, no copy
    CHECK(dtn_nmea_is(&s, "HDT"));
    CHECK_FALSE(dtn_nmea_is(&s, "THS"));
}

TEST_CASE("nmea sentence: proprietary sentences, empty fields and the most fields 82 characters hold") {
    dtn_nmea_sentence_t s;
    const std::string psxn = framed("$PSXN,23,1.0,-2.0,90.0,0.1");  // the view points into it: kept alive
    REQUIRE(parse(psxn, s) == DTN_NMEA_OK);
    CHECK(s.proprietary);
    CHECK(std::string(s.formatter) == "SXN");
    CHECK(s.field_count == 5);
    CHECK(field(s, 0) == "23");

    const std::string vtg = framed("$GPVTG,,T,,M,,N,,K,N");
    REQUIRE(parse(vtg, s) == DTN_NMEA_OK);
    CHECK(s.field_count == 9);
    for (int i : {0, 2, 4, 6}) {
        CHECK(s.field[i].length == 0);  // not available, not "0"
    }
    CHECK_FALSE(dtn_nmea_field_present(&s, 0));
    CHECK(dtn_nmea_field_present(&s, 1));
    CHECK_FALSE(dtn_nmea_field_present(&s, 9));

    const std::string commas = framed("$PSXN" + std::string(72, ','));
    REQUIRE(commas.size() == 82);
    REQUIRE(parse(commas, s) == DTN_NMEA_OK);
    CHECK(s.field_count == 72);
    CHECK(parse(framed("$PSXN" + std::string(73, ',')), s) == DTN_NMEA_ERR_TOO_LONG);
}

TEST_CASE("nmea sentence: every framing failure has its reason (including those of other parsers)") {
    const std::string good = framed("$HEHDT,123.4,T");
    std::string control = good, high = good, tilde = good;
    control[8] = '\x01';
    high[8] = '\xC3';
    tilde[8] = '~';
    const std::vector<std::pair<std::string, dtn_nmea_error_t>> table = {
        {"", DTN_NMEA_ERR_NO_START},
        {"HEHDT,123.4,T*2B\r\n", DTN_NMEA_ERR_NO_START},
        {"$HEHDT,123.4,T*2B", DTN_NMEA_ERR_NO_CRLF},
        {"$HEHDT,123.4,T*2B\n", DTN_NMEA_ERR_NO_CRLF},
        {"$HEHDT,123.4,T*2B\r", DTN_NMEA_ERR_NO_CRLF},
        {"$HEHDT,123.4,T\r\n", DTN_NMEA_ERR_NO_CHECKSUM},  // OpenCPN accepts these
        {"$HEHDT,123.4,T*2b\r\n", DTN_NMEA_ERR_CHECKSUM_SYNTAX},
        {"$HEHDT,123.4,T*2\r\n", DTN_NMEA_ERR_CHECKSUM_SYNTAX},
        {"$HEHDT,123.4,T*2B0\r\n", DTN_NMEA_ERR_CHECKSUM_SYNTAX},
        {"$HEHDT,123.4,T*2C\r\n", DTN_NMEA_ERR_CHECKSUM},
        {"$HEHDT,123.5,T*2B\r\n", DTN_NMEA_ERR_CHECKSUM},
        // two sentences run together (OpenCPN #4703): refused whole
        {"$HEHDT,123.4,T$HEHDT,123.4,T*2B\r\n", DTN_NMEA_ERR_BAD_CHARACTER},
        {"$HEHDT,12\r\n3.4,T*2B\r\n", DTN_NMEA_ERR_BAD_CHARACTER},
        {control, DTN_NMEA_ERR_BAD_CHARACTER},
        {high, DTN_NMEA_ERR_BAD_CHARACTER},
        {tilde, DTN_NMEA_ERR_BAD_CHARACTER},
        {framed("$HEHDT,1\\3,T"), DTN_NMEA_ERR_BAD_CHARACTER},
        {framed("$HEhdt,123.4,T"), DTN_NMEA_ERR_ADDRESS},
        {framed("$HEHD,123.4,T"), DTN_NMEA_ERR_ADDRESS},
        {framed("$HEHDTT,123.4,T"), DTN_NMEA_ERR_ADDRESS},
        {framed("$HE1DT,123.4,T"), DTN_NMEA_ERR_ADDRESS},
        {framed("$H-HDT,123.4,T"), DTN_NMEA_ERR_ADDRESS},
        {framed("$PSX,1"), DTN_NMEA_ERR_ADDRESS},
        {framed("$,123.4,T"), DTN_NMEA_ERR_ADDRESS},
        // 83 characters: minmea's 80-character buffer refuses legal 82; gpsd takes 130
        {framed("$GPGGA," + std::string(71, '1')), DTN_NMEA_ERR_TOO_LONG},
    };
    for (const auto& [line, expected] : table) {
        INFO(line);
        dtn_nmea_sentence_t s;
        CHECK(parse(line, s) == expected);
    }
    CHECK(framed("$GPGGA," + std::string(71, '1')).size() == 83);
    dtn_nmea_sentence_t s;
    CHECK(parse(framed("$GPGGA," + std::string(70, '1')), s) == DTN_NMEA_OK);  // 82: legal
    CHECK(dtn_nmea_parse(nullptr, 10, &s) == DTN_NMEA_ERR_NO_START);
}

namespace {
dtn_nmea_error_t decimal_of(const std::string& text, dtn_nmea_decimal_t& d) {
    dtn_nmea_field_t f{text.data(), static_cast<uint8_t>(text.size())};
    return dtn_nmea_field_decimal(f, &d);
}
}  // namespace

TEST_CASE("nmea fields: decimal numbers, exactly as written") {
    struct Row {
        std::string text;
        dtn_nmea_error_t error;
        double value;
    };
    const std::vector<Row> table = {
        {"123.4", DTN_NMEA_OK, 123.4},
        {"-0.5", DTN_NMEA_OK, -0.5},
        {"+7", DTN_NMEA_OK, 7.0},
        {"007", DTN_NMEA_OK, 7.0},
        {"1.", DTN_NMEA_OK, 1.0},
        {".5", DTN_NMEA_OK, 0.5},
        {"-0", DTN_NMEA_OK, -0.0},
        {"999999999999999999", DTN_NMEA_OK, 999999999999999999.0},
        {"", DTN_NMEA_ERR_FIELD_EMPTY, 0},
        {"-", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {".", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {"1e5", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {"1.2.3", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {" 1", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {"1 ", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {"0x10", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {"--1", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {"nan", DTN_NMEA_ERR_FIELD_SYNTAX, 0},
        {"1000000000000000000", DTN_NMEA_ERR_FIELD_RANGE, 0},  // 10^18: the integer part does not fit
    };
    for (const auto& row : table) {
        INFO(row.text);
        dtn_nmea_decimal_t d;
        REQUIRE(decimal_of(row.text, d) == row.error);
        if (row.error == DTN_NMEA_OK) {
            CHECK(dtn_nmea_decimal_value(&d) == row.value);  // correctly rounded: digits / 10^scale, both exact
        }
    }
}

TEST_CASE("nmea fields: a 200-digit field neither overflows nor loses what a double holds (minmea #56)") {
    dtn_nmea_decimal_t d;
    // 0.1234567890... (200 fraction digits): 18 significant digits kept
    std::string fraction = "0.";
    for (int i = 0; i < 20; ++i) {
        fraction += "1234567890";
    }
    REQUIRE(decimal_of(fraction.substr(0, 202), d) == DTN_NMEA_OK);
    CHECK(d.digits == 123456789012345678);
    CHECK(d.scale == 18);
    CHECK(dtn_nmea_decimal_value(&d) == 0.12345678901234568);  // the double nearest 0.1234567890123456789...
    // 200 leading zeros of the integer part, then 42.5
    REQUIRE(decimal_of(std::string(200, '0') + "42.5", d) == DTN_NMEA_OK);
    CHECK(dtn_nmea_decimal_value(&d) == 42.5);
    // 200 fraction zeros then a 7: below 1e-18, reads as 0 (not a wrapped scale)
    REQUIRE(decimal_of("3." + std::string(200, '0') + "7", d) == DTN_NMEA_OK);
    CHECK(dtn_nmea_decimal_value(&d) == 3.0);
    // 200 digits of integer part: refused, with its reason
    CHECK(decimal_of(std::string(200, '9'), d) == DTN_NMEA_ERR_FIELD_RANGE);
    // a bad character after 200 good digits is still found
    CHECK(decimal_of("1." + std::string(200, '5') + "x", d) == DTN_NMEA_ERR_FIELD_SYNTAX);
}

TEST_CASE("nmea fields: unsigned integers and single letters") {
    dtn_nmea_sentence_t s;
    const std::string line = framed("$PDTN,123,1000,4294967295,4294967296,-1,,AB,A");
    REQUIRE(parse(line, s) == DTN_NMEA_OK);
    uint32_t v = 0;
    CHECK(dtn_nmea_field_uint(&s, 0, 999u, &v) == DTN_NMEA_OK);
    CHECK(v == 123u);
    CHECK(dtn_nmea_field_uint(&s, 1, 999u, &v) == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(dtn_nmea_field_uint(&s, 2, UINT32_MAX, &v) == DTN_NMEA_OK);
    CHECK(v == UINT32_MAX);
    CHECK(dtn_nmea_field_uint(&s, 3, UINT32_MAX, &v) == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(dtn_nmea_field_uint(&s, 0, 0u, &v) == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(dtn_nmea_field_uint(&s, 4, 999u, &v) == DTN_NMEA_ERR_FIELD_SYNTAX);
    CHECK(dtn_nmea_field_uint(&s, 5, 999u, &v) == DTN_NMEA_ERR_FIELD_EMPTY);
    CHECK(dtn_nmea_field_uint(&s, 8, 999u, &v) == DTN_NMEA_ERR_FIELD_COUNT);
    char c = 0;
    CHECK(dtn_nmea_field_char(&s, 6, &c) == DTN_NMEA_ERR_FIELD_SYNTAX);
    CHECK(dtn_nmea_field_char(&s, 7, &c) == DTN_NMEA_OK);
    CHECK(c == 'A');
    CHECK(dtn_nmea_field_char(&s, 5, &c) == DTN_NMEA_ERR_FIELD_EMPTY);
    dtn_real_t r = 0;
    CHECK(dtn_nmea_field_real(&s, -1, &r) == DTN_NMEA_ERR_FIELD_COUNT);
    CHECK(std::string(dtn_nmea_error_name(DTN_NMEA_ERR_CHECKSUM)) == "checksum");
    CHECK(std::string(dtn_nmea_error_name(DTN_NMEA_ERR_UNKNOWN_SENTENCE)) == "unknown_sentence");  // the longest
    CHECK(std::string(dtn_nmea_error_name(DTN_NMEA_ERR_BUFFER)) == "buffer");
    CHECK(std::string(dtn_nmea_error_name(static_cast<dtn_nmea_error_t>(99))) == "unknown");
    for (int e = 0; e < DTN_NMEA_ERROR_COUNT; ++e) {  // every code has its own name
        INFO(e);
        CHECK(std::string(dtn_nmea_error_name(static_cast<dtn_nmea_error_t>(e))) != "unknown");
    }
}
