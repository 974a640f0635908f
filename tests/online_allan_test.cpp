// OnlineAllan (online_allan.hpp): the exact part against overlapping_avar on the whole series, the
// multi-resolution part unbiased against it over many seeds, its intervals' coverage against the closed
// form of white FM, α against identify_noise, missing samples, and edf_greenhall_strided against the two
// estimators it generalises; the block kernels on every SIMD path against direct sums.

#include "support/matchers.hpp"

#include <allan/edf.hpp>
#include <allan/noise_id.hpp>
#include <allan/detail/online_kernels.hpp>
#include <allan/online_allan.hpp>
#include <allan/simd.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace {

using allan::Curve;
using allan::DataKind;
using allan::IntervalOptions;
using allan::OnlineAllan;
using allan::TauGrid;

Eigen::VectorXd white(std::int64_t n, std::uint64_t seed, double offset = 0.0) {
    Eigen::VectorXd y = allan::simulate(allan::WhiteNoise::from_sample_std(1.0, 1.0), 1.0, n, seed);
    return y.array() + offset;
}

Eigen::VectorXd random_walk(std::int64_t n, std::uint64_t seed) {
    return allan::simulate(allan::RandomWalk::from_increment_std(1.0, 1.0), 1.0, n, seed);
}

Curve stream(const Eigen::VectorXd& y, std::int64_t limit, std::size_t block, DataKind kind = DataKind::rate,
             const TauGrid& grid = TauGrid::octave(), const IntervalOptions& intervals = IntervalOptions::none()) {
    OnlineAllan online(1.0, kind, grid, limit, intervals);
    const auto n = static_cast<std::size_t>(y.size());
    for (std::size_t k = 0; k < n; k += block) online.push(y.data() + k, std::min(block, n - k));
    return online.curve();
}

const allan::CurvePoint* find_m(const Curve& c, std::int64_t m) {
    for (const allan::CurvePoint& p : c)
        if (p.m == m) return &p;
    return nullptr;
}

// Every m <= M of the stream equals overlapping_avar on the whole series (variance to 1e-9, n exactly).
void expect_exact_part(const Curve& online, const Curve& whole, std::int64_t limit) {
    std::size_t compared = 0;
    for (const allan::CurvePoint& p : whole) {
        if (p.m > limit) continue;
        const allan::CurvePoint* q = find_m(online, p.m);
        ASSERT_NE(q, nullptr) << "m = " << p.m;
        EXPECT_REL_NEAR(q->avar, p.avar, 1e-9) << "m = " << p.m;
        EXPECT_EQ(q->n, p.n) << "m = " << p.m;
        ++compared;
    }
    EXPECT_GT(compared, 0u);
}

TEST(OnlineAllan, ExactPartEqualsOverlappingAvarForEveryBlockSize) {
    for (std::int64_t n : {10, 500, 20000, 70001}) {
        const Eigen::VectorXd y = white(n, 11 + static_cast<std::uint64_t>(n), 6.4e6 * (n % 2 == 0 ? 0 : 1));
        const Curve whole = allan::overlapping_avar(y, 1.0, TauGrid::octave(), DataKind::rate, IntervalOptions::none());
        const Curve one = stream(y, 64, 1);
        expect_exact_part(one, whole, 64);
        for (std::size_t block : {7u, 4096u, 100000u}) {
            const Curve other = stream(y, 64, block);
            ASSERT_EQ(other.size(), one.size()) << "block " << block;
            for (std::size_t k = 0; k < one.size(); ++k) {
                EXPECT_EQ(other[k].avar, one[k].avar) << "block " << block << ", m = " << one[k].m;  // bitwise
                EXPECT_EQ(other[k].n, one[k].n);
            }
        }
    }
}

TEST(OnlineAllan, ExactPartWithTheDefaultLimitDecadeGridAndPhaseData) {
    const Eigen::VectorXd y = random_walk(30000, 5);
    expect_exact_part(stream(y, OnlineAllan::default_exact_limit, 4096, DataKind::rate, TauGrid::decade()),
                      allan::overlapping_avar(y, 1.0, TauGrid::decade(), DataKind::rate, IntervalOptions::none()),
                      OnlineAllan::default_exact_limit);
    expect_exact_part(stream(y, 100, 333, DataKind::phase, TauGrid::all()),
                      allan::overlapping_avar(y, 1.0, TauGrid::all(), DataKind::phase, IntervalOptions::none()), 100);
}

