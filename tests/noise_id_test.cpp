// Noise identification (noise_id.hpp) on simulated power-law noise of known type, and its fallback.
// Stable32's own α on real data is checked in deviation_test.cpp.

#include <allan/detail/lag1_sums.hpp>
#include <allan/detail/modified_scan.hpp>
#include <allan/noise_id.hpp>
#include <allan/simd.hpp>
#include <allan/parallel.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace {

using allan::DataKind;
using allan::NoiseId;
using allan::NoiseIdMethod;
using namespace allan::test;

Eigen::VectorXd cumulative(const Eigen::VectorXd& v) {
    Eigen::VectorXd s(v.size());
    double total = 0;
    for (Eigen::Index k = 0; k < v.size(); ++k) s(k) = total += v(k);
    return s;
}

struct Simulated {
    const char* name;
    int alpha;
    DataKind kind;
    Eigen::VectorXd (*make)(std::uint64_t seed);
};

constexpr Eigen::Index kLength = 20000;

const Simulated kTypes[] = {
    {"white PM as phase", 2, DataKind::phase, [](std::uint64_t s) { return gaussian_white(kLength, s); }},
    {"white FM as rate", 0, DataKind::rate, [](std::uint64_t s) { return gaussian_white(kLength, s); }},
    {"white FM as phase", 0, DataKind::phase, [](std::uint64_t s) { return cumulative(gaussian_white(kLength, s)); }},
    {"random-walk FM as rate", -2, DataKind::rate, [](std::uint64_t s) { return cumulative(gaussian_white(kLength, s)); }},
    {"random-walk FM as phase", -2, DataKind::phase,
     [](std::uint64_t s) { return cumulative(cumulative(gaussian_white(kLength, s))); }},
};

TEST(NoiseId, Lag1AutocorrelationFindsEachSimulatedType) {
    // At m <= 64 at least 312 points remain: the lag-1 estimate has a standard error under 0.06, far
    // inside the ±0.25 decision band of Riley & Greenhall (2004).
    for (const Simulated& type : kTypes) {
        SCOPED_TRACE(type.name);
        for (std::uint64_t seed = 1; seed <= 10; ++seed) {
            const Eigen::VectorXd data = type.make(seed);
            for (std::int64_t m : {1, 4, 16, 64}) {
                const NoiseId id = allan::identify_noise(data, m, type.kind);
                EXPECT_EQ(id.method, NoiseIdMethod::lag1_acf);
                EXPECT_EQ(id.alpha, type.alpha) << "seed " << seed << ", m = " << m << ", rho = " << id.rho;
            }
        }
    }
}

TEST(NoiseId, DifferencingStopsAtTheLimit) {
    // Random-walk FM as phase needs two differences to reach ρ < 0.25; with a limit of one the method
    // stops there, with ρ near 1/2 (the random walk's r1 → 1).
    const Eigen::VectorXd x = cumulative(cumulative(gaussian_white(kLength, 3)));
    EXPECT_EQ(allan::identify_noise(x, 1, DataKind::phase, 3).differences, 2);
    const NoiseId limited = allan::identify_noise(x, 1, DataKind::phase, 1);
    EXPECT_EQ(limited.differences, 1);
    EXPECT_GT(limited.rho, 0.4);
}

TEST(NoiseId, FewerThanThirtyPointsFallBackToB1) {
    // 24 cluster averages: the B1 ratio decides. It is a noisy statistic at this length, so the check is
    // that the true type is the clear majority over 200 series, for white and random-walk FM.
    for (int alpha : {0, -2}) {
        std::map<int, int> votes;
        for (std::uint64_t seed = 1; seed <= 200; ++seed) {
            const Eigen::VectorXd w = gaussian_white(2400, seed);
            const NoiseId id = allan::identify_noise(alpha == 0 ? w : cumulative(w), 100, DataKind::rate);
            EXPECT_EQ(id.method, NoiseIdMethod::b1_ratio);
            ++votes[id.alpha];
        }
        EXPECT_GT(votes[alpha], 140) << "alpha " << alpha << " found in " << votes[alpha] << " of 200";
    }
}

