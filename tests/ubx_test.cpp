// The u-blox UBX reader: frames built here (tests/support/ubx_frame.hpp, checksum checked against frames
// whose CK bytes are worked out by hand), positions and GPST times against what was encoded, the quality
// mapping, checksums, truncation, the NMEA a u-blox log interleaves, and the errors.

#include <allan/error.hpp>
#include <allan/io/ubx.hpp>

#include "support/nmea_sentence.hpp"
#include "support/ubx_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

namespace {

using allan::test::nmea_sentence;

using allan::parse_error;
using allan::io::parse_ubx;
using allan::io::seconds_since_gps_epoch;
using allan::io::SolutionFile;
using allan::test::ubx_frame;
using allan::test::UbxPayload;

constexpr double kWeek = 604800.0;

std::string timegps(std::uint32_t itow, int week) {
    return ubx_frame(0x01, 0x20, UbxPayload(16).u4(0, itow).i2(8, week).u1(11, 0x07).bytes());
}

// NAV-PVT: fix type, flags (bit 0 gnssFixOK, bit 1 diffSoln, bits 6-7 carrSoln), lat/lon [1e-7 deg], height [mm].
UbxPayload pvt_payload(std::uint32_t itow, unsigned fix_type, unsigned flags, std::int32_t lat, std::int32_t lon, std::int32_t h) {
    UbxPayload p(92);
    p.u4(0, itow).u1(20, fix_type).u1(21, flags).u1(23, 17).i4(24, lon).i4(28, lat).i4(32, h).i4(36, h - 40000);
    return p;
}
std::string pvt(std::uint32_t itow, unsigned fix_type, unsigned flags, std::int32_t lat = 361036337, std::int32_t lon = 1400863187,
                std::int32_t h = 69750) {
    return ubx_frame(0x01, 0x07, pvt_payload(itow, fix_type, flags, lat, lon, h).bytes());
}

std::string hpposllh(std::uint32_t itow, std::int32_t lat, int lat_hp, std::int32_t lon, int lon_hp, std::int32_t h, int h_hp) {
    return ubx_frame(0x01, 0x14,
                     UbxPayload(36).u4(4, itow).i4(8, lon).i4(12, lat).i4(16, h).i4(20, h - 40000).i1(24, lon_hp).i1(25, lat_hp).i1(26, h_hp).bytes());
}

std::string hpposecef(std::uint32_t itow, std::int32_t x, std::int32_t y, std::int32_t z, int x_hp, int y_hp, int z_hp) {
    return ubx_frame(0x01, 0x13, UbxPayload(28).u4(4, itow).i4(8, x).i4(12, y).i4(16, z).i1(20, x_hp).i1(21, y_hp).i1(22, z_hp).bytes());
}

std::string sol(std::uint32_t itow, int week, unsigned fix, unsigned flags, std::int32_t x, std::int32_t y, std::int32_t z) {
    return ubx_frame(0x01, 0x06, UbxPayload(52).u4(0, itow).i2(8, week).u1(10, fix).u1(11, flags).i4(12, x).i4(16, y).i4(20, z).u1(47, 9).bytes());
}

std::string posllh(std::uint32_t itow, std::int32_t lat, std::int32_t lon, std::int32_t h) {
    return ubx_frame(0x01, 0x02, UbxPayload(28).u4(0, itow).i4(4, lon).i4(8, lat).i4(12, h).bytes());
}

std::map<std::string, std::int64_t> counts(const SolutionFile& f) {
    std::map<std::string, std::int64_t> m;
    for (const auto& s : f.skip_counts) m[s.reason] = s.count;
    return m;
}

void expect_error(const std::string& bytes, const std::string& what) {
    try {
        parse_ubx(bytes, "t.ubx");
        ADD_FAILURE() << "no parse_error; expected " << what;
    } catch (const parse_error& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).rfind("t.ubx", 0), 0u) << e.what();
    }
}

TEST(Ubx, ChecksumOfFramesWorkedOutByHand) {
    // UBX-MON-VER poll, class 0x0A id 0x04, no payload: CK_A = 0x0A+0x04+0+0 = 0x0E;
    // CK_B = 0x0A + 0x0E + 0x0E + 0x0E = 0x34 (the bytes u-blox's manuals show: B5 62 0A 04 00 00 0E 34).
    EXPECT_EQ(ubx_frame(0x0A, 0x04, ""), std::string("\xB5\x62\x0A\x04\x00\x00\x0E\x34", 8));
    // UBX-NAV-PVT poll: CK_A = 0x01+0x07 = 0x08, CK_B = 0x01 + 0x08 + 0x08 + 0x08 = 0x19.
    EXPECT_EQ(ubx_frame(0x01, 0x07, ""), std::string("\xB5\x62\x01\x07\x00\x00\x08\x19", 8));
    EXPECT_TRUE(allan::io::has_ubx_frame(std::string("\xB5\x62\x0A\x04\x00\x00\x0E\x34", 8)));
    EXPECT_FALSE(allan::io::has_ubx_frame(std::string("\xB5\x62\x0A\x04\x00\x00\x0E\x35", 8)));
    EXPECT_FALSE(allan::io::has_ubx_positions(std::string("\xB5\x62\x0A\x04\x00\x00\x0E\x34", 8)));
    EXPECT_TRUE(allan::io::has_ubx_positions(pvt(1000, 3, 0x01)));
}

