// The two kernels of variance.hpp against Stable32 / NIST SP 1065 published values, closed forms,
// a brute-force evaluation of the definitions, and a simulation of paper eq. 2.

#include <allan/variance.hpp>

#include "support/matchers.hpp"
#include "support/random.hpp"
#include "support/reference.hpp"
#include "support/stable32.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using allan::Curve;
using allan::CurvePoint;
using allan::DataKind;
using allan::TauGrid;
using namespace allan::test;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// --- Stable32 PHASE.DAT (phase, tau0 = 1, 1001 points) ------------------------------------------

TEST(Stable32PhaseDat, OverlappingOctave) {
    const auto ref = load_stable32("stable32/phase_dat_oadev_octave.txt");
    const Curve c = allan::overlapping_avar(load_series("stable32/PHASE.DAT"), 1.0,
                                            TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase);
    expect_matches_stable32(c, ref);
}

TEST(Stable32PhaseDat, NonOverlappingOctave) {
    const auto ref = load_stable32("stable32/phase_dat_adev_octave.txt");
    const Curve c = allan::avar(load_series("stable32/PHASE.DAT"), 1.0,
                                TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase);
    expect_matches_stable32(c, ref);
}

TEST(Stable32PhaseDat, OverlappingAllTau) {
    const auto ref = load_stable32("stable32/phase_dat_oadev.txt");
    const Curve c = allan::overlapping_avar(load_series("stable32/PHASE.DAT"), 1.0,
                                            TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase);
    expect_matches_stable32(c, ref);
}

TEST(Stable32PhaseDat, NonOverlappingAllTau) {
    const auto ref = load_stable32("stable32/phase_dat_adev.txt");
    const Curve c = allan::avar(load_series("stable32/PHASE.DAT"), 1.0,
                                TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase);
    expect_matches_stable32(c, ref);
}