TEST(NoiseId, BadClusterSizeThrows) {
    const Eigen::VectorXd y = gaussian_white(100, 1);
    EXPECT_THROW(allan::identify_noise(y, 0), allan::invalid_argument);
    EXPECT_THROW(allan::identify_noise(y, 51), allan::invalid_argument);
    EXPECT_NO_THROW(allan::identify_noise(y, 50));
}

// The one-pass lag-1 sums (lag1_sums.hpp) against the two-pass centred autocorrelation of the series
// built point by point, for rate and phase data far from zero, every order and several m.
TEST(NoiseIdLag1Sums, OnePassSumsGiveTheTwoPassAutocorrelation) {
    for (DataKind kind : {DataKind::rate, DataKind::phase}) {
        Eigen::VectorXd data = gaussian_white(20011, 3);
        for (Eigen::Index k = 1; k < data.size(); ++k) data(k) += 0.3 * data(k - 1);  // some correlation
        data.array() += 1e6;  // an offset the shifted sums must not lose digits to
        const auto s = allan::detail::make_phase_series<double>(data, 1.0, kind, allan::GapOptions::strict());
        for (std::int64_t m : {1, 2, 3, 8, 100, 333}) {
            allan::detail::MaskedSeries series = allan::detail::series_at(s, m);
            for (int order = 0; order <= 3; ++order) {
                SCOPED_TRACE(std::string(allan::to_string(kind)) + ", m = " + std::to_string(m) + ", order " + std::to_string(order));
                const double two_pass = allan::detail::lag1_autocorrelation(series);
                const auto sums = allan::detail::lag1_sums(s, {m}, order);
                ASSERT_EQ(sums[0].n, static_cast<std::int64_t>(series.v.size()));
                EXPECT_NEAR(allan::detail::lag1_from_sums(sums[0]), two_pass, 1e-9);
                series = allan::detail::difference(series);
            }
        }
    }
}

// R(n)'s modified sum without prefix arrays (modified_sum_sliding) against the prefix-sum form, at the
// large m where the B1 fallback asks for it.
TEST(NoiseIdLag1Sums, SlidingModifiedSumMatchesThePrefixSumForm) {
    const Eigen::VectorXd data = gaussian_white(100003, 5);
    const auto s = allan::detail::make_phase_series<double>(data, 1.0, DataKind::rate, allan::GapOptions::strict());
    const allan::detail::PrefixSum<double> prefix(s.x.data(), s.points());
    for (std::int64_t m : {1000, 3333, 20000, 33334}) {
        const auto exact = allan::detail::sum_modified(s, prefix, m);
        const auto sliding = allan::detail::modified_sum_sliding(s, m);
        EXPECT_EQ(sliding.n, exact.n);
        EXPECT_NEAR(sliding.sum / exact.sum, 1.0, 1e-12) << "m = " << m;
    }
}

// The fast running sum of R(n) (modified_scan.hpp) against the double-double prefix-sum form, on every SIMD
// path: within its own error bound, the bound small, and an early stop summing exactly the first terms.
TEST(NoiseIdRn, ScanSumIsWithinItsBoundOfThePrefixSumForm) {
    Eigen::VectorXd drifting = gaussian_white(30011, 9);
    for (Eigen::Index k = 0; k < drifting.size(); ++k) drifting(k) += 1e6 + 1e-3 * static_cast<double>(k);
    const std::pair<const char*, Eigen::VectorXd> inputs[] = {{"white", gaussian_white(30011, 7)},
                                                              {"offset and drift", drifting}};
    for (allan::SimdPath path : allan::available_simd_paths()) {
        const allan::ScopedSimdPath scoped(path);
        for (const auto& [name, data] : inputs) {
            for (DataKind kind : {DataKind::rate, DataKind::phase}) {
                const auto s = allan::detail::make_phase_series<double>(data, 1.0, kind, allan::GapOptions::strict());
                const allan::detail::PrefixSum<double> prefix(s.x.data(), s.points());
                for (std::int64_t m : {1, 2, 3, 5, 17, 1000, 1001, 4095, 9000, 10003}) {
                    SCOPED_TRACE(std::string(allan::to_string(path)) + ", " + name + ", " + allan::to_string(kind) +
                                 ", m = " + std::to_string(m));
                    const auto exact = allan::detail::sum_modified(s, prefix, m);
                    const auto scan = allan::detail::modified_scan_sum(s, m);
                    ASSERT_EQ(scan.total, exact.n);
                    ASSERT_TRUE(scan.complete());
                    EXPECT_LE(scan.relative_error, 1e-8);
                    EXPECT_LE(std::abs(scan.sum / exact.sum - 1.0), std::max(scan.relative_error, 1e-15));
                    // Stopped at half the sum: it ends on a block (4096 terms) and holds exactly those terms.
                    const auto part = allan::detail::modified_scan_sum(s, m, 0.5 * exact.sum);
                    if (exact.n <= 4096) continue;
                    ASSERT_LT(part.terms, part.total);
                    EXPECT_EQ(part.terms % 4096, 0);
                    EXPECT_GE(part.sum, 0.5 * exact.sum);
                    double direct = 0;  // Σ_{j<terms} t_j² from the prefix sums
                    for (std::int64_t j = 0; j < part.terms; ++j) {
                        const double t = prefix.range(j + 2 * m, j + 3 * m) - 2.0 * prefix.range(j + m, j + 2 * m) +
                                         prefix.range(j, j + m);
                        direct += t * t;
                    }
                    EXPECT_NEAR(part.sum / direct, 1.0, 1e-10);
                }
            }
        }
    }
}

