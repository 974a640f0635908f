// The SIMD dispatch (simd.hpp) and the threaded kernels: every path the machine runs, at 1, 2, 3 and 8
// threads, against the portable one-thread curves (1e-12 relative), against the statistics evaluated from
// their definitions (support/brute_force.hpp), and bitwise across thread counts on one path.

#include <allan/detail/phase_series.hpp>
#include <allan/hadamard.hpp>
#include <allan/parallel.hpp>
#include <allan/simd.hpp>
#include <allan/total.hpp>
#include <allan/variance.hpp>

#include "support/brute_force.hpp"
#include "support/matchers.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace {

using allan::Curve;
using allan::SimdPath;
using allan::Statistic;

const unsigned kThreadCounts[] = {1, 2, 3, 8};

// 2^20 + 5 samples: 17 blocks of the mean and cumulative sum, 17 tasks of the term sums, so up to four
// threads take part; the odd length leaves a tail in every vector loop. White noise plus a random walk
// plus an ECEF-sized offset (docs/design.md §2), so that the mean removal and the compensated sums matter.
Eigen::VectorXd series(bool with_gaps) {
    const Eigen::Index n = (Eigen::Index(1) << 20) + 5;
    Eigen::VectorXd y = allan::test::gaussian_white(n, 7);
    const Eigen::VectorXd steps = allan::test::gaussian_white(n, 8, 1e-3);
    double walk = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
        walk += steps(k);
        y(k) += walk + 6.4e6;
    }
    if (with_gaps) {
        for (Eigen::Index k = 1000; k < 1010; ++k) y(k) = NAN;
        for (Eigen::Index k = 500000; k < 500100; ++k) y(k) = NAN;
        y(77) = NAN;
        y(n - 3) = NAN;
    }
    return y;
}

Curve curve_of(Statistic stat, const Eigen::VectorXd& y) {
    const auto none = allan::IntervalOptions::none();
    const auto grid = allan::TauGrid::octave();
    switch (stat) {
        case Statistic::oadev: return allan::overlapping_avar(y, 1.0, grid, allan::DataKind::rate, none);
        case Statistic::adev: return allan::avar(y, 1.0, grid, allan::DataKind::rate, none);
        case Statistic::mdev: return allan::modified_avar(y, 1.0, grid, allan::DataKind::rate, none);
        case Statistic::ohdev: return allan::overlapping_hadamard_var(y, 1.0, grid, allan::DataKind::rate, none);
        case Statistic::totdev:
            return allan::total_var(y, 1.0, grid, allan::DataKind::rate, none, allan::GapOptions::strict(),
                                    allan::BiasCorrection::none);
        default: throw std::logic_error("not in this test");
    }
}

const Statistic kStatistics[] = {Statistic::oadev, Statistic::adev, Statistic::mdev, Statistic::ohdev, Statistic::totdev};