TEST(Ubx, HighPrecisionPositionsWeeksAndQuality) {
    // Epochs of NAV-TIMEGPS + NAV-PVT + NAV-HPPOSLLH: the HP position is used, time = week·604800 + iTOW.
    const int week = 2300;
    std::string bytes;
    const unsigned flags[] = {0x81, 0x41, 0x03, 0x01, 0x00, 0x01};  // fixed, float, DGNSS, 3D, gnssFixOK = 0, time only
    const unsigned fix_type[] = {3, 3, 3, 3, 3, 5};
    for (int k = 0; k < 6; ++k) {
        const auto itow = static_cast<std::uint32_t>(345600000 + 1000 * k);
        bytes += timegps(itow, week) + pvt(itow, fix_type[k], flags[k]) +
                 hpposllh(itow, 361036337 + k, -37, 1400863187, 45, 69750 + k, -3);
    }
    const SolutionFile f = parse_ubx(bytes, "hp.ubx");
    EXPECT_EQ(f.format, "ubx-nav-hpposllh");
    EXPECT_EQ(f.source_format, allan::io::SolutionFormat::ubx);
    EXPECT_EQ(f.kind, allan::io::PositionKind::geodetic);
    EXPECT_EQ(f.time_system, allan::io::TimeSystem::gpst);
    ASSERT_EQ(f.epochs.size(), 4u);
    for (int k = 0; k < 4; ++k) {
        const auto& e = f.epochs[static_cast<std::size_t>(k)];
        EXPECT_EQ(e.time, week * kWeek + 345600.0 + k);
        EXPECT_NEAR(e.a, 36.1036337 + k * 1e-7 - 37e-9, 1e-12);
        EXPECT_NEAR(e.b, 140.0863187 + 45e-9, 1e-12);
        EXPECT_NEAR(e.c, 69.750 + k * 1e-3 - 3e-4, 1e-9);
        EXPECT_EQ(e.satellites, 17);
    }
    EXPECT_EQ(f.epochs[0].quality, 1);  // carrSoln 2: RTK fixed, RTKLIB Q 1
    EXPECT_EQ(f.epochs[1].quality, 2);  // carrSoln 1: float
    EXPECT_EQ(f.epochs[2].quality, 4);  // diffSoln: DGNSS
    EXPECT_EQ(f.epochs[3].quality, 5);  // 3D fix
    EXPECT_EQ(f.epochs[0].line, 25);    // 1-based byte offset of the epoch's first position frame (after NAV-TIMEGPS)
    EXPECT_EQ(counts(f), (std::map<std::string, std::int64_t>{{"epochs without a fix", 2}}));
    EXPECT_EQ(f.skipped, 2);
    EXPECT_TRUE(f.notes.empty());
}

TEST(Ubx, WeekFromPvtUtcDateAndAcrossAWeekRollover) {
    // No week frame: the week comes from the PVT's UTC date. 2024-06-06 12:00:00 UTC = 12:00:18 GPST.
    const double gpst = seconds_since_gps_epoch(2024, 6, 6, 12, 0, 18);
    const double week = std::floor(gpst / kWeek);
    const auto itow = static_cast<std::uint32_t>(std::llround((gpst - week * kWeek) * 1000));
    UbxPayload p = pvt_payload(itow, 3, 0x01, 0, 0, 0);
    p.u2(4, 2024).u1(6, 6).u1(7, 6).u1(8, 12).u1(9, 0).u1(10, 0).u1(11, 0x07);
    const SolutionFile f = parse_ubx(ubx_frame(0x01, 0x07, p.bytes()), "pvt.ubx");
    EXPECT_EQ(f.format, "ubx-nav-pvt");
    ASSERT_EQ(f.epochs.size(), 1u);
    EXPECT_EQ(f.epochs[0].time, gpst);
    ASSERT_EQ(f.notes.size(), 1u);
    EXPECT_NE(f.notes[0].find("UTC dates"), std::string::npos) << f.notes[0];

    // A week anchor at the end of week 2300, then epochs past the rollover without one: week 2301.
    const std::string rollover = timegps(604799000, 2300) + pvt(604799000, 3, 0x01) + pvt(0, 3, 0x01) + pvt(1000, 3, 0x01);
    const SolutionFile g = parse_ubx(rollover, "r.ubx");
    ASSERT_EQ(g.epochs.size(), 3u);
    EXPECT_EQ(g.epochs[0].time, 2300 * kWeek + 604799.0);
    EXPECT_EQ(g.epochs[1].time, 2301 * kWeek);
    EXPECT_EQ(g.epochs[2].time, 2301 * kWeek + 1.0);
}