TEST(Stable32PhaseDat, OctaveGridYieldsStable32Points) {
    // The generated octave grid contains Stable32's octave rows as its first points.
    const auto ref = load_stable32("stable32/phase_dat_oadev_octave.txt");
    const Curve c = allan::overlapping_avar(load_series("stable32/PHASE.DAT"), 1.0, TauGrid::octave(), DataKind::phase);
    ASSERT_GE(c.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_EQ(c[i].m, ref[i].m);
    EXPECT_EQ(c.points.back().m, 256);  // 2·256 + 1 <= 1001 points, 2·512 + 1 > 1001
}

// --- NBS14 published values (NIST SP 1065, pp. 107–108) ------------------------------------------

TEST(Nbs14, ThousandPointFrequencyPublishedValues) {
    const Eigen::VectorXd y = load_series("stable32/nbs14_1000point_freq.txt");
    const TauGrid grid = TauGrid::explicit_list({1, 10, 100});
    const Curve a = allan::avar(y, 1.0, grid);
    const Curve o = allan::overlapping_avar(y, 1.0, grid);
    const double adev[] = {0.2922319, 0.09965736, 0.03897804};
    const double oadev[] = {0.2922319, 0.09159953, 0.03241343};
    for (int i = 0; i < 3; ++i) {
        EXPECT_REL_NEAR(a[i].dev(), adev[i], 1e-6);
        EXPECT_REL_NEAR(o[i].dev(), oadev[i], 1e-6);
    }
    EXPECT_EQ(a[1].n, 1000 / 10 - 1);
    EXPECT_EQ(o[1].n, 1001 - 2 * 10);
}

TEST(Nbs14, TenPointPhaseAndFrequencyPublishedValues) {
    const Eigen::VectorXd x = load_series("stable32/nbs14_10point_phase.txt");
    const Eigen::VectorXd y = load_series("stable32/nbs14_10point_freq.txt");
    const TauGrid grid = TauGrid::explicit_list({1, 2});
    for (DataKind kind : {DataKind::phase, DataKind::rate}) {
        const Eigen::VectorXd& d = kind == DataKind::phase ? x : y;
        const Curve a = allan::avar(d, 1.0, grid, kind);
        const Curve o = allan::overlapping_avar(d, 1.0, grid, kind);
        EXPECT_REL_NEAR(a[0].dev(), 91.22945, 1e-6);
        EXPECT_REL_NEAR(a[1].dev(), 115.8082, 1e-6);
        EXPECT_REL_NEAR(o[0].dev(), 91.22945, 1e-6);
        EXPECT_REL_NEAR(o[1].dev(), 85.95287, 1e-6);
        EXPECT_EQ(a[1].n, 3);  // 9 frequency samples: 4 clusters of 2
        EXPECT_EQ(o[1].n, 6);  // 10 phase points − 2·2
    }
}

TEST(Nbs14, FrequencyInputEqualsPhaseDat) {
    // PHASE.DAT is [0, cumsum(y − ȳ)] of the NBS14 1000-point set: rate and phase input must agree.
    const Curve from_rate = allan::overlapping_avar(load_series("stable32/nbs14_1000point_freq.txt"), 1.0, TauGrid::all());
    const Curve from_phase =
        allan::overlapping_avar(load_series("stable32/PHASE.DAT"), 1.0, TauGrid::all(), DataKind::phase);
    ASSERT_EQ(from_rate.size(), from_phase.size());
    for (std::size_t i = 0; i < from_rate.size(); ++i) {
        EXPECT_EQ(from_rate[i].n, from_phase[i].n);
        EXPECT_REL_NEAR(from_rate[i].avar, from_phase[i].avar, 1e-9);  // PHASE.DAT is printed to 16 digits
    }
}

// --- GPS 1PPS (241 218 phase points), pink FM (tau0 = 42 s), Keysight TIC -------------------------

TEST(Stable32Gps, OverlappingOctave) {
    const auto ref = load_stable32("stable32/stable32_OADEV_octave.txt");
    const Curve c = allan::overlapping_avar(load_series("stable32/gps_1pps_phase_data.txt.gz"), 1.0,
                                            TauGrid::octave(), DataKind::phase);
    ASSERT_GE(c.size(), ref.size());
    Curve first = c;  // Stable32 stops earlier than the largest m
    first.points.resize(ref.size());
    expect_matches_stable32(first, ref);
}

TEST(Stable32Gps, NonOverlappingDecade) {
    const auto ref = load_stable32("stable32/stable32_ADEV_decade.txt");
    const Curve c = allan::avar(load_series("stable32/gps_1pps_phase_data.txt.gz"), 1.0, TauGrid::decade(),
                                DataKind::phase);
    ASSERT_GE(c.size(), ref.size());
    Curve first = c;  // Stable32 stops earlier than the largest m
    first.points.resize(ref.size());
    expect_matches_stable32(first, ref);
}

TEST(Stable32Pink, FrequencyDataAtTau0Of42Seconds) {
    const Eigen::VectorXd y = load_series("stable32/pink_frequency.txt");
    const auto oref = load_stable32("stable32/pink_oadev.txt");
    const auto aref = load_stable32("stable32/pink_adev.txt");
    expect_matches_stable32(allan::overlapping_avar(y, 42.0, TauGrid::explicit_list(cluster_sizes_of(oref))), oref);
    expect_matches_stable32(allan::avar(y, 42.0, TauGrid::explicit_list(cluster_sizes_of(aref))), aref);
}

TEST(Stable32Tic, TimeIntervalCounterPhase) {
    const Eigen::VectorXd x = load_series("stable32/tic_phase.txt.gz");
    const auto oref = load_stable32("stable32/tic_oadev.txt");
    const auto aref = load_stable32("stable32/tic_adev.txt");
    expect_matches_stable32(
        allan::overlapping_avar(x, 1.0, TauGrid::explicit_list(cluster_sizes_of(oref)), DataKind::phase), oref);
    expect_matches_stable32(allan::avar(x, 1.0, TauGrid::explicit_list(cluster_sizes_of(aref)), DataKind::phase), aref);
}

// --- closed forms and invariances ----------------------------------------------------------------

TEST(ClosedForm, LinearRateRampGivesRSquaredTauSquaredOverTwo) {
    // y_k = R·k·τ0: consecutive cluster means differ by R·τ exactly, so AVAR = R²τ²/2 (IEEE 952 C.1.5).
    const double R = 3.0e-3, tau0 = 0.5;
    Eigen::VectorXd y(4000);
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) = R * static_cast<double>(k) * tau0;
    for (const Curve& c : {allan::avar(y, tau0, TauGrid::octave()), allan::overlapping_avar(y, tau0, TauGrid::octave())})
        for (const CurvePoint& p : c) EXPECT_REL_NEAR(p.avar, R * R * p.tau * p.tau / 2, 1e-9);
}