// The block lower bound of the modified sum (modified_scan.hpp) against the double-double prefix-sum form: never
// above it at any block length, on white, random-walk and offset-and-drift data (which make Q_k large); close to
// it for blocks of one term (Cauchy–Schwarz is then an equality) and for blocks of m/4 on white FM.
TEST(NoiseIdRn, BlockLowerBoundIsBelowTheExactSum) {
    Eigen::VectorXd drifting = gaussian_white(20011, 21);
    for (Eigen::Index k = 0; k < drifting.size(); ++k) drifting(k) += 1e6 + 1e-3 * static_cast<double>(k);
    const std::pair<const char*, Eigen::VectorXd> inputs[] = {{"white", gaussian_white(20011, 19)},
                                                              {"random walk", cumulative(gaussian_white(20011, 23))},
                                                              {"offset and drift", drifting}};
    for (const auto& [name, data] : inputs) {
        for (DataKind kind : {DataKind::rate, DataKind::phase}) {
            const auto s = allan::detail::make_phase_series<double>(data, 1.0, kind, allan::GapOptions::strict());
            const allan::detail::PrefixSum<double> prefix(s.x.data(), s.points());
            const allan::detail::ModifiedSumLowerBound lower(s);
            for (std::int64_t m : {1, 2, 3, 7, 100, 1001, 2500, 4000, 6669}) {
                SCOPED_TRACE(std::string(name) + ", " + allan::to_string(kind) + ", m = " + std::to_string(m));
                const double exact = static_cast<double>(allan::detail::sum_modified(s, prefix, m).sum);
                for (std::int64_t block : {std::int64_t(1), std::int64_t(2), std::max<std::int64_t>(1, m / 4), m, 3 * m + 5})
                    EXPECT_LE(lower(m, block), exact) << "block " << block;
                // Not vacuous: on white data the rounding of Q (~N²·|x| at worst) costs at most ~1e-5 of the sum at
                // blocks of one term, and white FM (white rate data, t smooth over m terms) keeps ~96 % at m/4.
                if (std::string(name) == "white") {
                    EXPECT_GT(lower(m, 1), (1.0 - 1e-4) * exact);
                }
                if (kind == DataKind::rate && std::string(name) == "white" && m >= 100) {
                    EXPECT_GT(lower(m, m / 4), 0.9 * exact);
                }
            }
            EXPECT_EQ(lower(s.points() / 3 + 1, 1), 0.0);  // no terms
        }
    }
}