TEST(Ubx, EcefFramesSolWeekAndALessPreciseEpochConverted) {
    // NAV-SOL (week, DGNSS) + NAV-HPPOSECEF; a third epoch has only NAV-POSLLH at (0°, 0°, 100 m), which in
    // ECEF is (a + 100 m, 0, 0) with a = 6378137 m (WGS84).
    const std::string bytes = sol(1000, 2000, 3, 0x0F, -395723536, 331036819, 373752970) +
                              hpposecef(1000, -395723536, 331036819, 373752970, 12, -7, 49) +
                              sol(2000, 2000, 3, 0x0D, -395723537, 331036818, 373752971) +
                              hpposecef(2000, -395723537, 331036818, 373752971, 0, 0, -49) + posllh(3000, 0, 0, 100000);
    const SolutionFile f = parse_ubx(bytes, "ecef.ubx");
    EXPECT_EQ(f.format, "ubx-nav-hpposecef");
    EXPECT_EQ(f.kind, allan::io::PositionKind::ecef);
    ASSERT_EQ(f.epochs.size(), 3u);
    EXPECT_NEAR(f.epochs[0].a, -3957235.36 + 12e-4, 1e-9);
    EXPECT_NEAR(f.epochs[0].b, 3310368.19 - 7e-4, 1e-9);
    EXPECT_NEAR(f.epochs[0].c, 3737529.70 + 49e-4, 1e-9);
    EXPECT_EQ(f.epochs[0].time, 2000 * kWeek + 1.0);
    EXPECT_EQ(f.epochs[0].quality, 4);  // diffSoln
    EXPECT_EQ(f.epochs[1].quality, 5);
    EXPECT_EQ(f.epochs[0].satellites, 9);
    EXPECT_EQ(f.epochs[2].time, 2000 * kWeek + 3.0);
    EXPECT_EQ(f.epochs[2].quality, 0);  // no NAV-PVT or NAV-SOL: no fix information
    EXPECT_NEAR(f.epochs[2].a, 6378237.0, 1e-6);
    EXPECT_NEAR(f.epochs[2].b, 0.0, 1e-6);
    EXPECT_NEAR(f.epochs[2].c, 0.0, 1e-6);
    ASSERT_EQ(f.notes.size(), 1u);
    EXPECT_NE(f.notes[0].find("1 epoch(s) have no NAV-HPPOSECEF frame"), std::string::npos) << f.notes[0];
}

TEST(Ubx, BadChecksumTruncationOtherFramesAndNmea) {
    std::string corrupt = pvt(2000, 3, 0x01);
    corrupt[30] = static_cast<char>(corrupt[30] ^ 0x01);  // a bit flipped in the longitude
    const std::string last = pvt(4000, 3, 0x01);
    const std::string bytes = timegps(1000, 2100) + pvt(1000, 3, 0x01) + corrupt + "\r\n" +
                              nmea_sentence("GNGGA,000000.00,3606.2180,N,14005.1791,E,4,12,0.8,32.0,M,38.0,M,,") + "\r\n" +
                              nmea_sentence("GNGSV,1,1,00") + "\r\n" + ubx_frame(0x02, 0x15, std::string(40, '\x11')) + pvt(3000, 3, 0x01) +
                              ubx_frame(0x01, 0x07, "") + "noise" + last.substr(0, 50);
    const SolutionFile f = parse_ubx(bytes, "mixed.ubx");
    ASSERT_EQ(f.epochs.size(), 2u);
    EXPECT_EQ(f.epochs[0].time, 2100 * kWeek + 1.0);
    EXPECT_EQ(f.epochs[1].time, 2100 * kWeek + 3.0);
    EXPECT_EQ(counts(f), (std::map<std::string, std::int64_t>{{"UBX frames with a bad checksum", 1},
                                                             {"NMEA sentences", 2},
                                                             {"other UBX frames", 1},
                                                             {"UBX polls", 1},
                                                             {"runs of other data", 1},
                                                             {"truncated UBX frames", 1}}));
    EXPECT_EQ(f.skipped, 2);
    ASSERT_EQ(f.notes.size(), 1u);
    EXPECT_NE(f.notes[0].find("1 NMEA GGA/GNS sentence(s): the UBX positions are used"), std::string::npos) << f.notes[0];
}

TEST(Ubx, Errors) {
    expect_error("", "no UBX position frame");
    expect_error(ubx_frame(0x0A, 0x04, std::string(30, 'x')), "no UBX position frame (NAV-PVT");
    expect_error(timegps(1000, 2000) + pvt(1000, 0, 0x00) + pvt(2000, 3, 0x00), "no UBX epoch with a fix (skipped: 2 epochs without a fix)");
    expect_error(ubx_frame(0x01, 0x07, std::string(40, '\0')), "byte 1: NAV-PVT frame of 40 bytes, at least 84 expected");
    expect_error(hpposllh(1000, 361036337, 0, 1400863187, 0, 69750, 0), "without a GPS week");
    expect_error(timegps(1000, 2000) + pvt(1000, 3, 0x01, 910000000), "NAV-PVT position out of range: latitude 91");
}

}  // namespace