TEST(ClosedForm, ConstantFrequencyPhaseRampHasZeroVariance) {
    Eigen::VectorXd x(500);
    for (Eigen::Index k = 0; k < x.size(); ++k) x(k) = 2.5e-9 * static_cast<double>(k);
    for (const CurvePoint& p : allan::overlapping_avar(x, 1.0, TauGrid::octave(), DataKind::phase))
        EXPECT_LT(p.dev(), 1e-20);
}

TEST(Invariance, RateAndPhaseFromItGiveTheSameCurve) {
    const double tau0 = 0.2;
    const Eigen::VectorXd y = gaussian_white(3000, 11);
    Eigen::VectorXd x(y.size() + 1);
    x(0) = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) x(k + 1) = x(k) + tau0 * y(k);  // docs/design.md §2
    const Curve ry = allan::overlapping_avar(y, tau0, TauGrid::all());
    const Curve rx = allan::overlapping_avar(x, tau0, TauGrid::all(), DataKind::phase);
    const Curve ay = allan::avar(y, tau0, TauGrid::all());
    const Curve ax = allan::avar(x, tau0, TauGrid::all(), DataKind::phase);
    ASSERT_EQ(ry.size(), rx.size());
    ASSERT_EQ(ay.size(), ax.size());
    for (std::size_t i = 0; i < ry.size(); ++i) {
        EXPECT_EQ(ry[i].n, rx[i].n);
        EXPECT_REL_NEAR(ry[i].avar, rx[i].avar, 1e-10);
        EXPECT_EQ(ay[i].n, ax[i].n);
        EXPECT_REL_NEAR(ay[i].avar, ax[i].avar, 1e-10);
    }
}

TEST(Invariance, ConstantOffsetOfAnEcefCoordinate) {
    // docs/design.md §2: adding 6.4e6 to unit-scale noise moves no deviation by more than 1e-7 relative.
    const Eigen::VectorXd y = gaussian_white(100000, 5);
    const Eigen::VectorXd shifted = (y.array() + 6.4e6).matrix();
    for (DataKind kind : {DataKind::rate, DataKind::phase}) {
        const Curve a = allan::overlapping_avar(y, 1.0, TauGrid::octave(), kind);
        const Curve b = allan::overlapping_avar(shifted, 1.0, TauGrid::octave(), kind);
        const Curve c = allan::avar(y, 1.0, TauGrid::octave(), kind);
        const Curve d = allan::avar(shifted, 1.0, TauGrid::octave(), kind);
        for (std::size_t i = 0; i < a.size(); ++i) {
            EXPECT_REL_NEAR(b[i].dev(), a[i].dev(), 1e-7);
            EXPECT_REL_NEAR(d[i].dev(), c[i].dev(), 1e-7);
        }
    }
}

