// Geodesy (geodesy.hpp) against published coordinate pairs and exact frames, and the error series
// (gnss_errors.hpp): the uniform grid, the reference, the quality filter, the statistics.

#include <allan/error.hpp>
#include <allan/io/geodesy.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/parallel.hpp>

#include <GeographicLib/LocalCartesian.hpp>

#include "support/matchers.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace allan::io;

constexpr double kWgs84A = 6378137.0;

TEST(Geodesy, GsiStationCoordinatesAgree) {
    // GEONET 0627, 2019-08-27 (GSI F3): φ, λ, h and X, Y, Z of one point,
    // φ and λ printed to 1e-9°/1e-8° (0.1 mm / 1 mm), h to 1e-6 m.
    const Ecef x = to_ecef({36.103633693, 140.08631873, 69.750035});
    EXPECT_NEAR(x.x, -3957235.3596, 2e-3);
    EXPECT_NEAR(x.y, 3310368.1892, 2e-3);
    EXPECT_NEAR(x.z, 3737529.6986, 2e-3);
    const Geodetic g = to_geodetic({-3957235.3596, 3310368.1892, 3737529.6986});
    EXPECT_NEAR(g.lat, 36.103633693, 2e-8);
    EXPECT_NEAR(g.lon, 140.08631873, 2e-8);
    EXPECT_NEAR(g.h, 69.750035, 2e-3);
}

TEST(Geodesy, EnuAxesAtTheEquatorAndPrimeMeridianAreEcefAxes) {
    // There east = +y, north = +z, up = +x, exactly.
    const EnuFrame frame({0, 0, 0});
    const auto enu = frame.enu({kWgs84A + 2.0, 3.0, -4.0});
    EXPECT_NEAR(enu[0], 3.0, 1e-9);
    EXPECT_NEAR(enu[1], -4.0, 1e-9);
    EXPECT_NEAR(enu[2], 2.0, 1e-9);
    const Ecef back = frame.ecef({3.0, -4.0, 2.0});
    EXPECT_NEAR(back.x, kWgs84A + 2.0, 1e-9);
    EXPECT_NEAR(back.y, 3.0, 1e-9);
    EXPECT_THROW(EnuFrame({91, 0, 0}), allan::invalid_argument);
}

SolutionFile ecef_file(const std::vector<double>& times, const std::vector<std::array<double, 3>>& enu_at_origin,
                       const std::vector<int>& quality = {}) {
    SolutionFile f;
    f.path = "test.pos";
    f.kind = PositionKind::ecef;
    for (std::size_t i = 0; i < times.size(); ++i) {
        SolutionEpoch e;
        e.time = times[i];
        // At (0°, 0°, 0 m): x = a + up, y = east, z = north.
        e.a = kWgs84A + enu_at_origin[i][2];
        e.b = enu_at_origin[i][0];
        e.c = enu_at_origin[i][1];
        e.quality = quality.empty() ? 1 : quality[i];
        e.line = static_cast<std::int64_t>(i) + 10;
        f.epochs.push_back(e);
    }
    return f;
}

TEST(UniformGrid, ModalIntervalSlotsAndGaps) {
    const SolutionFile f = ecef_file({100, 101, 102, 104, 105.0000004, 108}, std::vector<std::array<double, 3>>(6));
    const UniformGrid g = make_uniform_grid(f);
    EXPECT_DOUBLE_EQ(g.tau0, 1.0);
    EXPECT_EQ(g.t0, 100);
    EXPECT_EQ(g.slots, 9);
    EXPECT_EQ(g.slot, (std::vector<std::int64_t>{0, 1, 2, 4, 5, 8}));
}