TEST(OnlineAllan, EigenPushAndSinglePushAgree) {
    const Eigen::VectorXd y = white(40000, 3);
    OnlineAllan a(1.0, DataKind::rate, TauGrid::octave(), 64, IntervalOptions::none());
    OnlineAllan b(1.0, DataKind::rate, TauGrid::octave(), 64, IntervalOptions::none());
    a.push(y);
    b.push(y.head(12345).array() * 1.0);  // an expression: copied in pieces
    b.push(y.tail(y.size() - 12345));
    OnlineAllan c(1.0, DataKind::rate, TauGrid::octave(), 64, IntervalOptions::none());
    for (Eigen::Index k = 0; k < y.size(); ++k) c.push(y(k));
    const Curve ca = a.curve(), cb = b.curve(), cc = c.curve();
    ASSERT_EQ(ca.size(), cc.size());
    ASSERT_EQ(cb.size(), cc.size());
    for (std::size_t k = 0; k < ca.size(); ++k) {
        EXPECT_EQ(ca[k].avar, cc[k].avar);
        EXPECT_EQ(cb[k].avar, cc[k].avar);
    }
    EXPECT_EQ(a.samples(), 40000);
    // curve() leaves the state as it was: more samples continue the same series.
    a.push(y);
    c.push(y);
    EXPECT_EQ(a.curve()[3].avar, c.curve()[3].avar);
}

// Above M: each strided term has the expectation of the overlapping ones, so stream/exact averages to 1.
void expect_unbiased(bool walk) {
    constexpr std::int64_t n = 200000, limit = 64;
    constexpr int seeds = 50;
    std::vector<double> ratio_sum;
    std::vector<std::int64_t> ms;
    for (int seed = 0; seed < seeds; ++seed) {
        const Eigen::VectorXd y = walk ? random_walk(n, 1000 + seed) : white(n, 1000 + seed);
        const Curve online = stream(y, limit, 65536);
        const Curve whole = allan::overlapping_avar(y, 1.0, TauGrid::octave(), DataKind::rate, IntervalOptions::none());
        std::size_t j = 0;
        for (const allan::CurvePoint& p : whole) {
            if (p.m <= limit) continue;
            const allan::CurvePoint* q = find_m(online, p.m);
            ASSERT_NE(q, nullptr) << p.m;
            EXPECT_EQ(q->n, 1 + (n - 2 * p.m) / (p.m / limit)) << p.m;  // 1 + ⌊(N_x − 1 − 2m)/s⌋, s = m/M
            if (seed == 0) ms.push_back(p.m), ratio_sum.push_back(0);
            ratio_sum[j++] += q->avar / p.avar;
        }
    }
    ASSERT_GE(ms.size(), 10u);
    for (std::size_t j = 0; j < ms.size(); ++j) EXPECT_NEAR(ratio_sum[j] / seeds, 1.0, 0.01) << "m = " << ms[j];
}

TEST(OnlineAllan, AboveTheLimitUnbiasedWhiteFm) { expect_unbiased(false); }
TEST(OnlineAllan, AboveTheLimitUnbiasedRandomWalkFm) { expect_unbiased(true); }