TEST(Invariance, TimeReversalOfRateData) {
    // Each overlapping term is a squared difference of adjacent cluster means; reversal maps the set onto itself.
    const Eigen::VectorXd y = gaussian_white(2001, 3);
    const Eigen::VectorXd r = y.reverse();
    const Curve a = allan::overlapping_avar(y, 1.0, TauGrid::all());
    const Curve b = allan::overlapping_avar(r, 1.0, TauGrid::all());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_REL_NEAR(b[i].avar, a[i].avar, 1e-11);
}

TEST(Counts, TermCountsFollowDesign) {
    const Eigen::VectorXd y = gaussian_white(1003, 8);
    const Curve a = allan::avar(y, 1.0, TauGrid::all());
    const Curve o = allan::overlapping_avar(y, 1.0, TauGrid::all());
    ASSERT_EQ(a.size(), o.size());
    EXPECT_EQ(o.points.back().m, (1004 - 1) / 2);  // 2m + 1 <= N_x = 1004
    for (const CurvePoint& p : a) EXPECT_EQ(p.n, 1003 / p.m - 1);    // N_C − 1 (paper eq. 1)
    for (const CurvePoint& p : o) EXPECT_EQ(p.n, 1004 - 2 * p.m);    // N_x − 2m
    EXPECT_EQ(a.samples, 1003);
    EXPECT_EQ(a.gaps, 0);
}

// --- gaps: the docs/design.md §2 rule against a brute-force evaluation of the definition ------------------

// Rate data: the mean of each cluster directly; a term counts only if all 2m samples are valid.
double brute_rate_avar(const Eigen::VectorXd& y, std::int64_t m, std::int64_t stride, std::int64_t& n) {
    double sum = 0;
    n = 0;
    for (std::int64_t i = 0; i + 2 * m <= y.size(); i += stride) {
        double a = 0, b = 0;
        bool ok = true;
        for (std::int64_t j = 0; j < m; ++j) {
            ok = ok && !std::isnan(y(i + j)) && !std::isnan(y(i + m + j));
            a += y(i + j);
            b += y(i + m + j);
        }
        if (!ok) continue;
        const double d = (b - a) / static_cast<double>(m);
        sum += d * d;
        ++n;
    }
    return sum / (2.0 * static_cast<double>(n));
}

// Phase data: the three points of each second difference must be valid.
double brute_phase_avar(const Eigen::VectorXd& x, double tau0, std::int64_t m, std::int64_t stride, std::int64_t& n) {
    double sum = 0;
    n = 0;
    for (std::int64_t i = 0; i + 2 * m < x.size(); i += stride) {
        const double d = x(i + 2 * m) - 2 * x(i + m) + x(i);
        if (std::isnan(d)) continue;
        sum += d * d;
        ++n;
    }
    const double tau = static_cast<double>(m) * tau0;
    return sum / (2.0 * tau * tau * static_cast<double>(n));
}

Eigen::VectorXd with_gaps(Eigen::VectorXd v) {
    for (Eigen::Index k : {0, 17, 18, 19, 100, 250, 251, 400, 401, 402, 403, 404, 405, 599}) v(k) = kNaN;
    for (Eigen::Index k = 300; k < 340; ++k) v(k) = kNaN;
    return v;
}

TEST(Gaps, RateDataMatchBruteForce) {
    const Eigen::VectorXd y = with_gaps(gaussian_white(600, 21));
    const Curve o = allan::overlapping_avar(y, 1.0, TauGrid::all());
    const Curve a = allan::avar(y, 1.0, TauGrid::all());
    EXPECT_EQ(o.gaps, 54);
    for (const CurvePoint& p : o) {
        std::int64_t n = 0;
        const double expect = brute_rate_avar(y, p.m, 1, n);
        EXPECT_EQ(p.n, n) << "m = " << p.m;
        EXPECT_REL_NEAR(p.avar, expect, 1e-10);
    }
    for (const CurvePoint& p : a) {
        std::int64_t n = 0;
        const double expect = brute_rate_avar(y, p.m, p.m, n);
        EXPECT_EQ(p.n, n) << "m = " << p.m;
        EXPECT_REL_NEAR(p.avar, expect, 1e-10);
    }
}

