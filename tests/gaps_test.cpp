// The gap policies (curve.hpp GapOptions, docs/design.md §2) and linear filling (gaps.hpp): the tolerant rule
// against its definition evaluated directly (support/brute_force.hpp), against the gap-free series a
// receiver's dropped epochs were cut from, and the strict rule it must reduce to.

#include "support/brute_force.hpp"
#include "support/matchers.hpp"
#include "support/random.hpp"

#include <allan/deviation.hpp>
#include <allan/edf.hpp>
#include <allan/gaps.hpp>
#include <allan/model_spec.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace {

using allan::Curve;
using allan::DataKind;
using allan::GapOptions;
using allan::GapPolicy;
using allan::IntervalOptions;
using allan::Statistic;
using allan::TauGrid;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// A Garmin log's gap pattern: `run` samples missing every `period`, starting at `offset`.
Eigen::VectorXd with_periodic_gaps(Eigen::VectorXd y, std::int64_t period, std::int64_t run, std::int64_t offset) {
    for (std::int64_t k = offset; k + run <= y.size(); k += period)
        for (std::int64_t j = 0; j < run; ++j) y(k + j) = nan;
    return y;
}

const Curve::Point* at_m(const Curve& c, std::int64_t m) {
    for (const auto& p : c)
        if (p.m == m) return &p;
    return nullptr;
}

TEST(TolerantGaps, ThreeMissingEvery900KeepTheCurveOfTheGapFreeSeries) {
    // White + GM, 3 missing every 900 of 22 000: the strict rule stops at m = 256; the tolerant
    // one must reach span/8 and stay within 3 % of the gap-free series to span/20, 10 % to span/5.
    const allan::Model model = allan::parse_model("white(N=0.01) + gm(tc=120, sigma=0.02)");
    const std::int64_t count = 22000;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        SCOPED_TRACE(seed);
        const Eigen::VectorXd full = allan::simulate(model, 1.0, count, seed);
        const Eigen::VectorXd gapped = with_periodic_gaps(full, 900, 3, 450);
        const Curve reference = allan::overlapping_avar(full, 1.0, TauGrid::octave(), DataKind::rate, IntervalOptions::none());
        const Curve strict = allan::overlapping_avar(gapped, 1.0, TauGrid::octave(), DataKind::rate, IntervalOptions::none());
        const Curve tolerant = allan::overlapping_avar(gapped, 1.0, TauGrid::octave(), DataKind::rate,
                                                       IntervalOptions::none(), GapOptions::tolerant());
        EXPECT_LT(strict.points.back().m, 1024);  // what the user saw: the curve cut short
        EXPECT_EQ(tolerant.gap_policy, GapPolicy::tolerant);
        EXPECT_EQ(tolerant.gaps, 3 * (count / 900));
        EXPECT_GE(tolerant.points.back().m, count / 8);
        for (const auto& p : tolerant) {
            const Curve::Point* r = at_m(reference, p.m);
            ASSERT_NE(r, nullptr);
            const double relative = std::abs(p.dev() / r->dev() - 1.0);
            if (p.m <= count / 20) {
                EXPECT_LT(relative, 0.03) << "m = " << p.m;
            } else if (p.m <= count / 5) {
                EXPECT_LT(relative, 0.10) << "m = " << p.m;
            }
        }
    }
}

TEST(TolerantGaps, EveryStatisticMatchesItsDefinitionWithClusterMeansOfValidSamples) {
    // Random isolated gaps and one long run, every statistic, small and large m, two fractions.
    Eigen::VectorXd y = allan::test::gaussian_white(3000, 7);
    std::mt19937_64 bits(11);
    for (int k = 0; k < 60; ++k) y(static_cast<Eigen::Index>(bits() % 3000)) = nan;
    y.segment(1200, 40).setConstant(nan);
    for (double f : {0.9, 0.5}) {
        for (Statistic stat : allan::difference_statistics) {
            for (std::int64_t m : {1, 3, 10, 64, 300, 900}) {
                if (stat == Statistic::hdev || stat == Statistic::ohdev || stat == Statistic::mdev || stat == Statistic::tdev)
                    if (3 * m > 3000) continue;
                SCOPED_TRACE(testing::Message() << allan::to_string(stat) << " f = " << f << " m = " << m);
                const allan::test::BruteForce expected = allan::test::brute_force_rate(stat, y, 2.0, m, f);
                const Curve c = allan::statistic_curve(stat, y, 2.0, TauGrid::explicit_list({m}), DataKind::rate,
                                                       IntervalOptions::none(), GapOptions::tolerant(f),
                                                       allan::BiasCorrection::none);  // the definition has none
                ASSERT_EQ(c.size(), 1u);
                EXPECT_EQ(c[0].n, expected.n);
                EXPECT_REL_NEAR(c[0].avar, expected.var, 1e-9);
            }
        }
    }
}