// White FM of unit sample variance: AVAR(m) = 1/m exactly. Over 200 seeds the 68.3 % intervals of every
// m above M cover it at 68.3 % within 3 binomial σ.
TEST(OnlineAllan, IntervalsAboveTheLimitCoverAtTheNominalRate) {
    constexpr std::int64_t n = 100000, limit = 64;
    constexpr int seeds = 200;
    std::vector<int> covered;
    std::vector<std::int64_t> ms;
    for (int seed = 0; seed < seeds; ++seed) {
        const Curve c = stream(white(n, 5000 + seed), limit, 65536, DataKind::rate, TauGrid::octave(), IntervalOptions::at(0.683));
        std::size_t j = 0;
        for (const allan::CurvePoint& p : c) {
            if (p.m <= limit || p.m > n / 8) continue;  // the largest m: too few terms for α to be found by lag-1
            if (seed == 0) ms.push_back(p.m), covered.push_back(0);
            const double truth = std::sqrt(1.0 / static_cast<double>(p.m));
            covered[j++] += p.ci_lo <= truth && truth <= p.ci_hi;
        }
    }
    ASSERT_GE(ms.size(), 5u);
    const double sigma = std::sqrt(0.683 * 0.317 / seeds);
    for (std::size_t j = 0; j < ms.size(); ++j)
        EXPECT_NEAR(covered[j] / double(seeds), 0.683, 3 * sigma) << "m = " << ms[j];
}

// α (and how it was found) at every m where lag-1 applies equals identify_noise on the whole series.
void expect_alpha_as_identify_noise(const Eigen::VectorXd& y, DataKind kind, const std::string& what) {
    const Curve c = stream(y, 64, 5000, kind, TauGrid::octave(), IntervalOptions::at(0.683));
    const std::int64_t points = kind == DataKind::rate ? y.size() + 1 : y.size();
    std::size_t compared = 0;
    for (const allan::CurvePoint& p : c) {
        const std::int64_t series = kind == DataKind::rate ? (points - 1) / p.m : (points - 1) / p.m + 1;
        if (series < 30) {
            EXPECT_EQ(p.alpha_method, allan::NoiseIdMethod::carried) << what << ", m = " << p.m;
            continue;
        }
        const allan::NoiseId id = allan::identify_noise(y, p.m, kind);
        EXPECT_EQ(p.alpha, id.alpha) << what << ", m = " << p.m;
        EXPECT_EQ(p.alpha_method, id.method) << what << ", m = " << p.m;
        ++compared;
    }
    EXPECT_GE(compared, 8u) << what;
}

TEST(OnlineAllan, AlphaEqualsIdentifyNoise) {
    constexpr std::int64_t n = 40000;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        expect_alpha_as_identify_noise(white(n, seed, 3.0), DataKind::rate, "white FM");
        expect_alpha_as_identify_noise(allan::simulate(allan::FlickerNoise::from_coefficient(1.0), 1.0, n, seed),
                                       DataKind::rate, "flicker FM");
        expect_alpha_as_identify_noise(random_walk(n, seed), DataKind::rate, "random-walk FM");
        expect_alpha_as_identify_noise(white(n, seed, 1e3), DataKind::phase, "white PM");
    }
}

// Missing samples: the strict rule of overlapping_avar (terms touching a NaN skipped), α alike.
TEST(OnlineAllan, MissingSamplesFollowTheStrictRule) {
    for (DataKind kind : {DataKind::rate, DataKind::phase}) {
        Eigen::VectorXd y = random_walk(30000, 77);
        if (kind == DataKind::rate) y = white(30000, 78);
        for (Eigen::Index k : {5, 6, 7, 1000, 17000, 17001, 29990}) y(k) = std::numeric_limits<double>::quiet_NaN();
        y.segment(20000, 40).setConstant(std::numeric_limits<double>::quiet_NaN());
        const Curve whole = allan::overlapping_avar(y, 1.0, TauGrid::octave(), kind, IntervalOptions::none());
        const Curve one = stream(y, 64, 1, kind);
        const Curve blocks = stream(y, 64, 4096, kind);
        expect_exact_part(one, whole, 64);
        for (std::size_t k = 0; k < one.size(); ++k) EXPECT_EQ(blocks[k].avar, one[k].avar);
        EXPECT_EQ(one.gaps, 47);
        EXPECT_EQ(one.samples, 30000);
        expect_alpha_as_identify_noise(y, kind, kind == DataKind::rate ? "rate with gaps" : "phase with gaps");
    }
    // A series that starts with missing samples takes its offset from the first valid one.
    Eigen::VectorXd y = white(5000, 9, 100.0);
    y.head(3).setConstant(std::numeric_limits<double>::quiet_NaN());
    expect_exact_part(stream(y, 64, 100), allan::overlapping_avar(y, 1.0, TauGrid::octave(), DataKind::rate, IntervalOptions::none()), 64);
}

