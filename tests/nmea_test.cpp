// The NMEA 0183 reader: the CLAS PPP-RTK logs of GEONET 0627 (tests/data/gnss/SOURCE-nmea-gsi.md), the
// rules on checksums, talkers, dates and fixes, and a parse_error at file:line:column for bad input.

#include <allan/error.hpp>
#include <allan/io/nmea.hpp>

#include "support/nmea_sentence.hpp"
#include "support/reference.hpp"
#include "support/ubx_frame.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

namespace {

using allan::test::nmea_sentence;

using allan::parse_error;
using allan::io::parse_nmea;
using allan::io::read_nmea;
using allan::io::seconds_since_gps_epoch;
using allan::io::SolutionFile;

// The inflated bytes of a bundled .gz file, read independently of the library.
std::string gunzip(const std::string& path) {
    gzFile f = gzopen(path.c_str(), "rb");
    EXPECT_NE(f, nullptr) << path;
    std::string text;
    char buffer[1 << 15];
    int got = 0;
    while (f != nullptr && (got = gzread(f, buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(got));
    if (f != nullptr) gzclose(f);
    return text;
}

std::map<int, int> quality_counts(const SolutionFile& f) {
    std::map<int, int> q;
    for (const auto& e : f.epochs) ++q[e.quality];
    return q;
}

// Expects a parse_error at `line`:`column` whose message contains `what`.
void expect_error(const std::string& text, std::int64_t line, std::int64_t column, const std::string& what) {
    try {
        parse_nmea(text, "t.nmea");
        ADD_FAILURE() << "no parse_error; expected " << what;
    } catch (const parse_error& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_EQ(e.column(), column) << e.what();
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).rfind("t.nmea:", 0), 0u) << e.what();
    }
}

const std::string kRmc = nmea_sentence("GPRMC,160002.00,A,3606.2180069,N,14005.1791604,E,0.00,0.00,270819,0.0,E,D");
const std::string kGga = nmea_sentence("GPGGA,160002.00,3606.2180069,N,14005.1791604,E,5,11,1.1,32.072,M,38.037,M,0.0,");

TEST(Nmea, ChecksumHelperMatchesTheRealFile) {
    // The first two lines of ref_L6.nmea, quoted from the file.
    EXPECT_EQ(kRmc, "$GPRMC,160002.00,A,3606.2180069,N,14005.1791604,E,0.00,0.00,270819,0.0,E,D*3B");
    EXPECT_EQ(kGga, "$GPGGA,160002.00,3606.2180069,N,14005.1791604,E,5,11,1.1,32.072,M,38.037,M,0.0,*73");
}

TEST(Nmea, ClasL6Session) {
    const SolutionFile f = read_nmea(allan::test::data_path("gnss/ref_L6.nmea.gz"));
    EXPECT_EQ(f.format, "nmea");
    EXPECT_EQ(f.source_format, allan::io::SolutionFormat::nmea);
    EXPECT_EQ(f.kind, allan::io::PositionKind::geodetic);
    EXPECT_EQ(f.time_system, allan::io::TimeSystem::utc);
    EXPECT_EQ(f.skipped, 0);
    EXPECT_FALSE(f.reference_geodetic.has_value());
    ASSERT_EQ(f.epochs.size(), 3580u);
    EXPECT_EQ(quality_counts(f), (std::map<int, int>{{4, 3575}, {5, 5}}));

    const auto& e = f.epochs.front();
    EXPECT_EQ(e.line, 2);
    // 160002.00 UTC on 2019-08-27 (RMC 270819); + 18 leap seconds = 16:00:20 GPST, the file's first epoch.
    EXPECT_EQ(e.time, seconds_since_gps_epoch(2019, 8, 27, 16, 0, 2.0));
    EXPECT_EQ(e.time + 18.0, seconds_since_gps_epoch(2019, 8, 27, 16, 0, 20.0));
    EXPECT_DOUBLE_EQ(e.a, 36.0 + 6.2180069 / 60.0);
    EXPECT_DOUBLE_EQ(e.b, 140.0 + 5.1791604 / 60.0);
    EXPECT_DOUBLE_EQ(e.c, 32.072 + 38.037);
    EXPECT_EQ(e.quality, 5);
    EXPECT_EQ(e.satellites, 11);
    // One epoch a second, no gap: 3580 s from 16:00:02 to 16:59:41 UTC.
    for (std::size_t i = 1; i < f.epochs.size(); ++i) ASSERT_EQ(f.epochs[i].time - f.epochs[i - 1].time, 1.0) << i;
    EXPECT_EQ(f.epochs.back().time, seconds_since_gps_epoch(2019, 8, 27, 16, 59, 41.0));
    EXPECT_EQ(f.epochs.back().line, 7160);
}

TEST(Nmea, ClasL6TwoChannelSession) {
    const SolutionFile f = read_nmea(allan::test::data_path("gnss/ref_L6_2CH.nmea.gz"));
    ASSERT_EQ(f.epochs.size(), 3600u);
    EXPECT_EQ(f.skipped, 0);
    EXPECT_EQ(quality_counts(f), (std::map<int, int>{{4, 3595}, {5, 5}}));
    // 2025/06/06 20:00:00 GPST = 19:59:42 UTC.
    EXPECT_EQ(f.epochs.front().time + 18.0, seconds_since_gps_epoch(2025, 6, 6, 20, 0, 0.0));
    EXPECT_EQ(f.epochs.back().time + 18.0, seconds_since_gps_epoch(2025, 6, 6, 20, 59, 59.0));
}

TEST(Nmea, CorruptedSentenceIsSkippedAndCounted) {
    std::string text = gunzip(allan::test::data_path("gnss/ref_L6.nmea.gz"));
    // Line 2, the first GGA: its altitude 32.072 becomes 32.073, and its checksum no longer matches.
    const std::size_t at = text.find("32.072,M");
    ASSERT_LT(at, text.find('\n', text.find('\n') + 1));
    text[at + 5] = '3';
    const SolutionFile f = parse_nmea(text, "edited.nmea");
    EXPECT_EQ(f.skipped, 1);
    ASSERT_EQ(f.epochs.size(), 3579u);
    EXPECT_EQ(f.epochs.front().line, 4);
    EXPECT_EQ(f.epochs.front().time, seconds_since_gps_epoch(2019, 8, 27, 16, 0, 3.0));

    // A checksum that is not two hex digits counts the same way.
    const SolutionFile g = parse_nmea(kRmc + "\n" + kGga.substr(0, kGga.size() - 1) + "\n" + kGga + "\n", "s");
    EXPECT_EQ(g.skipped, 1);
    EXPECT_EQ(g.epochs.size(), 1u);
    EXPECT_EQ(parse_nmea(kRmc + "\n" + kGga + "x\n" + kGga + "\n", "s").skipped, 1);
    EXPECT_EQ(parse_nmea(kRmc + "\n" + kGga.substr(0, kGga.size() - 2) + "3g\n" + kGga + "\n", "s").skipped, 1);
}

TEST(Nmea, OtherTalkersHemispheresCrlfAndIgnoredSentences) {
    const std::string text =
        nmea_sentence("GNRMC,235959.50,A,3345.1234,S,07030.5000,W,0.0,0.0,311224,,,A") + "\r\n" +
        nmea_sentence("GNGSA,A,3,01,02,03,,,,,,,,,,1.0,1.0,1.0") + "\r\n" +
        nmea_sentence("GLGSV,1,1,01,65,10,100,40") + "\r\n" + nmea_sentence("PUBX,00,235959.50") + "\r\n" +
        "!AIVDM,1,1,,A,13aEOK?P00PD2wVMdLDRhgvL289?,0*26\r\n" +
        nmea_sentence("GNGGA,235959.50,3345.1234,S,07030.5000,W,1,08,0.9,-12.5,M,-3.25,M,,") + "\r\n" +
        nmea_sentence("GAGGA,000000.50,3345.1235,S,07030.5001,W,2,07,0.9,-12.4,M,-3.25,M,,") + "\r\n" +
        nmea_sentence("BDGGA,000001.50,0000.0000,N,00000.0000,E,4,5,0.9,0.0,M,0.0,M,,") + "\r\n" +
        nmea_sentence("GBGGA,000002.50,9000.0000,N,18000.0000,W,6,,0.9,1,M,2,M,,") + "\r\n";
    const SolutionFile f = parse_nmea(text, "s");
    EXPECT_EQ(f.skipped, 0);
    ASSERT_EQ(f.epochs.size(), 4u);
    EXPECT_EQ(f.epochs[0].line, 6);
    EXPECT_EQ(f.epochs[0].time, seconds_since_gps_epoch(2024, 12, 31, 23, 59, 59.5));
    EXPECT_DOUBLE_EQ(f.epochs[0].a, -(33.0 + 45.1234 / 60.0));
    EXPECT_DOUBLE_EQ(f.epochs[0].b, -(70.0 + 30.5 / 60.0));
    EXPECT_DOUBLE_EQ(f.epochs[0].c, -12.5 - 3.25);
    EXPECT_EQ(f.epochs[0].satellites, 8);
    // Past midnight, the latest RMC is still 2024-12-31: the date moves to 2025-01-01.
    EXPECT_EQ(f.epochs[1].time, seconds_since_gps_epoch(2025, 1, 1, 0, 0, 0.5));
    EXPECT_EQ(f.epochs[1].quality, 2);
    EXPECT_EQ(f.epochs[2].a, 0.0);
    EXPECT_EQ(f.epochs[2].satellites, 5);
    EXPECT_EQ(f.epochs[3].a, 90.0);
    EXPECT_EQ(f.epochs[3].b, -180.0);
    EXPECT_EQ(f.epochs[3].satellites, 0);  // empty field
    EXPECT_EQ(f.epochs[3].quality, 6);
}

TEST(Nmea, DatesBeforeTheFirstRmcAndAcrossMidnight) {
    // GGA first, then RMC (another common order), crossing midnight 1999-12-31 → 2000-01-01 (yy 99 → 1999).
    const std::string text = nmea_sentence("GPGGA,235959,1000.0,N,01000.0,E,1,4,1,0,M,0,M,,") + "\n" +
                             nmea_sentence("GPRMC,235959,A,1000.0,N,01000.0,E,0,0,311299,,") + "\n" +
                             nmea_sentence("GPGGA,000000,1000.0,N,01000.0,E,1,4,1,0,M,0,M,,") + "\n" +
                             nmea_sentence("GPRMC,000000,A,1000.0,N,01000.0,E,0,0,010100,,") + "\n" +
                             nmea_sentence("GPGGA,000001,1000.0,N,01000.0,E,1,4,1,0,M,0,M,,") + "\n";
    const SolutionFile f = parse_nmea(text, "s");
    ASSERT_EQ(f.epochs.size(), 3u);
    EXPECT_EQ(f.epochs[0].time, seconds_since_gps_epoch(1999, 12, 31, 23, 59, 59));
    EXPECT_EQ(f.epochs[1].time, seconds_since_gps_epoch(2000, 1, 1, 0, 0, 0));
    EXPECT_EQ(f.epochs[2].time, seconds_since_gps_epoch(2000, 1, 1, 0, 0, 1));

    // GGAs before the first RMC, with the first RMC after midnight: the earlier one is the day before.
    const std::string late = nmea_sentence("GPGGA,235958,1000.0,N,01000.0,E,1,4,1,0,M,0,M,,") + "\n" +
                             nmea_sentence("GPGGA,000003,1000.0,N,01000.0,E,1,4,1,0,M,0,M,,") + "\n" +
                             nmea_sentence("GPRMC,000003,A,1000.0,N,01000.0,E,0,0,290224,,") + "\n";
    const SolutionFile g = parse_nmea(late, "s");
    ASSERT_EQ(g.epochs.size(), 2u);
    EXPECT_EQ(g.epochs[0].time, seconds_since_gps_epoch(2024, 2, 28, 23, 59, 58));
    EXPECT_EQ(g.epochs[1].time, seconds_since_gps_epoch(2024, 2, 29, 0, 0, 3));

    // A void RMC without a date gives none; the valid one that follows does.
    const std::string voided = nmea_sentence("GPRMC,,V,,,,,,,,,") + "\n" +
                               nmea_sentence("GPGGA,120000,1000.0,N,01000.0,E,1,4,1,0,M,0,M,,") + "\n" +
                               nmea_sentence("GPRMC,120000,V,,,,,,,060625,,") + "\n";
    EXPECT_EQ(parse_nmea(voided, "s").epochs.at(0).time, seconds_since_gps_epoch(2025, 6, 6, 12, 0, 0));
}

TEST(Nmea, NoChecksumIsReadAndInvalidFixIsSkippedAndCounted) {
    const std::string text = kRmc + "\n" +
                             "$GPGGA,160003.00,3606.2180069,N,14005.1791604,E,4,11,1.1,32.0,M,38.0,M,0.0,\n" +
                             nmea_sentence("GPGGA,160004.00,,,,,0,00,99.9,,,,,,") + "\n" + kGga + "\n";
    const SolutionFile f = parse_nmea(text, "s");
    EXPECT_EQ(f.skipped, 1);
    ASSERT_EQ(f.epochs.size(), 2u);
    EXPECT_EQ(f.epochs[0].line, 2);
    EXPECT_DOUBLE_EQ(f.epochs[0].c, 70.0);
    EXPECT_EQ(f.epochs[1].line, 4);
}

TEST(Nmea, ErrorsNameLineAndColumn) {
    const std::string r = kRmc + "\n";
    // Garbled numbers, each at its field's column.
    expect_error(r + nmea_sentence("GPGGA,160002.00,36x6.2180069,N,14005.1791604,E,5,11,1.1,32.072,M,38.037,M,0.0,"), 2, 18,
                 "bad latitude");
    expect_error(r + nmea_sentence("GPGGA,160002.00,3606.2180069,N,14005.1791604,E,5,11,1.1,32.0.72,M,38.037,M,0.0,"), 2,
                 58, "bad GGA altitude: '32.0.72'");
    expect_error(r + nmea_sentence("GPGGA,160002.00,3606.2180069,N,14005.1791604,X,5,11,1.1,32.072,M,38.037,M,0.0,"), 2, 47,
                 "bad hemisphere 'X'");
    expect_error(r + nmea_sentence("GPGGA,160002.00,3606.2180069,N,14005.1791604,E,5,11,1.1,32.072,F,38.037,M,0.0,"), 2, 65,
                 "bad unit 'F'");
    expect_error(r + nmea_sentence("GPGGA,166002.00,3606.2180069,N,14005.1791604,E,5,11,1.1,32.072,M,38.037,M,0.0,"), 2, 8,
                 "UTC time out of range");
    expect_error(r + nmea_sentence("GPGGA,1600,3606.2180069,N,14005.1791604,E,5,11,1.1,32.072,M,38.037,M,0.0,"), 2, 8,
                 "bad UTC time");
    expect_error(r + nmea_sentence("GPGGA,160002.00,3606.2180069,N,14005.1791604,E,Q,11,1.1,32.072,M,38.037,M,0.0,"), 2, 49,
                 "bad GGA quality");
    expect_error(r + nmea_sentence("GPGGA,160002.00,9106.2180069,N,14005.1791604,E,5,11,1.1,32.072,M,38.037,M,0.0,"), 2, 18,
                 "latitude (ddmm.mmmm) out of range");
    expect_error(nmea_sentence("GPRMC,160002.00,A,3606.2180069,N,14005.1791604,E,0.00,0.00,310219,0.0,E,D") + "\n" + kGga, 1,
                 61, "RMC date out of range");
    expect_error(nmea_sentence("GPRMC,160002.00,A,3606.2180069,N,14005.1791604,E,0.00,0.00,27081,0.0,E,D") + "\n" + kGga, 1,
                 61, "bad RMC date");
    expect_error(nmea_sentence("GPRMC,160002.00,X,3606.2180069,N,14005.1791604,E,0.00,0.00,270819,0.0,E,D") + "\n" + kGga, 1,
                 18, "bad RMC status");
    // Truncated sentences: the column is the end of the data.
    expect_error(r + nmea_sentence("GPGGA,160002.00,3606.2180069,N,14005.1791604,E,5,11,1.1,32.072,M"), 2, 66,
                 "GPGGA has 10 field(s), at least 12 expected");
    expect_error(r + "$GNGGA,160002.00,3606.2180069,N\n", 2, 32, "GNGGA has 3 field(s)");
    expect_error("$GPRMC,160002.00,A,3606.2180069,N,14005.1791604,E\n" + kGga, 1, 50, "GPRMC has 6 field(s)");
    // No GGA, no date. (Other text and binary bytes are no longer errors: see PassesOverAndCountsWhatIsNotNmea.)
    expect_error(r, 0, 0, "no GGA sentence");
    expect_error("", 0, 0, "no GGA sentence");
    expect_error(r + nmea_sentence("GPGGA,160004.00,,,,,0,00,99.9,,,,,,"), 0, 0, "no GGA sentence with a fix");
    expect_error("\n" + kGga + "\n" + kGga + "\n", 2, 0, "no RMC sentence");
    expect_error(r + "hello\n" + std::string("\x1f\x8b\0\0", 4), 0, 0,
                 "no GGA sentence, nor GNS (skipped: 1 line of other text, 1 run of binary data)");
    expect_error(r + nmea_sentence("GPGNS,160002.00,3606.2180069,N,14005.1791604,E,AX,11,1.1,32.072,38.037,,"), 2, 49,
                 "bad GNS mode 'AX'");
    expect_error(r + nmea_sentence("GPZDA,160002.00,31,02,2024,00,00"), 2, 18, "ZDA date out of range: '31,02,2024'");
}

// f.skip_counts as a map, for comparison.
std::map<std::string, std::int64_t> counts(const SolutionFile& f) {
    std::map<std::string, std::int64_t> m;
    for (const auto& s : f.skip_counts) m[s.reason] = s.count;
    return m;
}

// A GGA at hh:mm:ss UTC, latitude 36°06.218' + k·0.0001', with the given quality, altitude and separation.
std::string gga(const std::string& talker, const std::string& time, int k, int quality = 4, const std::string& sep = "38.037",
                const std::string& sep_unit = "M") {
    char lat[32];
    std::snprintf(lat, sizeof lat, "3606.%04d", 2180 + k);
    return nmea_sentence(talker + "GGA," + time + "," + lat + ",N,14005.1791604,E," + std::to_string(quality) +
                    ",11,1.1,32.072,M," + sep + "," + sep_unit + ",0.0,");
}

TEST(Nmea, PassesOverAndCountsWhatIsNotNmea) {
    // A u-blox style log: a comment, binary bytes before a sentence on the same line, two UBX frames (one
    // whose payload holds a newline and text that looks like a sentence), other text, a sentence cut off by
    // binary bytes, a bad checksum.
    const std::string payload = std::string("ab\n$GPGGA,fake*00\n");
    const std::string text = "# gpsd test log\n" + kRmc + "\r\n" + std::string("\x01\x02\0junk\xff", 8) + gga("GP", "160002.00", 0) +
                             "\r\n" + allan::test::ubx_frame(0x01, 0x07, payload) + allan::test::ubx_frame(0x0A, 0x04, "") +
                             "\n" + "receiver restarted\n" + "$GPGGA,160003.00,3606" + std::string("\0\x01", 2) +
                             gga("GN", "160004.00", 4) + "\n" + gga("GP", "160005.00", 5).substr(0, 10) + "9" +
                             gga("GP", "160005.00", 5).substr(11) + "\n";
    const SolutionFile f = parse_nmea(text, "ublox.nmea");
    ASSERT_EQ(f.epochs.size(), 2u);
    EXPECT_EQ(f.epochs[0].line, 3);
    EXPECT_DOUBLE_EQ(f.epochs[0].a, 36.0 + 6.218 / 60.0);
    EXPECT_EQ(f.epochs[0].time, seconds_since_gps_epoch(2019, 8, 27, 16, 0, 2.0));
    // Lines are counted by '\n' bytes, also those inside the frames (payload, and maybe a checksum byte).
    const std::size_t at = text.find("$GNGGA");
    EXPECT_EQ(f.epochs[1].line, 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    EXPECT_DOUBLE_EQ(f.epochs[1].a, 36.0 + 6.2184 / 60.0);
    EXPECT_EQ(f.epochs[1].time, seconds_since_gps_epoch(2019, 8, 27, 16, 0, 4.0));
    EXPECT_EQ(counts(f), (std::map<std::string, std::int64_t>{{"comment lines", 1},
                                                             {"runs of binary data", 2},
                                                             {"UBX frames", 2},
                                                             {"lines of other text", 1},
                                                             {"truncated sentences", 1},
                                                             {"bad checksums", 1}}));
    EXPECT_EQ(f.skipped, 2);  // the truncated sentence and the bad checksum could have been positions
    EXPECT_EQ(allan::io::skipped_summary(f).substr(0, 38), "1 comment line, 2 runs of binary data,");
    EXPECT_TRUE(f.notes.empty());
}

TEST(Nmea, ZdaDatesGnsTalkersAndRepeatedEpochs) {
    // Dated by ZDA only (before and across midnight); GNS mode indicators → GGA quality; every talker;
    // a GNS with the time of the GGA before it is the same epoch.
    const std::string text = gga("QZ", "235958.00", 0, 1) + "\n" + nmea_sentence("GPZDA,235958.00,31,12,2023,00,00") + "\n" +
                             nmea_sentence("GNGNS,235959.00,3606.2181,N,14005.1791604,E,RNN,12,0.8,32.072,38.037,1.0,0001") +
                             "\n" + nmea_sentence("GAGNS,235959.00,3606.2189,N,14005.1791604,E,AF,12,0.8,32.0,38.0,,") + "\n" +
                             nmea_sentence("GBGNS,000000.00,3606.2182,N,14005.1791604,E,NNF,12,0.8,32.072,38.037,,") + "\n" +
                             nmea_sentence("BDGNS,000001.00,3606.2183,N,14005.1791604,E,NA,12,0.8,32.072,38.037,,") + "\n" +
                             nmea_sentence("GLGNS,000002.00,3606.2184,N,14005.1791604,E,NN,12,0.8,32.072,38.037,,") + "\n" +
                             gga("GA", "000003.00", 5, 2) + "\n" + nmea_sentence("GPZDA,,,,,,") + "\n";
    const SolutionFile f = parse_nmea(text, "zda.nmea");
    ASSERT_EQ(f.epochs.size(), 5u);
    EXPECT_EQ(f.epochs[0].time, seconds_since_gps_epoch(2023, 12, 31, 23, 59, 58));  // before the first ZDA
    EXPECT_EQ(f.epochs[1].time, seconds_since_gps_epoch(2023, 12, 31, 23, 59, 59));
    EXPECT_EQ(f.epochs[2].time, seconds_since_gps_epoch(2024, 1, 1, 0, 0, 0));  // across midnight
    EXPECT_EQ(f.epochs[4].time, seconds_since_gps_epoch(2024, 1, 1, 0, 0, 3));
    EXPECT_EQ(f.epochs[0].quality, 1);
    EXPECT_EQ(f.epochs[1].quality, 4);  // R: RTK fixed
    EXPECT_EQ(f.epochs[2].quality, 5);  // F: float
    EXPECT_EQ(f.epochs[3].quality, 1);  // A: autonomous
    EXPECT_EQ(f.epochs[4].quality, 2);
    EXPECT_DOUBLE_EQ(f.epochs[1].a, 36.0 + 6.2181 / 60.0);
    EXPECT_DOUBLE_EQ(f.epochs[1].c, 32.072 + 38.037);
    EXPECT_EQ(f.epochs[1].satellites, 12);
    EXPECT_DOUBLE_EQ(f.epochs[3].a, 36.0 + 6.2183 / 60.0);
    EXPECT_EQ(f.epochs[3].line, 6);
    EXPECT_EQ(counts(f), (std::map<std::string, std::int64_t>{{"repeated epochs", 1}, {"sentences without a fix", 1}}));
    EXPECT_EQ(f.skipped, 2);
}

TEST(Nmea, EmptySeparationMeansTheAltitudeIsTheHeightSaidOnce) {
    const std::string text = kRmc + "\n" + gga("GN", "160002.00", 0, 4, "", "") + "\n" + gga("GN", "160003.00", 0, 4, "", "M") + "\n" +
                             nmea_sentence("GNGNS,160004.00,3606.2180,N,14005.1791604,E,R,12,0.8,69.5,,,") + "\n";
    const SolutionFile f = parse_nmea(text, "s");
    ASSERT_EQ(f.epochs.size(), 3u);
    EXPECT_DOUBLE_EQ(f.epochs[0].c, 32.072);
    EXPECT_DOUBLE_EQ(f.epochs[1].c, 32.072);
    EXPECT_DOUBLE_EQ(f.epochs[2].c, 69.5);
    ASSERT_EQ(f.notes.size(), 1u);
    EXPECT_NE(f.notes[0].find("geoid separation"), std::string::npos) << f.notes[0];
    EXPECT_TRUE(parse_nmea(kRmc + "\n" + kGga + "\n", "s").notes.empty());
}

TEST(Nmea, DateOption) {
    // No RMC or ZDA: the option dates the first epoch, and the others follow it across midnight; with RMCs
    // present the option wins (a receiver's dates can be wrong after a week rollover).
    const std::string text = gga("GP", "235959.00", 0) + "\n" + gga("GP", "000000.00", 1) + "\n" + gga("GP", "120000.00", 2) +
                             "\n" + gga("GP", "235959.00", 3) + "\n" + gga("GP", "000001.00", 4) + "\n";
    const SolutionFile f = parse_nmea(text, "s", allan::io::NmeaOptions{"2024-02-28"});
    ASSERT_EQ(f.epochs.size(), 5u);
    EXPECT_EQ(f.epochs[0].time, seconds_since_gps_epoch(2024, 2, 28, 23, 59, 59));
    EXPECT_EQ(f.epochs[1].time, seconds_since_gps_epoch(2024, 2, 29, 0, 0, 0));
    EXPECT_EQ(f.epochs[3].time, seconds_since_gps_epoch(2024, 2, 29, 23, 59, 59));
    EXPECT_EQ(f.epochs[4].time, seconds_since_gps_epoch(2024, 3, 1, 0, 0, 1));
    EXPECT_EQ(parse_nmea(kRmc + "\n" + kGga + "\n", "s", {"2000-01-02"}).epochs.at(0).time,
              seconds_since_gps_epoch(2000, 1, 2, 16, 0, 2.0));
    expect_error(text, 1, 0, "give the UTC date");
    for (const char* bad : {"2024-2-28", "2024-02-30", "28.02.2024", "1979-12-31"})
        EXPECT_THROW(parse_nmea(text, "s", {bad}), allan::invalid_argument) << bad;
}

TEST(Nmea, MissingFile) {
    EXPECT_THROW(read_nmea(allan::test::data_path("gnss/no_such.nmea")), parse_error);
}

}  // namespace