// Every statistic of y under the strict rule and under `tolerant`: the same points, bit for bit.
void expect_strict_and_tolerant_identical(const Eigen::VectorXd& y, const GapOptions& tolerant) {
    for (Statistic stat : allan::difference_statistics) {
        SCOPED_TRACE(allan::to_string(stat));
        const Curve strict = allan::statistic_curve(stat, y, 1.0, TauGrid::octave(), DataKind::rate);
        const Curve other = allan::statistic_curve(stat, y, 1.0, TauGrid::octave(), DataKind::rate, {}, tolerant);
        ASSERT_EQ(strict.size(), other.size());
        for (std::size_t i = 0; i < strict.size(); ++i) {
            EXPECT_EQ(strict[i].n, other[i].n);
            EXPECT_EQ(strict[i].avar, other[i].avar);
            EXPECT_EQ(strict[i].edf, other[i].edf);
            EXPECT_EQ(strict[i].alpha, other[i].alpha);
        }
    }
}

TEST(TolerantGaps, AFractionOfOneIsTheStrictRule) {
    expect_strict_and_tolerant_identical(with_periodic_gaps(allan::test::gaussian_white(5000, 3), 700, 2, 100),
                                         GapOptions::tolerant(1.0));
}

TEST(TolerantGaps, WithoutGapsNothingChanges) {
    expect_strict_and_tolerant_identical(allan::test::gaussian_white(4000, 5), GapOptions::tolerant());
}

TEST(TolerantGaps, TheEdfCountsTheValidSamplesInTheTermsUsed) {
    // The first 1000 of 5000 samples missing: with f = 0.9 the terms that are used cover samples from
    // 1000 − 0.1m on, of which only those from 1000 are valid, so the EDF is that of a 4000-sample record.
    Eigen::VectorXd y = allan::test::gaussian_white(5000, 9);
    y.head(1000).setConstant(nan);
    for (std::int64_t m : {1, 16, 200}) {
        SCOPED_TRACE(m);
        const Curve c = allan::overlapping_avar(y, 1.0, TauGrid::explicit_list({m}), DataKind::rate,
                                                IntervalOptions::with_alpha(0), GapOptions::tolerant());
        EXPECT_DOUBLE_EQ(c[0].edf, allan::edf_greenhall(0, 2, m, 4001, true, false));
        const Curve gap_free = allan::overlapping_avar(Eigen::VectorXd(y.tail(4000)), 1.0, TauGrid::explicit_list({m}),
                                                       DataKind::rate, IntervalOptions::with_alpha(0));
        EXPECT_DOUBLE_EQ(c[0].edf, gap_free[0].edf);
    }
}

TEST(TolerantGaps, PhaseDataKeepTheStrictRule) {
    const Eigen::VectorXd y = allan::test::gaussian_white(3000, 4);
    Eigen::VectorXd x(3000);  // phase of white FM
    x(0) = 0;
    for (Eigen::Index k = 1; k < x.size(); ++k) x(k) = x(k - 1) + y(k);
    x(1500) = nan;
    const Curve strict = allan::overlapping_avar(x, 1.0, TauGrid::octave(), DataKind::phase);
    const Curve tolerant = allan::overlapping_avar(x, 1.0, TauGrid::octave(), DataKind::phase, {}, GapOptions::tolerant());
    EXPECT_EQ(tolerant.gap_policy, GapPolicy::strict);
    ASSERT_EQ(strict.size(), tolerant.size());
    for (std::size_t i = 0; i < strict.size(); ++i) EXPECT_EQ(strict[i].avar, tolerant[i].avar);
}

TEST(TolerantGaps, AFractionOutsideZeroToOneIsRefused) {
    const Eigen::VectorXd y = with_periodic_gaps(allan::test::gaussian_white(100, 1), 10, 1, 3);
    for (double f : {0.0, -0.5, 1.5, nan})
        EXPECT_THROW(allan::overlapping_avar(y, 1.0, TauGrid::octave(), DataKind::rate, {}, GapOptions::tolerant(f)),
                     allan::invalid_argument);
}

TEST(FillLinear, FillsInnerRunsOnTheLineBetweenTheirEndsAndLeavesTheEnds) {
    Eigen::VectorXd x(9);
    x << nan, 1.0, nan, nan, 4.0, 5.0, nan, 9.0, nan;
    EXPECT_EQ(allan::fill_linear(x), 3);
    EXPECT_TRUE(std::isnan(x(0)));
    EXPECT_DOUBLE_EQ(x(2), 2.0);
    EXPECT_DOUBLE_EQ(x(3), 3.0);
    EXPECT_DOUBLE_EQ(x(6), 7.0);
    EXPECT_TRUE(std::isnan(x(8)));
}

TEST(FillLinear, FilledPhaseOfAConstantFrequencyIsExact) {
    // A line through a gap is exact for a constant frequency: the filled phase gives the AVAR of the
    // gap-free phase, zero up to rounding, at every m.
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(200, 0.0, 199.0) * 1e-9;
    x.segment(50, 7).setConstant(nan);
    EXPECT_EQ(allan::fill_linear(x), 7);
    const Curve c = allan::overlapping_avar(x, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::none());
    for (const auto& p : c) EXPECT_LT(p.dev(), 1e-20);
}

}  // namespace