// The chain kernel and the lag-1 kernel on every SIMD path against the terms summed one by one in long
// double; and the whole exact part on every path (octave runs of 7 and 6 sizes, decade runs of 3).
TEST(OnlineKernels, ChainAndLag1SumsEqualTheDirectSumsOnEveryPath) {
    const Eigen::VectorXd x = random_walk(40000, 21).array() + 1e3;
    const double* data = x.data();
    for (allan::SimdPath path : allan::available_simd_paths()) {
        allan::ScopedSimdPath scoped(path);
        for (std::int64_t m : {1, 3, 64})
            for (int size = 1; size <= allan::detail::max_chain; ++size)
                for (std::int64_t count : {0, 3, 4, 9, 1001}) {
                    const std::int64_t anchor = (m << size) + 5;  // x[anchor − 2^size·m] is the first point read
                    double sums[allan::detail::max_chain];
                    allan::detail::chain_squared_differences(data + anchor, m, size, count, sums);
                    for (int g = 0; g < size; ++g) {
                        const std::int64_t lag = m << g;
                        long double direct = 0;
                        for (std::int64_t k = anchor; k < anchor + count; ++k) {
                            const long double d = static_cast<long double>(data[k]) - 2.0L * data[k - lag] + data[k - 2 * lag];
                            direct += d * d;
                        }
                        EXPECT_REL_NEAR(sums[g], static_cast<double>(direct), 1e-12)
                            << to_string(path) << " m = " << m << " size " << size << " g " << g << " count " << count;
                    }
                }
        for (int lowest : {0, 1})
            for (std::int64_t count : {5, 8, 9, 10, 11, 30000}) {
                const double shift[3] = {data[3], 0.5, -0.25};
                allan::detail::Lag1Block b;
                allan::detail::lag1_block_sums(data, 4, count, lowest, shift, b);
                for (int q = 0; q < 3; ++q) {
                    long double sum = 0, squares = 0, products = 0;
                    auto w = [&](std::int64_t p) {  // difference of order lowest + q at p, less the shift
                        long double a[5] = {data[p], data[p - 1], data[p - 2], data[p - 3], data[p - 4]};
                        for (int o = 0; o < lowest + q; ++o)
                            for (int k = 0; k + 1 < 5; ++k) a[k] -= a[k + 1];
                        return a[0] - shift[q];
                    };
                    for (std::int64_t p = 4; p < count; ++p) {
                        sum += w(p);
                        squares += w(p) * w(p);
                        products += w(p - 1) * w(p);
                    }
                    const double scale = static_cast<double>(squares);  // the sums' size: a relative bound
                    EXPECT_NEAR(b.sum[q], static_cast<double>(sum), 1e-12 * std::sqrt(scale * static_cast<double>(count))) << lowest << " " << q;
                    EXPECT_REL_NEAR(b.squares[q], scale, 1e-12) << lowest << " " << q << " " << count;
                    EXPECT_NEAR(b.products[q], static_cast<double>(products), 1e-12 * scale) << lowest << " " << q;
                }
            }
        const Eigen::VectorXd y = white(70001, 22, 6.4e6);
        for (const TauGrid& grid : {TauGrid::octave(), TauGrid::decade()}) {
            expect_exact_part(stream(y, OnlineAllan::default_exact_limit, 5000, DataKind::rate, grid),
                              allan::overlapping_avar(y, 1.0, grid, DataKind::rate, IntervalOptions::none()),
                              OnlineAllan::default_exact_limit);
            expect_exact_part(stream(y, OnlineAllan::default_exact_limit, 5000, DataKind::phase, grid),
                              allan::overlapping_avar(y, 1.0, grid, DataKind::phase, IntervalOptions::none()),
                              OnlineAllan::default_exact_limit);
        }
        expect_alpha_as_identify_noise(random_walk(40000, 23), DataKind::rate, std::string("random-walk FM, ") + to_string(path));
    }
}