// The R(n) verdict from the fast sum (with its early stop) is the verdict of the exact sums, wherever the fast
// sum gives one, on every SIMD path, for the five power-law types at every m of the B1 region over many
// seeds; and it gives one at almost every m.
TEST(NoiseIdRn, FastVerdictIsTheExactVerdict) {
    constexpr Eigen::Index n = 6000;
    auto flicker = [](std::uint64_t seed) { return allan::simulate(allan::FlickerNoise{1.0}, 1.0, n, seed); };
    const std::pair<const char*, DataKind> kinds[] = {{"white PM", DataKind::phase}, {"flicker PM", DataKind::phase},
                                                     {"white FM", DataKind::rate}, {"flicker FM", DataKind::rate},
                                                     {"random-walk FM", DataKind::rate}};
    for (allan::SimdPath path : allan::available_simd_paths()) {
        const allan::ScopedSimdPath scoped(path);
        for (const auto& [name, kind] : kinds) {
            const std::string type = name;
            int decided = 0, asked = 0, stopped = 0, by_bound = 0;
            std::map<int, int> verdicts;
            for (std::uint64_t seed = 1; seed <= 8; ++seed) {
                Eigen::VectorXd data = type.find("flicker") == 0 ? flicker(seed) : gaussian_white(n, seed);
                if (type == "random-walk FM") data = cumulative(data);
                const auto s = allan::detail::make_phase_series<double>(data, 1.0, kind, allan::GapOptions::strict());
                allan::detail::NoiseIdContext<double> context(s);
                const allan::detail::ModifiedSumLowerBound lower(s);
                for (std::int64_t m = 1 + static_cast<std::int64_t>(seed % 3); 3 * m < s.points(); m += 3) {
                    if (allan::detail::decimated_values(s, m) >= allan::detail::lag1_min_points ||
                        (s.points() - 1) / m < allan::detail::b1_min_clusters)
                        continue;
                    const auto adev = context.overlapping_avar_terms(m);
                    const int exact = allan::detail::rn_alpha_exact(context, m, adev);
                    const int fast = allan::detail::rn_alpha_fast(s, m, adev);
                    ++asked;
                    if (fast == allan::detail::NoiseIdContext<double>::rn_undecided) continue;
                    ++decided;
                    ++verdicts[exact];
                    const std::int64_t total = s.points() - 3 * m + 1;
                    stopped += allan::detail::modified_scan_sum(s, m, allan::detail::rn_stop_sum(m, total, adev)).complete() ? 0 : 1;
                    ASSERT_EQ(fast, exact) << allan::to_string(path) << ", " << name << ", seed " << seed << ", m = " << m;
                    // With the block lower bound (the all-τ path): the same verdict, most white FM without a scan.
                    const int bounded = allan::detail::rn_alpha_fast(s, m, adev, -1, &lower);
                    if (bounded != allan::detail::NoiseIdContext<double>::rn_undecided) {
                        ASSERT_EQ(bounded, exact) << allan::to_string(path) << ", " << name << ", seed " << seed << ", m = " << m;
                    }
                    by_bound += lower(m, std::max<std::int64_t>(1, m / 4)) >= allan::detail::rn_stop_sum(m, total, adev) ? 1 : 0;
                }
            }
            SCOPED_TRACE(std::string(allan::to_string(path)) + ", " + name);
            if (type == "white FM") {
                EXPECT_GT(stopped, decided / 4);  // the early stop is taken, and agrees
                EXPECT_GE(by_bound, stopped * 9 / 10);  // and the block bound settles nearly all of those
            }
            EXPECT_GE(decided, asked * 99 / 100);
            EXPECT_GT(asked, 2000);
        }
    }
}