TEST(Gaps, PhaseDataMatchBruteForce) {
    const Eigen::VectorXd x = with_gaps(load_series("stable32/PHASE.DAT").head(600));
    for (bool overlapping : {true, false}) {
        const Curve c = overlapping ? allan::overlapping_avar(x, 2.0, TauGrid::all(), DataKind::phase)
                                    : allan::avar(x, 2.0, TauGrid::all(), DataKind::phase);
        ASSERT_FALSE(c.empty());
        for (const CurvePoint& p : c) {
            std::int64_t n = 0;
            const double expect = brute_phase_avar(x, 2.0, p.m, overlapping ? 1 : p.m, n);
            EXPECT_EQ(p.n, n) << "m = " << p.m;
            EXPECT_REL_NEAR(p.avar, expect, 1e-10);
        }
    }
}

TEST(Gaps, GridSkipsClusterSizesWithoutValidTerms) {
    // Valid samples in two islands of 10: no overlapping term with m >= 6 fits in either.
    Eigen::VectorXd y = Eigen::VectorXd::Constant(100, kNaN);
    y.segment(10, 10) = gaussian_white(10, 1);
    y.segment(60, 10) = gaussian_white(10, 2);
    const Curve c = allan::overlapping_avar(y, 1.0, TauGrid::all());
    ASSERT_FALSE(c.empty());
    EXPECT_EQ(c.points.back().m, 5);
    EXPECT_THROW(allan::overlapping_avar(y, 1.0, TauGrid::explicit_list({3, 8})), allan::invalid_argument);
}

// --- paper eq. 2 against a simulation -------------------------------------------------------------

TEST(PaperEq2, UnderstatesTheScatterOfNonOverlappingAdevForWhiteNoiseBySqrtThreeHalves) {
    // Eq. 2 is the chi-square error of K − 1 independent terms. For white rate noise the K − 1 differences of
    // adjacent cluster means are correlated (ρ = −1/2 between neighbours), so Var(σ̂²)/σ⁴ = 3/(K − 1) and the
    // relative sd of σ̂ is √(3/(4(K − 1))) = √(3/2)·eq. 2. A simulation over 1000 series checks both.
    const std::vector<std::int64_t> ms = {5, 10, 25};
    const double samples = 1000;
    std::vector<double> sum(ms.size()), sum2(ms.size()), eq2(ms.size());
    const int runs = 1000;
    for (int r = 0; r < runs; ++r) {
        const Curve c = allan::avar(gaussian_white(1000, 1000 + static_cast<std::uint64_t>(r)), 1.0,
                                    TauGrid::explicit_list(ms));
        for (std::size_t j = 0; j < ms.size(); ++j) {
            const double ratio = c[j].dev() * std::sqrt(static_cast<double>(ms[j]));  // true ADEV = σ/√m, σ = 1
            sum[j] += ratio;
            sum2[j] += ratio * ratio;
            eq2[j] = c[j].eq2_error;
        }
    }
    for (std::size_t j = 0; j < ms.size(); ++j) {
        const double clusters = samples / static_cast<double>(ms[j]);
        EXPECT_REL_NEAR(eq2[j], 1.0 / std::sqrt(2.0 * (clusters - 1.0)), 1e-12);
        const double mean = sum[j] / runs;
        const double sd = std::sqrt(sum2[j] / runs - mean * mean);
        // An sd from 1000 runs is uncertain by ≈ 1/√2000 ≈ 2.2 %; the bound is 4.5 of those.
        EXPECT_REL_NEAR(sd, std::sqrt(1.5) * eq2[j], 0.10) << "m = " << ms[j];
    }
}

// --- float data -----------------------------------------------------------------------------------