void expect_parse_error_at(const SolutionFile& f, std::int64_t line, const std::string& fragment) {
    try {
        make_uniform_grid(f);
        ADD_FAILURE() << "no error for " << fragment;
    } catch (const allan::parse_error& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

TEST(UniformGrid, BadTimesNameTheirLine) {
    const std::vector<std::array<double, 3>> zero(4);
    expect_parse_error_at(ecef_file({0, 1, 0.5, 2}, zero), 12, "backwards");
    expect_parse_error_at(ecef_file({0, 1, 1, 2}, zero), 12, "duplicate");
    expect_parse_error_at(ecef_file({0, 1, 2, 3.5}, zero), 13, "off the");
    EXPECT_THROW(make_uniform_grid(ecef_file({0}, {{}})), allan::invalid_argument);
}

TEST(GnssErrors, EcefAboutAGivenReferenceIsExact) {
    const std::vector<std::array<double, 3>> enu = {{0.1, 0.2, 0.3}, {-0.1, 0.0, 0.5}, {0.3, -0.2, -0.1}, {1, 2, 3}};
    const SolutionFile f = ecef_file({0, 1, 3, 4}, enu, {1, 1, 2, 5});
    const ErrorSeries all = gnss_errors(f, ReferenceChoice::at(Geodetic{0, 0, 0}));
    ASSERT_EQ(all.e.size(), 5);
    EXPECT_EQ(all.gaps, 1);
    EXPECT_EQ(all.epochs, 4);
    EXPECT_TRUE(std::isnan(all.e(2)));
    EXPECT_NEAR(all.e(0), 0.1, 1e-9);
    EXPECT_NEAR(all.n(3), -0.2, 1e-9);
    EXPECT_NEAR(all.u(4), 3.0, 1e-9);
    // The same reference given in ECEF.
    const ErrorSeries ecef = gnss_errors(f, ReferenceChoice::at(Ecef{kWgs84A, 0, 0}));
    EXPECT_NEAR(ecef.u(1), 0.5, 1e-9);
    // Keeping Q = 1, 2 drops the last epoch: one more gap, one filtered.
    const ErrorSeries fixed = gnss_errors(f, ReferenceChoice::at(Geodetic{0, 0, 0}), {1, 2});
    EXPECT_EQ(fixed.filtered, 1);
    EXPECT_EQ(fixed.gaps, 2);
    EXPECT_TRUE(std::isnan(fixed.u(4)));
}

TEST(GnssErrors, MeanReferenceCentresTheSeries) {
    const std::vector<std::array<double, 3>> enu = {{0.1, 0.2, 0.3}, {-0.1, 0.0, 0.5}, {0.3, -0.2, -0.1}};
    const ErrorSeries s = gnss_errors(ecef_file({0, 1, 2}, enu), ReferenceChoice::mean());
    EXPECT_NEAR(s.e.mean(), 0.0, 1e-9);
    EXPECT_NEAR(s.u.mean(), 0.0, 1e-9);
    // The frame at the mean point is turned by (0.1 m)/a = 1.6e-8 rad from the one at (0°, 0°): a 0.2 m
    // east move changes up by 3e-9 m.
    EXPECT_NEAR(s.u(1) - s.u(0), 0.2, 1e-8);
    EXPECT_NEAR(s.reference.lat, 0.0, 1e-9);
}

TEST(GnssErrors, BaselineFilesUseTheirBase) {
    SolutionFile f;
    f.path = "baseline.pos";
    f.kind = PositionKind::enu;
    for (int i = 0; i < 3; ++i) {
        SolutionEpoch e;
        e.time = i;
        e.a = 1.0 + 0.1 * i;  // east
        e.b = 2.0;
        e.c = -0.5;
        e.line = i + 1;
        f.epochs.push_back(e);
    }
    // Without a base only the mean reference is defined.
    EXPECT_THROW(gnss_errors(f, ReferenceChoice::at(Geodetic{0, 0, 0})), allan::invalid_argument);
    const ErrorSeries local = gnss_errors(f, ReferenceChoice::mean());
    EXPECT_NEAR(local.e(2), 0.1, 1e-12);
    EXPECT_NEAR(local.n(0), 0.0, 1e-12);
    // With the base at (0°, 0°, 0 m), the errors from the base itself are the baselines.
    f.reference_geodetic = std::array<double, 3>{0, 0, 0};
    const ErrorSeries based = gnss_errors(f, ReferenceChoice::at(Geodetic{0, 0, 0}));
    EXPECT_NEAR(based.e(1), 1.1, 1e-9);
    EXPECT_NEAR(based.n(1), 2.0, 1e-9);
    EXPECT_NEAR(based.u(1), -0.5, 1e-9);
}

// WGS84 geodetic → ECEF and the ENU rotation in long double, written out (Hofmann-Wellenhof et al., GNSS,
// 2008, eqs. 5.5 and 5.17): an independent reference for the rotated-difference ENU of gnss_errors.
struct LongEcef {
    long double x, y, z;
};
LongEcef long_ecef(long double lat, long double lon, long double h) {
    const long double f = 1 / 298.257223563L, e2 = f * (2 - f), deg = 3.14159265358979323846264338327950288L / 180;
    const long double p = lat * deg, l = lon * deg, n = 6378137.0L / std::sqrt(1 - e2 * std::sin(p) * std::sin(p));
    return {(n + h) * std::cos(p) * std::cos(l), (n + h) * std::cos(p) * std::sin(l), (n * (1 - e2) + h) * std::sin(p)};
}
std::array<long double, 3> long_enu(long double lat, long double lon, const LongEcef& d) {
    const long double deg = 3.14159265358979323846264338327950288L / 180, p = lat * deg, l = lon * deg;
    return {-std::sin(l) * d.x + std::cos(l) * d.y,
            -std::sin(p) * std::cos(l) * d.x - std::sin(p) * std::sin(l) * d.y + std::cos(p) * d.z,
            std::cos(p) * std::cos(l) * d.x + std::cos(p) * std::sin(l) * d.y + std::sin(p) * d.z};
}
LongEcef long_from_enu(long double lat, long double lon, const std::array<double, 3>& e) {
    const long double deg = 3.14159265358979323846264338327950288L / 180, p = lat * deg, l = lon * deg;
    return {-std::sin(l) * e[0] - std::sin(p) * std::cos(l) * e[1] + std::cos(p) * std::cos(l) * e[2],
            std::cos(l) * e[0] - std::sin(p) * std::sin(l) * e[1] + std::cos(p) * std::sin(l) * e[2],
            std::cos(p) * e[1] + std::sin(p) * e[2]};
}

TEST(GnssErrors, GeodeticPositionsAgreeWithLocalCartesianToANanometre) {
    // GeographicLib's LocalCartesian (llh → ECEF → rotation, no reverse conversion) of points within ±1 km.
    const Geodetic ref{36.103633693, 140.08631873, 69.750035};
    const GeographicLib::LocalCartesian local(ref.lat, ref.lon, ref.h);
    const Eigen::VectorXd noise = allan::test::gaussian_white(300, 7);
    SolutionFile f;
    f.path = "llh.pos";
    f.kind = PositionKind::geodetic;
    for (int i = 0; i < 100; ++i) {
        SolutionEpoch e;
        e.time = i;
        e.a = ref.lat + 3e-3 * noise(3 * i);
        e.b = ref.lon + 3e-3 * noise(3 * i + 1);
        e.c = ref.h + 100 * noise(3 * i + 2);
        f.epochs.push_back(e);
    }
    const ErrorSeries s = gnss_errors(f, ReferenceChoice::at(ref));
    for (int i = 0; i < 100; ++i) {
        double x = 0, y = 0, z = 0;
        local.Forward(f.epochs[static_cast<std::size_t>(i)].a, f.epochs[static_cast<std::size_t>(i)].b, f.epochs[static_cast<std::size_t>(i)].c, x, y, z);
        EXPECT_NEAR(s.e(i), x, 1e-9);
        EXPECT_NEAR(s.n(i), y, 1e-9);
        EXPECT_NEAR(s.u(i), z, 1e-9);
    }
}

TEST(GnssErrors, BaselinesAgreeWithTheClosedFormToAFewNanometres) {
    // e/n/u from a base, errors about a reference 300 m away: R(ref)ᵀ·(X_base + R(base)·enu − X_ref) in long double.
    const Geodetic base{40.086179918, -105.206044414, 1575.6355}, ref{40.0880, -105.2040, 1580.0};
    const Eigen::VectorXd noise = allan::test::gaussian_white(300, 11);
    SolutionFile f;
    f.path = "enu.pos";
    f.kind = PositionKind::enu;
    f.reference_geodetic = std::array<double, 3>{base.lat, base.lon, base.h};
    for (int i = 0; i < 100; ++i) {
        SolutionEpoch e;
        e.time = i;
        e.a = 120 + 50 * noise(3 * i);
        e.b = -45 + 50 * noise(3 * i + 1);
        e.c = 3 + 10 * noise(3 * i + 2);
        f.epochs.push_back(e);
    }
    const ErrorSeries s = gnss_errors(f, ReferenceChoice::at(ref));
    const LongEcef b = long_ecef(base.lat, base.lon, base.h), r = long_ecef(ref.lat, ref.lon, ref.h);
    for (int i = 0; i < 100; ++i) {
        const SolutionEpoch& e = f.epochs[static_cast<std::size_t>(i)];
        const LongEcef d = long_from_enu(base.lat, base.lon, {e.a, e.b, e.c});
        const auto enu = long_enu(ref.lat, ref.lon, {b.x + d.x - r.x, b.y + d.y - r.y, b.z + d.z - r.z});
        // The two given points' ECEF in double are good to a few ulp of 6.4e6 m (ulp 9.3e-10 m): 3 nm.
        EXPECT_NEAR(s.e(i), static_cast<double>(enu[0]), 3e-9);
        EXPECT_NEAR(s.n(i), static_cast<double>(enu[1]), 3e-9);
        EXPECT_NEAR(s.u(i), static_cast<double>(enu[2]), 3e-9);
    }
    // About the mean, no 6.4e6 m coordinate enters: R(mean)ᵀ·R(base)·(enu − mean enu), to 0.1 nm.
    const ErrorSeries m = gnss_errors(f, ReferenceChoice::mean());
    LongEcef mean{0, 0, 0};
    for (const SolutionEpoch& e : f.epochs) {
        const LongEcef d = long_from_enu(base.lat, base.lon, {e.a, e.b, e.c});
        mean = {mean.x + d.x / 100, mean.y + d.y / 100, mean.z + d.z / 100};
    }
    for (int i = 0; i < 100; ++i) {
        const SolutionEpoch& e = f.epochs[static_cast<std::size_t>(i)];
        const LongEcef d = long_from_enu(base.lat, base.lon, {e.a, e.b, e.c});
        const auto enu = long_enu(m.reference.lat, m.reference.lon, {d.x - mean.x, d.y - mean.y, d.z - mean.z});
        EXPECT_NEAR(m.e(i), static_cast<double>(enu[0]), 1e-10);
        EXPECT_NEAR(m.n(i), static_cast<double>(enu[1]), 1e-10);
        EXPECT_NEAR(m.u(i), static_cast<double>(enu[2]), 1e-10);
    }
}

TEST(GnssErrors, ChunkedGridAndErrorsDoNotDependOnTheThreadCount) {
    // 200 000 epochs (several chunks) with gaps: bitwise the same for 1 and 3 threads; slots by their definition.
    SolutionFile f;
    f.path = "long.pos";
    f.kind = PositionKind::enu;
    f.reference_geodetic = std::array<double, 3>{36.1, 140.1, 70.0};
    const Eigen::VectorXd noise = allan::test::gaussian_white(600000, 3, 0.01);
    std::vector<std::int64_t> slot;
    for (std::int64_t k = 0, i = 0; i < 200000; ++k) {
        if (k % 1000 == 999) continue;  // a gap every 1000 s
        SolutionEpoch e;
        e.time = 1000.0 + static_cast<double>(k);
        e.a = noise(3 * i);
        e.b = noise(3 * i + 1);
        e.c = noise(3 * i + 2);
        e.line = i + 1;
        f.epochs.push_back(e);
        slot.push_back(k);
        ++i;
    }
    ErrorSeries one, three;
    {
        const allan::ScopedThreads t(1);
        one = gnss_errors(f, ReferenceChoice::mean());
    }
    {
        const allan::ScopedThreads t(3);
        three = gnss_errors(f, ReferenceChoice::mean());
    }
    EXPECT_EQ(one.grid.slot, slot);
    EXPECT_EQ(three.grid.slot, slot);
    EXPECT_EQ(one.gaps, slot.back() + 1 - 200000);
    for (Eigen::Index k = 0; k < one.e.size(); ++k) {
        ASSERT_EQ(std::isnan(one.e(k)), std::isnan(three.e(k)));
        if (std::isnan(one.e(k))) continue;
        ASSERT_EQ(one.e(k), three.e(k));
        ASSERT_EQ(one.n(k), three.n(k));
        ASSERT_EQ(one.u(k), three.u(k));
    }
    EXPECT_NEAR(one.e.array().isNaN().select(0, one.e).sum() / 200000, 0.0, 1e-12);  // about the mean
    // A bad epoch in a late chunk and a later one in another: the message names the first, for any count.
    f.epochs[150000].time = f.epochs[149999].time;
    f.epochs[190000].time = f.epochs[189998].time - 1;
    for (unsigned n : {1u, 3u}) {
        const allan::ScopedThreads t(n);
        expect_parse_error_at(f, 150001, "duplicate epoch");
    }
}

TEST(GnssErrors, StatisticsByTheirDefinitions) {
    ErrorSeries s;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.e = Eigen::Vector4d(3, -3, nan, 0);
    s.n = Eigen::Vector4d(4, 4, nan, 0);
    s.u = Eigen::Vector4d(1, 2, nan, 3);
    const ErrorStatistics st = error_statistics(s);
    EXPECT_EQ(st.e.count, 3);
    EXPECT_NEAR(st.e.mean, 0, 1e-15);
    EXPECT_NEAR(st.e.std, 3, 1e-15);             // √((9 + 9 + 0)/2)
    EXPECT_NEAR(st.e.rms, std::sqrt(6.0), 1e-15);  // √(18/3)
    EXPECT_EQ(st.n.max_abs, 4);
    EXPECT_NEAR(st.u.mean, 2, 1e-15);
    EXPECT_EQ(st.cep50, 5);                                      // median of 5, 5, 0
    EXPECT_NEAR(st.drms2, 2 * std::sqrt(50.0 / 3.0), 1e-14);  // 2·√(mean(e² + n²))
}

TEST(ReferenceChoice, ParsesAndRefuses) {
    EXPECT_EQ(ReferenceChoice::parse("mean").kind, ReferenceChoice::Kind::mean);
    const ReferenceChoice g = ReferenceChoice::parse("36.1,140.08,69.75");
    EXPECT_EQ(g.geodetic.lon, 140.08);
    EXPECT_EQ(ReferenceChoice::parse("-3957235.3596,3310368.1892,3737529.6986", true).ecef.x, -3957235.3596);
    for (const char* bad : {"", "1,2", "1,2,3,4", "1,x,3", "95,0,0", "1,,3", "nan,1,2"})
        EXPECT_THROW(ReferenceChoice::parse(bad), allan::invalid_argument) << bad;
}

TEST(ReferenceChoice, RefusesPointsFarBelowTheSurface) {
    // ECEF 0,0,0 is the Earth's centre, 6356752 m (the polar radius b, WGS84) below the ellipsoid.
    try {
        ReferenceChoice::parse("0,0,0", true);
        ADD_FAILURE() << "the Earth's centre accepted as a reference";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--ref-ecef '0,0,0': the point is 6356752 m below"), std::string::npos) << e.what();
    }
    EXPECT_THROW(ReferenceChoice::parse("36.1,140.08,-100001"), allan::invalid_argument);
    EXPECT_THROW(ReferenceChoice::parse("6278136,0,0", true), allan::invalid_argument);  // a − 100001 m on the equator
    // 99 km below is still accepted: the limit is 100 km.
    EXPECT_EQ(ReferenceChoice::parse("36.1,140.08,-99000").geodetic.h, -99000);
    EXPECT_EQ(ReferenceChoice::parse("6279137,0,0", true).ecef.x, 6279137);  // a − 99000 m
}

// Time windows: from --skip to --skip + --duration after the first epoch, before the grid and the mean.
constexpr double kEndless = std::numeric_limits<double>::infinity();

TEST(TimeWindow, ValidatesAndContains) {
    EXPECT_NO_THROW(TimeWindow{}.validate());
    for (const TimeWindow bad : {TimeWindow{-1, 10}, TimeWindow{std::nan(""), 10}, TimeWindow{kEndless, 10}, TimeWindow{0, 0},
                                 TimeWindow{0, -1}, TimeWindow{0, std::nan("")}})
        EXPECT_THROW(bad.validate(), allan::invalid_argument) << bad.skip << " " << bad.duration;
    const TimeWindow w{10, 5};
    EXPECT_TRUE(w.contains(10, 1e-6) && w.contains(10 - 1e-7, 1e-6) && w.contains(14.999, 1e-6));
    EXPECT_FALSE(w.contains(9.99, 1e-6) || w.contains(15, 1e-6) || w.contains(15 - 1e-7, 1e-6));
    EXPECT_TRUE((TimeWindow{10, kEndless}.contains(1e9, 1e-6)));
}

TEST(TimeWindow, KeepsTheEpochsOfTheWindowBeforeTheGridAndTheMean) {
    std::vector<double> times;
    std::vector<std::array<double, 3>> enu;
    for (int i = 0; i < 10; ++i) times.push_back(100 + i), enu.push_back({0.1 * i, -0.2 * i, 0.3 * i * i});
    const SolutionFile f = ecef_file(times, enu, {5, 1, 1, 1, 1, 1, 1, 1, 1, 1});
    const SolutionFile w = apply_window(f, TimeWindow{2, 5});  // from the first epoch, whatever its quality
    ASSERT_EQ(w.epochs.size(), 5u);
    EXPECT_EQ(w.epochs.front().time, 102);
    EXPECT_EQ(w.epochs.back().line, f.epochs[6].line);
    // The errors of the window are those of a file of its epochs only: grid from 102 s, mean of the five.
    const SolutionFile by_hand = ecef_file({102, 103, 104, 105, 106}, std::vector<std::array<double, 3>>(enu.begin() + 2, enu.begin() + 7));
    const ErrorSeries a = gnss_errors(w, ReferenceChoice::mean()), b = gnss_errors(by_hand, ReferenceChoice::mean());
    EXPECT_EQ(a.grid.t0, 102);
    ASSERT_EQ(a.u.size(), 5);
    for (Eigen::Index i = 0; i < 5; ++i) EXPECT_NEAR(a.u(i), b.u(i), 1e-9);
    EXPECT_NEAR(a.u.mean(), 0.0, 1e-9);
    EXPECT_EQ(apply_window(f, TimeWindow{}).epochs.size(), 10u);
    try {
        apply_window(f, TimeWindow{8.5, 10});
        ADD_FAILURE() << "a window of one epoch accepted";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("test.pos: --skip 8.5 s --duration 10 s leaves 1 of 10 epochs (the file spans 9 s)"),
                  std::string::npos)
            << e.what();
    }
}

// A convergence period: white 1 cm, plus 1 m·e^(−t/100 s) on U.
TEST(Convergence, FoundWhereTheFirstTenthSpreadsAndSettledWhereItsBlocksDo) {
    const Eigen::VectorXd white = allan::test::gaussian_white(3600, 5, 0.01), w = allan::test::gaussian_white(3600, 6);
    Eigen::VectorXd u = white;
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) += std::exp(-static_cast<double>(i) / 100) * w(i);
    const Convergence c = detect_convergence(u, 1.0);
    ASSERT_TRUE(c.found);
    // Closed form of the ratio: √((1e-4 + (50/360)(1 − e^−7.2)) / 1e-4) = 37, to a variance of some 50 samples.
    EXPECT_NEAR(c.ratio, 37.3, 0.3 * 37.3);
    // Blocks of 36 s exceed 3 sd while 1e-4 + e^(−2t/100) > 9e-4, up to t = 50 ln 1250 = 357 s.
    EXPECT_GE(c.settled, 324);
    EXPECT_LE(c.settled, 432);
    EXPECT_EQ(detect_convergence(u, 0.5).settled, c.settled / 2);  // in seconds of the interval given
    EXPECT_FALSE(detect_convergence(white, 1.0).found);
    // Too few valid samples in the first tenth to judge.
    Eigen::VectorXd sparse = u;
    sparse.head(355).setConstant(std::nan(""));
    EXPECT_FALSE(detect_convergence(sparse, 1.0).found);
}

}  // namespace