// An all-τ curve (thousands of R(n) verdicts on both threads beside the lag-1 pass) is the same at 1 and 2
// threads, bitwise, and every B1 point that R(n) decided agrees with the exact sums' verdict.
TEST(NoiseIdRn, AllTauCurveDoesNotDependOnTheThreadCount) {
    Eigen::VectorXd drifting = gaussian_white(12000, 13);  // white PM on a far offset and a drift
    for (Eigen::Index k = 0; k < drifting.size(); ++k) drifting(k) += 1e7 + 10.0 * static_cast<double>(k);
    for (int input = 0; input < 3; ++input) {
        const DataKind kind = input == 0 ? DataKind::rate : DataKind::phase;
        const Eigen::VectorXd data = input == 2 ? drifting : gaussian_white(12000, 11);
        allan::Curve curves[2];
        for (unsigned threads : {1u, 2u}) {
            const allan::ScopedThreads scoped(threads);
            curves[threads - 1] = allan::overlapping_avar(data, 1.0, allan::TauGrid::all(), kind);
        }
        ASSERT_EQ(curves[0].size(), curves[1].size());
        for (std::size_t i = 0; i < curves[0].size(); ++i) {
            EXPECT_EQ(curves[0][i].alpha, curves[1][i].alpha) << "m = " << curves[0][i].m;
            EXPECT_EQ(curves[0][i].edf, curves[1][i].edf) << "m = " << curves[0][i].m;
        }
        const auto s = allan::detail::make_phase_series<double>(data, 1.0, kind, allan::GapOptions::strict());
        allan::detail::NoiseIdContext<double> exact(s);
        int checked = 0;
        for (const allan::CurvePoint& p : curves[0]) {
            if (p.alpha_method != NoiseIdMethod::b1_ratio || p.alpha < 0) continue;
            allan::detail::TermSum<double> adev;
            if (allan::detail::b1_mu(exact, p.m, true, adev) != -2) continue;
            EXPECT_EQ(p.alpha, allan::detail::rn_alpha_exact(exact, p.m, adev)) << "m = " << p.m;
            ++checked;
        }
        EXPECT_GT(checked, 300) << "input " << input;
    }
}

// The block lower bound made with the phase (Lag1WhileSumming: Q at the multiples of its chunk), which the default
// octave curve of rate data uses for B1's R(n) test at the largest m: wherever it gives a verdict, the verdict of
// the exact sums, for the five types (PM types as rate data: the differences of the phase) at every multiple of the
// chunk in the B1 region, over 8 seeds; and on white FM it settles most of them without a scan.
TEST(NoiseIdRn, BoundMadeWithThePhaseGivesTheExactVerdict) {
    constexpr std::int64_t stride = allan::detail::Lag1Pass<double>::chunk;
    constexpr Eigen::Index n = 20 * stride;
    auto differences = [](const Eigen::VectorXd& x) -> Eigen::VectorXd { return x.tail(x.size() - 1) - x.head(x.size() - 1); };
    const char* types[] = {"white PM", "flicker PM", "white FM", "flicker FM", "random-walk FM"};
    for (const std::string type : types) {
        int decided = 0, asked = 0, by_bound = 0;
        for (std::uint64_t seed = 1; seed <= 8; ++seed) {
            Eigen::VectorXd y = type.find("flicker") == 0 ? allan::simulate(allan::FlickerNoise{1.0}, 1.0, n + 1, seed)
                                                          : gaussian_white(n + 1, seed);
            if (type == "random-walk FM") y = cumulative(y);
            if (type.find("PM") != std::string::npos) y = differences(y);
            allan::detail::Lag1WhileSumming<double> early({1, 2, 4}, allan::detail::lag1_min_points);
            const auto s = allan::detail::make_phase_series<double>(y, 1.0, DataKind::rate, allan::GapOptions::strict(), &early);
            ASSERT_TRUE(early.modified_bound());
            allan::detail::NoiseIdContext<double> context(s);
            for (std::int64_t m = stride; (s.points() - 1) / m >= allan::detail::b1_min_clusters; m += stride) {
                if (allan::detail::decimated_values(s, m) >= allan::detail::lag1_min_points) continue;
                const auto adev = context.overlapping_avar_terms(m);
                const int exact = allan::detail::rn_alpha_exact(context, m, adev);
                const int bounded = allan::detail::rn_alpha_fast(s, m, adev, -1, early.modified_bound().get());
                ++asked;
                if (bounded == allan::detail::NoiseIdContext<double>::rn_undecided) continue;
                ++decided;
                ASSERT_EQ(bounded, exact) << type << ", seed " << seed << ", m = " << m;
                const std::int64_t total = s.points() - 3 * m + 1;
                by_bound += (*early.modified_bound())(m, m / 4) >= allan::detail::rn_stop_sum(m, total, adev) ? 1 : 0;
            }
        }
        SCOPED_TRACE(type);
        EXPECT_EQ(asked, 8 * 4);  // m = 1, 2, 3, 4 chunks
        EXPECT_GE(decided, asked - 1);
        if (type == "white FM") {
            EXPECT_GE(by_bound, asked * 9 / 10);
        }
    }
}

}  // namespace