TEST(FloatData, PhaseDatInSinglePrecisionMatchesStable32) {
    const auto ref = load_stable32("stable32/phase_dat_oadev_octave.txt");
    const Eigen::VectorXf x = load_series("stable32/PHASE.DAT").cast<float>();
    const allan::BasicCurve<float> c =
        allan::overlapping_avar(x, 1.0, TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase);
    ASSERT_EQ(c.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
        EXPECT_EQ(c[i].n, ref[i].n);
        EXPECT_REL_NEAR(c[i].dev(), ref[i].dev, kFiveDigits);
    }
}

TEST(FloatData, LongFloatRateSeriesAgreesWithDouble) {
    // The accumulator for float data is double (ScalarTraits), so only the input rounding remains.
    const Eigen::VectorXd y = gaussian_white(1 << 20, 9);
    const Eigen::VectorXf yf = y.cast<float>();
    const Curve d = allan::overlapping_avar(yf.cast<double>(), 1.0, TauGrid::octave());
    const allan::BasicCurve<float> f = allan::overlapping_avar(yf, 1.0, TauGrid::octave());
    ASSERT_EQ(d.size(), f.size());
    for (std::size_t i = 0; i < d.size(); ++i) EXPECT_REL_NEAR(f[i].dev(), d[i].dev(), 1e-6);
}

// --- errors ---------------------------------------------------------------------------------------

TEST(Errors, BadInputThrowsInvalidArgument) {
    const Eigen::VectorXd ok = gaussian_white(100, 1);
    EXPECT_THROW(allan::overlapping_avar(Eigen::VectorXd(), 1.0, TauGrid::octave()), allan::invalid_argument);
    EXPECT_THROW(allan::avar(Eigen::VectorXd::Ones(1), 1.0, TauGrid::octave()), allan::invalid_argument);
    EXPECT_THROW(allan::avar(Eigen::VectorXd::Ones(2), 1.0, TauGrid::octave(), DataKind::phase), allan::invalid_argument);
    EXPECT_NO_THROW(allan::avar(Eigen::VectorXd::Ones(2), 1.0, TauGrid::octave()));
    for (double tau0 : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()})
        EXPECT_THROW(allan::overlapping_avar(ok, tau0, TauGrid::octave()), allan::invalid_argument);
    // 100 rate samples: m = 50 still has one term (N_x − 2m = 1, ⌊N/m⌋ − 1 = 1), m = 51 none.
    EXPECT_NO_THROW(allan::overlapping_avar(ok, 1.0, TauGrid::explicit_list({1, 50})));
    EXPECT_NO_THROW(allan::avar(ok, 1.0, TauGrid::explicit_list({1, 50})));
    EXPECT_THROW(allan::overlapping_avar(ok, 1.0, TauGrid::explicit_list({1, 51})), allan::invalid_argument);
    EXPECT_THROW(allan::avar(ok, 1.0, TauGrid::explicit_list({51})), allan::invalid_argument);
    EXPECT_THROW(allan::avar(Eigen::VectorXd::Constant(10, kNaN), 1.0, TauGrid::octave()), allan::invalid_argument);
    Eigen::VectorXd inf = ok;
    inf(7) = -std::numeric_limits<double>::infinity();
    EXPECT_THROW(allan::avar(inf, 1.0, TauGrid::octave()), allan::invalid_argument);
}

TEST(Errors, MessagesSayWhatAndWhere) {
    Eigen::VectorXd inf = gaussian_white(20, 1);
    inf(7) = std::numeric_limits<double>::infinity();
    try {
        allan::avar(inf, 1.0, TauGrid::octave());
        FAIL() << "no exception";
    } catch (const allan::error& e) {
        EXPECT_NE(std::string(e.what()).find("sample 7"), std::string::npos) << e.what();
    }
    try {
        allan::overlapping_avar(inf.head(5), 1.0, TauGrid::explicit_list({9}));
        FAIL() << "no exception";
    } catch (const allan::error& e) {
        EXPECT_NE(std::string(e.what()).find("m = 9"), std::string::npos) << e.what();
    }
}

}  // namespace