TEST(OnlineAllan, RefusesBadInput) {
    EXPECT_THROW(OnlineAllan(0.0), allan::invalid_argument);
    EXPECT_THROW(OnlineAllan(1.0, DataKind::rate, TauGrid::octave(), 0), allan::invalid_argument);
    // 4097 is odd and above M: no level holds it.
    EXPECT_THROW(OnlineAllan(1.0, DataKind::rate, TauGrid::explicit_list({2, 4097})), allan::invalid_argument);
    OnlineAllan skip(1.0, DataKind::rate, TauGrid::explicit_list({2, 4097}).skip_out_of_range());
    skip.push(white(100, 1));
    EXPECT_EQ(skip.curve().skipped, (std::vector<std::int64_t>{4097}));
    OnlineAllan a(1.0);
    a.push(1.0);
    EXPECT_THROW(a.curve(), allan::invalid_argument);  // one sample: no term
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(a.push(inf), allan::invalid_argument);
    OnlineAllan listed(1.0, DataKind::rate, TauGrid::explicit_list({1, 1000}));
    listed.push(white(100, 2));
    EXPECT_THROW(listed.curve(), allan::invalid_argument);  // m = 1000 has no term in 100 samples
}

TEST(OnlineAllan, MemoryStaysBounded) {
    OnlineAllan online(1.0, DataKind::rate, TauGrid::octave(), 64, IntervalOptions::none());
    const Eigen::VectorXd y = white(1 << 16, 4);
    for (int k = 0; k < 32; ++k) online.push(y);  // 2^21 samples, 15 levels
    const std::size_t small = online.memory_bytes();
    for (int k = 0; k < 32; ++k) online.push(y);
    EXPECT_LT(online.memory_bytes(), small + 64 * 1024);  // one more level at most
    OnlineAllan big(1.0);
    big.push(y);
    EXPECT_LT(big.memory_bytes(), 4u << 20);
}

// Stride 1 is the overlapping estimator and stride m the non-overlapping one: exactly, for every case of
// the algorithm (J below and above J_max, r above and below d + 1, every α).
TEST(EdfGreenhallStrided, EqualsTheOverlappingAndNonOverlappingCases) {
    for (int d : {2, 3})
        for (int alpha = -2; alpha <= 2; ++alpha)
            for (std::int64_t m : {1, 2, 7, 16, 40, 256, 1000})
                for (std::int64_t n : {3 * m + 1, 4 * m + 3, 10 * m + 5, 100 * m + 17, 5000 * m}) {
                    if (n < 1 + d * m) continue;
                    EXPECT_EQ(allan::edf_greenhall_strided(alpha, d, m, n, 1), allan::edf_greenhall(alpha, d, m, n, true, false))
                        << alpha << " " << d << " " << m << " " << n;
                    EXPECT_EQ(allan::edf_greenhall_strided(alpha, d, m, n, m), allan::edf_greenhall(alpha, d, m, n, false, false))
                        << alpha << " " << d << " " << m << " " << n;
                }
}

// Between the two: fewer terms than the overlapping estimator, more than the non-overlapping one. (The
// direct sums of small S and Table 2's large-M limit differ by up to 0.05 % for random-walk FM, so a
// stride can come out that much above the overlapping value.)
TEST(EdfGreenhallStrided, LiesBetweenAndRefusesBadStrides) {
    for (int alpha = -2; alpha <= 2; ++alpha) {
        const double over = allan::edf_greenhall(alpha, 2, 256, 100000, true, false);
        const double non = allan::edf_greenhall(alpha, 2, 256, 100000, false, false);
        for (std::int64_t s : {2, 4, 16, 64, 128}) {
            const double e = allan::edf_greenhall_strided(alpha, 2, 256, 100000, s);
            EXPECT_LE(e, over * 1.001) << alpha << " stride " << s;
            EXPECT_GT(e, non) << alpha << " stride " << s;
        }
    }
    EXPECT_THROW(allan::edf_greenhall_strided(0, 2, 12, 1000, 5), allan::invalid_argument);
    EXPECT_THROW(allan::edf_greenhall_strided(0, 2, 12, 1000, 0), allan::invalid_argument);
    EXPECT_THROW(allan::edf_greenhall_strided(0, 2, 12, 10, 1), allan::invalid_argument);
}

}  // namespace