std::string label(SimdPath path, unsigned threads, Statistic stat, bool gaps) {
    return std::string(allan::to_string(path)) + ", " + std::to_string(threads) + " threads, " + allan::to_string(stat) +
           (gaps ? ", gaps" : ", no gaps");
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(SimdDispatch, PortableIsAlwaysAvailableAndListedFirst) {
    const std::vector<SimdPath> paths = allan::available_simd_paths();
    ASSERT_FALSE(paths.empty());
    EXPECT_EQ(paths.front(), SimdPath::portable);
    EXPECT_NE(std::find(paths.begin(), paths.end(), allan::simd_path()), paths.end());
    EXPECT_STREQ(allan::to_string(SimdPath::portable), "portable");
    EXPECT_STREQ(allan::to_string(SimdPath::avx2), "avx2");
    EXPECT_STREQ(allan::to_string(SimdPath::avx512), "avx512");
}

TEST(SimdDispatch, SettingAPathTheMachineLacksThrowsAndKeepsTheSetting) {
    const SimdPath before = allan::simd_path();
    const std::vector<SimdPath> paths = allan::available_simd_paths();
    for (SimdPath p : {SimdPath::portable, SimdPath::avx2, SimdPath::avx512}) {
        if (std::find(paths.begin(), paths.end(), p) != paths.end()) {
            allan::ScopedSimdPath scoped(p);
            EXPECT_EQ(allan::simd_path(), p);
        } else {
            EXPECT_THROW(allan::set_simd_path(p), allan::invalid_argument);
            EXPECT_EQ(allan::simd_path(), before);
        }
    }
    EXPECT_EQ(allan::simd_path(), before);
}

TEST(SimdDispatch, EnvironmentNamesTheInitialPathOrGetsTheBestAvailable) {
    const char* saved = std::getenv("ALLAN_SIMD");
    const std::string previous = saved != nullptr ? saved : "";
    const std::vector<SimdPath> paths = allan::available_simd_paths();
    const SimdPath best = paths.back();
    for (SimdPath p : {SimdPath::portable, SimdPath::avx2, SimdPath::avx512}) {
        ::setenv("ALLAN_SIMD", allan::to_string(p), 1);
        const bool available = std::find(paths.begin(), paths.end(), p) != paths.end();
        EXPECT_EQ(allan::detail::simd_path_from_environment(), available ? p : best) << allan::to_string(p);
    }
    ::setenv("ALLAN_SIMD", "sse9", 1);
    EXPECT_EQ(allan::detail::simd_path_from_environment(), best);
    ::unsetenv("ALLAN_SIMD");
    EXPECT_EQ(allan::detail::simd_path_from_environment(), best);
    if (saved != nullptr) ::setenv("ALLAN_SIMD", previous.c_str(), 1);
}

class SimdPaths : public ::testing::TestWithParam<bool> {};

TEST_P(SimdPaths, EveryPathAndThreadCountAgreesWithPortableAndTheDefinition) {
    const bool gaps = GetParam();
    const Eigen::VectorXd y = series(gaps);
    for (Statistic stat : kStatistics) {
        Curve reference;
        {
            allan::ScopedSimdPath portable(SimdPath::portable);
            allan::ScopedThreads one(1);
            reference = curve_of(stat, y);
        }
        ASSERT_GT(reference.points.size(), 10u);
        // The definition, evaluated directly from cluster means (O(N·m), long double sums).
        for (const auto& p : reference.points) {
            if (p.m != 1 && p.m != 8 && !(p.m == 32 && stat != Statistic::mdev)) continue;
            const allan::test::BruteForce expected = allan::test::brute_force_rate(stat, y, 1.0, p.m);
            EXPECT_EQ(p.n, expected.n) << allan::to_string(stat) << " m = " << p.m;
            EXPECT_REL_NEAR(p.avar, expected.var, 1e-9) << allan::to_string(stat) << " m = " << p.m;
        }
        for (SimdPath path : allan::available_simd_paths()) {
            allan::ScopedSimdPath scoped(path);
            Curve first_count;
            for (unsigned threads : kThreadCounts) {
                allan::ScopedThreads t(threads);
                const Curve c = curve_of(stat, y);
                const std::string what = label(path, threads, stat, gaps);
                ASSERT_EQ(c.points.size(), reference.points.size()) << what;
                for (std::size_t j = 0; j < c.points.size(); ++j) {
                    EXPECT_EQ(c.points[j].m, reference.points[j].m) << what;
                    EXPECT_EQ(c.points[j].n, reference.points[j].n) << what;
                    EXPECT_REL_NEAR(c.points[j].avar, reference.points[j].avar, 1e-12) << what << " m = " << c.points[j].m;
                    if (threads != kThreadCounts[0]) {
                        EXPECT_TRUE(same_bits(c.points[j].avar, first_count.points[j].avar))
                            << what << " m = " << c.points[j].m << ": " << c.points[j].avar << " vs "
                            << first_count.points[j].avar << " at 1 thread";
                    }
                }
                if (threads == kThreadCounts[0]) first_count = c;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Data, SimdPaths, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& data) { return data.param ? "Gaps" : "GapFree"; });

// The phase x_k = Σ_{j<k} (y_j − ȳ), summed in long double.
std::vector<long double> phase_of(const Eigen::VectorXd& y) {
    long double mean = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) mean += y(k);
    mean /= static_cast<long double>(y.size());
    std::vector<long double> x(static_cast<std::size_t>(y.size() + 1), 0.0L);
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        const auto u = static_cast<std::size_t>(k);
        x[u + 1] = x[u] + (y(k) - mean);
    }
    return x;
}

// Σ d² / (norm·m²·n) of the differences d of the given order with lag m over the phase x: the definition
// of the overlapping Allan (order 2, norm 2) and Hadamard (order 3, norm 6) variances at τ0 = 1.
double overlapping_from_phase(const std::vector<long double>& x, std::int64_t m, int order) {
    const auto u = static_cast<std::size_t>(m);
    long double sum = 0;
    std::size_t terms = 0;
    for (std::size_t i = 0; i + static_cast<std::size_t>(order) * u < x.size(); ++i, ++terms) {
        const long double d = order == 2 ? x[i + 2 * u] - 2 * x[i + u] + x[i]
                                         : x[i + 3 * u] - 3 * x[i + 2 * u] + 3 * x[i + u] - x[i];
        sum += d * d;
    }
    return static_cast<double>(sum / ((order == 2 ? 2.0L : 6.0L) * static_cast<long double>(m) * m * terms));
}

TEST(SimdLargeClusters, FarWindowsGatheredInBlocksAgreeWithTheDefinition) {
    // On series beyond 2^18 points the m from N/128 up run on gathered blocks (term_sums.hpp,
    // gathered_sums): octave m (block stride 16384), decade m (stride 10000, not a power of two), and a
    // list whose large m share no common stride (the chunked loop alone).
    const Eigen::VectorXd y = series(false);
    const std::vector<long double> x = phase_of(y);
    const std::vector<std::pair<std::string, allan::TauGrid>> grids = {
        {"octave", allan::TauGrid::octave()},
        {"decade", allan::TauGrid::decade()},
        {"no stride", allan::TauGrid::explicit_list({3, 9000, 9001, 250000})}};
    for (const auto& [name, grid] : grids)
        for (SimdPath path : allan::available_simd_paths())
            for (unsigned threads : {1u, 3u}) {
                allan::ScopedSimdPath scoped(path);
                allan::ScopedThreads t(threads);
                const auto none = allan::IntervalOptions::none();
                const Curve oadev = allan::overlapping_avar(y, 1.0, grid, allan::DataKind::rate, none);
                const Curve ohdev = allan::overlapping_hadamard_var(y, 1.0, grid, allan::DataKind::rate, none);
                for (const auto& [curve, order] : {std::pair{&oadev, 2}, std::pair{&ohdev, 3}})
                    for (const auto& p : curve->points) {
                        if (p.m < 2000 && p.m != 3 && p.m != 1) continue;
                        EXPECT_REL_NEAR(p.avar, overlapping_from_phase(x, p.m, order), 1e-9)
                            << name << ", " << allan::to_string(path) << ", " << threads << " threads, order " << order
                            << ", m = " << p.m;
                    }
            }
}

TEST(SimdPhaseData, EveryPathAgreesWithTheDefinitionOnPhaseData) {
    // Phase data take no cumulative sum: the mean removal and the term kernels alone.
    const Eigen::VectorXd x = series(false) * 1e-9;
    for (SimdPath path : allan::available_simd_paths()) {
        allan::ScopedSimdPath scoped(path);
        for (unsigned threads : {1u, 3u}) {
            allan::ScopedThreads t(threads);
            const Curve c = allan::overlapping_avar(x, 1.0, allan::TauGrid::explicit_list({1, 5, 64, 1000}),
                                                    allan::DataKind::phase, allan::IntervalOptions::none());
            for (const auto& p : c.points) {
                const allan::test::BruteForce expected = allan::test::brute_force_phase(Statistic::oadev, x, 1.0, p.m);
                EXPECT_EQ(p.n, expected.n);
                EXPECT_REL_NEAR(p.avar, expected.var, 1e-9) << allan::to_string(path) << " m = " << p.m;
            }
        }
    }
}

// The mean pass's block totals (phase_series.hpp) are the same on every path, bit for bit, and equal the
// exact sum to a double-double's precision (a long double sum of the same values as the reference).
TEST(SimdBlockTotals, EveryPathGivesTheSameBitsAndTheExactSum) {
    const Eigen::VectorXd y = series(true);
    for (std::int64_t count : {std::int64_t(1), std::int64_t(7), std::int64_t(8), std::int64_t(1003), std::int64_t(65536)}) {
        for (std::int64_t first : {std::int64_t(0), std::int64_t(995), std::int64_t(499990)}) {
            long double exact = 0;
            std::int64_t valid = 0;
            for (std::int64_t k = first; k < first + count; ++k)
                if (!std::isnan(y(k))) exact += static_cast<long double>(y(k)), ++valid;
            std::vector<allan::detail::BlockTotal<double>> totals;
            for (SimdPath path : allan::available_simd_paths()) {
                allan::ScopedSimdPath scoped(path);
                totals.push_back(allan::detail::block_total<double>(y, first, count));
            }
            for (const auto& t : totals) {
                EXPECT_TRUE(same_bits(t.hi, totals[0].hi) && same_bits(t.lo, totals[0].lo)) << first << " + " << count;
                EXPECT_EQ(t.valid, totals[0].valid);
            }
            EXPECT_EQ(totals[0].valid, valid);
            const long double got = static_cast<long double>(totals[0].hi) + static_cast<long double>(totals[0].lo);
            EXPECT_LE(std::abs(static_cast<double>(got - exact)), 1e-15 * std::abs(static_cast<double>(exact)) + 1e-300)
                << first << " + " << count;
        }
    }
}

}  // namespace
