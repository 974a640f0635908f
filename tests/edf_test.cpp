// edf.hpp against Stable32's confidence intervals (tests/data/stable32), against the exact EDF of a
// Gaussian quadratic form computed by brute force from the estimators' filter taps, and against the
// closed form of the non-overlapped Allan variance of white FM.

#include <allan/confidence.hpp>
#include <allan/edf.hpp>
#include <allan/error.hpp>

#include "support/matchers.hpp"
#include "support/reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace allan::test;

// --- Stable32 ---------------------------------------------------------------------------------
//
// Findings (what reproduces Stable32 1.53/1.60):
// * N is the number of PHASE points N_x of the data file (PHASE.DAT 1001, GPS 241218, TIC 55688), and
//   N_x = N + 1 for frequency data (pink_frequency: 10000 samples, N_x = 10001; 10000 also passes).
// * ADEV, OADEV, MDEV, TDEV, HDEV, OHDEV: edf_greenhall with the (d, overlapping, modified) of the
//   table in edf.hpp; TDEV uses the MDEV EDF (the same estimator, scaled).
// * TOTDEV: SP 1065 Table 7 for alpha <= 0 and the Table 5 simple formulas for alpha = 1, 2
//   (edf_totdev); the overlapping-AVAR Greenhall EDF misses the flicker-PM rows (see below).
// * Residuals: every bound matches to 6e-4 except GPS TOTDEV m = 65536 (3.3e-3, see below). For
//   EDF > ~100 Stable32's bounds are systematically ~3e-4 narrower than exact chi-square quantiles
//   give: their implied EDF is 1.2 % larger, by the same factor for Greenhall, Table 5 and Table 7
//   EDFs (e.g. TOTDEV white FM, EDF 1501.5 exactly by Table 7, implies 1521), so the difference is
//   in Stable32's chi-square quantile routine, not in the EDF. Below EDF 100 the factor is ~1.0015.

enum class Stat { adev, oadev, mdev, tdev, hdev, ohdev, totdev };

// Through the Statistic overload, allan::edf, which the curves use: each Stable32 table checks it.
double stable32_edf(Stat stat, int alpha, std::int64_t m, std::int64_t n_phase) {
    switch (stat) {
        case Stat::adev: return allan::edf(allan::Statistic::adev, alpha, m, n_phase);
        case Stat::oadev: return allan::edf(allan::Statistic::oadev, alpha, m, n_phase);
        case Stat::mdev: return allan::edf(allan::Statistic::mdev, alpha, m, n_phase);
        case Stat::tdev: return allan::edf(allan::Statistic::tdev, alpha, m, n_phase);
        case Stat::hdev: return allan::edf(allan::Statistic::hdev, alpha, m, n_phase);
        case Stat::ohdev: return allan::edf(allan::Statistic::ohdev, alpha, m, n_phase);
        case Stat::totdev: return allan::edf(allan::Statistic::totdev, alpha, m, n_phase);
    }
    return 0.0;
}

// N_x of an input file: a phase file's line count, a frequency file's plus one (docs/design.md §2).
std::int64_t phase_points(const std::string& input, bool frequency) {
    const auto n = static_cast<std::int64_t>(load_series(input).size());
    return frequency ? n + 1 : n;
}

// Every row's Min/Max Sigma from chi_square_interval(Sigma, edf(Alpha of the row), 0.683).
void expect_stable32_bounds(const std::string& file, Stat stat, std::int64_t n_phase, double tol) {
    const auto rows = load_stable32("stable32/" + file);
    ASSERT_FALSE(rows.empty());
    for (const Stable32Row& r : rows) {
        SCOPED_TRACE(file + ": m = " + std::to_string(r.m) + ", alpha = " + std::to_string(r.alpha));
        ASSERT_GT(r.lo, 0.0) << "this file has no confidence interval";
        const double edf = stable32_edf(stat, r.alpha, r.m, n_phase);
        const allan::ConfidenceInterval ci = allan::chi_square_interval(r.dev, edf, 0.683);
        EXPECT_REL_NEAR(ci.lo, r.lo, tol);
        EXPECT_REL_NEAR(ci.hi, r.hi, tol);
    }
}

constexpr double kPhaseDatTol = 1e-3;
constexpr double kLargeSetTol = 1e-2;

TEST(EdfStable32PhaseDat, HasThousandAndOnePhasePoints) {
    EXPECT_EQ(phase_points("stable32/PHASE.DAT", false), 1001);
}

TEST(EdfStable32PhaseDat, Adev) { expect_stable32_bounds("phase_dat_adev_octave.txt", Stat::adev, 1001, kPhaseDatTol); }
TEST(EdfStable32PhaseDat, Oadev) {
    expect_stable32_bounds("phase_dat_oadev_octave.txt", Stat::oadev, 1001, kPhaseDatTol);
}
TEST(EdfStable32PhaseDat, Mdev) { expect_stable32_bounds("phase_dat_mdev_octave.txt", Stat::mdev, 1001, kPhaseDatTol); }
TEST(EdfStable32PhaseDat, Tdev) { expect_stable32_bounds("phase_dat_tdev_octave.txt", Stat::tdev, 1001, kPhaseDatTol); }
TEST(EdfStable32PhaseDat, Hdev) { expect_stable32_bounds("phase_dat_hdev_octave.txt", Stat::hdev, 1001, kPhaseDatTol); }
TEST(EdfStable32PhaseDat, Ohdev) {
    expect_stable32_bounds("phase_dat_ohdev_octave.txt", Stat::ohdev, 1001, kPhaseDatTol);
}
TEST(EdfStable32PhaseDat, Totdev) {
    expect_stable32_bounds("phase_dat_totdev_octave.txt", Stat::totdev, 1001, kPhaseDatTol);
}

class EdfStable32Gps : public ::testing::Test {
protected:
    static void SetUpTestSuite() { n_phase_ = phase_points("stable32/gps_1pps_phase_data.txt.gz", false); }
    static std::int64_t n_phase_;
};
std::int64_t EdfStable32Gps::n_phase_ = 0;

TEST_F(EdfStable32Gps, HasTheReferencePointCount) { EXPECT_EQ(n_phase_, 241218); }
TEST_F(EdfStable32Gps, AdevDecade) {
    expect_stable32_bounds("stable32_ADEV_decade.txt", Stat::adev, n_phase_, kLargeSetTol);
}
TEST_F(EdfStable32Gps, Oadev) {
    expect_stable32_bounds("stable32_OADEV_octave.txt", Stat::oadev, n_phase_, kLargeSetTol);
}
TEST_F(EdfStable32Gps, Mdev) { expect_stable32_bounds("stable32_MDEV_octave.txt", Stat::mdev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Gps, Tdev) { expect_stable32_bounds("stable32_TDEV_octave.txt", Stat::tdev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Gps, Hdev) { expect_stable32_bounds("stable32_HDEV_octave.txt", Stat::hdev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Gps, Ohdev) {
    expect_stable32_bounds("stable32_OHDEV_octave.txt", Stat::ohdev, n_phase_, kLargeSetTol);
}
// Worst row m = 65536 (N_x/m = 3.7, flicker PM): Stable32's bounds imply EDF ≈ 43.7 where Table 5
// gives 41.6 (bounds off by −2.1e-3 / +3.3e-3); every other row matches to 6e-4. Cause not established
// (no other SP 1065 or Greenhall EDF gives 43.7: the overlapping-AVAR EDF is 68.4).
TEST_F(EdfStable32Gps, Totdev) {
    expect_stable32_bounds("stable32_TOTDEV_octave.txt", Stat::totdev, n_phase_, kLargeSetTol);
}

TEST_F(EdfStable32Gps, TotdevFlickerPmIsNotTheOverlappingAllanEdf) {
    // The alternative rule for TOTDEV's phase noises, the OADEV EDF, misses Stable32 by more than
    // 1e-2 here (m = 4096, alpha = 1), which is why edf_totdev uses SP 1065 Table 5 instead.
    const auto rows = load_stable32("stable32/stable32_TOTDEV_octave.txt");
    const auto row = std::find_if(rows.begin(), rows.end(), [](const Stable32Row& r) { return r.m == 4096; });
    ASSERT_NE(row, rows.end());
    ASSERT_EQ(row->alpha, 1);
    const auto oadev = allan::chi_square_interval(row->dev, allan::edf_greenhall(1, 2, 4096, n_phase_, true, false));
    EXPECT_GT(std::abs(oadev.hi / row->hi - 1.0), 1e-2);
    const auto table5 = allan::chi_square_interval(row->dev, allan::edf_totdev(1, 4096, n_phase_));
    EXPECT_REL_NEAR(table5.hi, row->hi, 1e-3);
    EXPECT_REL_NEAR(table5.lo, row->lo, 1e-3);
}

class EdfStable32Tic : public ::testing::Test {
protected:
    static void SetUpTestSuite() { n_phase_ = phase_points("stable32/tic_phase.txt.gz", false); }
    static std::int64_t n_phase_;
};
std::int64_t EdfStable32Tic::n_phase_ = 0;

// tic_adev.txt is an all-tau file without confidence intervals: nothing to compare.
TEST_F(EdfStable32Tic, HasTheReferencePointCount) { EXPECT_EQ(n_phase_, 55688); }
TEST_F(EdfStable32Tic, Oadev) { expect_stable32_bounds("tic_oadev.txt", Stat::oadev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Tic, Mdev) { expect_stable32_bounds("tic_mdev.txt", Stat::mdev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Tic, Tdev) { expect_stable32_bounds("tic_tdev.txt", Stat::tdev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Tic, Hdev) { expect_stable32_bounds("tic_hdev.txt", Stat::hdev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Tic, Ohdev) { expect_stable32_bounds("tic_ohdev.txt", Stat::ohdev, n_phase_, kLargeSetTol); }
TEST_F(EdfStable32Tic, Totdev) { expect_stable32_bounds("tic_totdev.txt", Stat::totdev, n_phase_, kLargeSetTol); }

TEST(EdfStable32Pink, FrequencyDataOadev) {
    // 10000 frequency samples at tau0 = 42 s: N_x = 10001 phase points.
    const std::int64_t n_phase = phase_points("stable32/pink_frequency.txt", true);
    EXPECT_EQ(n_phase, 10001);
    expect_stable32_bounds("pink_s32_oadev_octave.txt", Stat::oadev, n_phase, kLargeSetTol);
}

// --- Exact EDF of a quadratic form, by brute force ------------------------------------------------
//
// An estimator V = (1/M) Σ_i z_i², z_i = Σ_k w_k u_{s_i + k} with u iid Gaussian and s_i = i·stride,
// has edf = 2E[V]²/Var[V] = (Σ_i c_ii)² / Σ_ij c_ij², c_ij = cov(z_i, z_j) (the definition of the
// EDF of a Gaussian quadratic form). Computed here from the taps w alone, with none of edf.hpp's machinery.

double brute_force_edf(const std::vector<double>& w, std::int64_t stride, std::int64_t M) {
    const auto L = static_cast<std::int64_t>(w.size());
    auto cov = [&](std::int64_t lag) {
        double c = 0.0;
        for (std::int64_t k = 0; k + lag < L; ++k)
            c += w[static_cast<std::size_t>(k)] * w[static_cast<std::size_t>(k + lag)];
        return c;
    };
    const double c0 = cov(0);
    double sum = static_cast<double>(M) * c0 * c0;
    for (std::int64_t j = 1; j < M && j * stride < L; ++j) {
        const double c = cov(j * stride);
        sum += 2.0 * static_cast<double>(M - j) * c * c;
    }
    const double trace = static_cast<double>(M) * c0;
    return trace * trace / sum;
}

// Taps on phase samples x: the d-th difference at lag m, (−1)^k C(d, k) at k·m.
std::vector<double> difference_taps(int d, std::int64_t m) {
    std::vector<double> w(static_cast<std::size_t>(d * m + 1), 0.0);
    double c = 1.0;
    for (int k = 0; k <= d; ++k) {
        w[static_cast<std::size_t>(k * m)] = (k % 2 == 0 ? 1.0 : -1.0) * c;
        c = c * (d - k) / (k + 1);
    }
    return w;
}

// Taps on phase samples x of MVAR: the second difference at lag m of the m-point phase average.
std::vector<double> modified_taps(std::int64_t m) {
    const std::vector<double> d2 = difference_taps(2, m);
    std::vector<double> w(static_cast<std::size_t>(3 * m), 0.0);
    for (std::size_t i = 0; i < d2.size(); ++i)
        for (std::int64_t k = 0; k < m; ++k) w[i + static_cast<std::size_t>(k)] += d2[i] / static_cast<double>(m);
    return w;
}

// Taps on frequency samples y (white FM): x_{i+jm} differences as sums of m-sample blocks of y.
std::vector<double> frequency_block_taps(int d, std::int64_t m) {
    // d = 2: (−1, +1) blocks; d = 3: (+1, −2, +1) blocks — the (d−1)-th difference of block sums.
    const std::vector<double> coef = d == 2 ? std::vector<double>{-1.0, 1.0} : std::vector<double>{1.0, -2.0, 1.0};
    std::vector<double> w;
    for (double c : coef) w.insert(w.end(), static_cast<std::size_t>(m), c);
    return w;
}

struct Shape {
    int d;
    bool overlapping;
    bool modified;
};

// Number of terms of each estimator from N_x phase points (docs/design.md §2: n of Stable32's "#").
std::int64_t terms(const Shape& s, std::int64_t m, std::int64_t n_phase) {
    if (s.modified) return n_phase - 3 * m + 1;
    if (s.overlapping) return n_phase - s.d * m;
    return (n_phase - 1) / m - (s.d - 1);
}

TEST(EdfClosedForm, WhitePmMatchesTheExactQuadraticFormEdf) {
    // For white PM Greenhall's model is iid phase samples exactly, so its direct sums (J <= J_max) and
    // Case 4 must equal the brute-force EDF to rounding.
    const Shape shapes[] = {{2, false, false}, {2, true, false}, {2, true, true}, {3, false, false}, {3, true, false}};
    for (const Shape& s : shapes) {
        for (std::int64_t n_phase : {25, 200, 1001}) {
            for (std::int64_t m : {1, 2, 3, 5, 8, 20, 33, 64}) {
                const std::int64_t M = terms(s, m, n_phase);
                if (M < 1) continue;
                const std::int64_t J = std::min<std::int64_t>(M, (s.d + 1) * (s.overlapping ? m : 1));
                if (s.modified && J > 100) continue;  // the Table 1 regime: tested below
                SCOPED_TRACE("d = " + std::to_string(s.d) + (s.overlapping ? " overlapping" : "") +
                             (s.modified ? " modified" : "") + ", N_x = " + std::to_string(n_phase) +
                             ", m = " + std::to_string(m));
                const std::vector<double> w = s.modified ? modified_taps(m) : difference_taps(s.d, m);
                const double exact = brute_force_edf(w, s.overlapping ? 1 : m, M);
                EXPECT_REL_NEAR(allan::edf_greenhall(2, s.d, m, n_phase, s.overlapping, s.modified), exact, 1e-9);
            }
        }
    }
}

TEST(EdfClosedForm, WhitePmModifiedLargeMTableOneIsCloseToExact) {
    // Case 1.2 (J > J_max, r >= d + 1): the Table 1 limit (7/9, 1/2) against the exact EDF, to the
    // accuracy of a large-m expansion (observed 9e-4 at m = 40, 2e-4 at m = 100).
    for (std::int64_t m : {40, 64, 100}) {
        const std::int64_t n_phase = 40 * m;
        const double exact = brute_force_edf(modified_taps(m), 1, n_phase - 3 * m + 1);
        SCOPED_TRACE("m = " + std::to_string(m));
        EXPECT_REL_NEAR(allan::edf_greenhall(2, 2, m, n_phase, true, true), exact, 2e-3);
    }
}

TEST(EdfClosedForm, WhiteFmOverlappingLargeMTableTwoIsCloseToExact) {
    // Case 2.2 (Table 2, a0 = 2/3, a1 = 1/3 for d = 2; 7/9, 1/2 for d = 3) against the exact EDF of
    // iid frequency samples (observed 6e-4 at m = 50, 4e-5 at m = 200). At small m Greenhall's white FM
    // is not iid frequency samples (ADEV, m = 1, N_x = 1001: 782 against 666), and Stable32 follows
    // Greenhall there (PHASE.DAT rows above).
    for (int d : {2, 3}) {
        for (std::int64_t m : {50, 100, 200}) {
            const std::int64_t n_phase = 30 * m + 1;
            const double exact = brute_force_edf(frequency_block_taps(d, m), 1, n_phase - d * m);
            SCOPED_TRACE("d = " + std::to_string(d) + ", m = " + std::to_string(m));
            EXPECT_REL_NEAR(allan::edf_greenhall(0, d, m, n_phase, true, false), exact, 2e-3);
        }
    }
}

TEST(EdfClosedForm, ShortRecordsRescaledSumsAreCloseToExact) {
    // Cases 1.3 and 2.3 (J > J_max but r = M/S < d + 1): the sum rescaled to J_max terms against the
    // exact EDF, white PM modified and white FM overlapping (observed <= 7e-4).
    for (std::int64_t m : {50, 100, 400}) {
        for (double records : {4.0, 5.0, 5.9}) {  // MVAR: r = N_x/m − 3 + 1/m
            const auto n_phase = static_cast<std::int64_t>(records * static_cast<double>(m));
            const std::int64_t M = n_phase - 3 * m + 1;
            if (M <= 100) continue;
            SCOPED_TRACE("MVAR m = " + std::to_string(m) + ", N_x = " + std::to_string(n_phase));
            const double exact = brute_force_edf(modified_taps(m), 1, M);
            EXPECT_REL_NEAR(allan::edf_greenhall(2, 2, m, n_phase, true, true), exact, 1.5e-3);
        }
        for (double records : {3.5, 4.0, 4.9}) {  // OAVAR: r = N_x/m − 2
            const auto n_phase = static_cast<std::int64_t>(records * static_cast<double>(m)) + 1;
            const std::int64_t M = n_phase - 2 * m;
            if (M <= 100) continue;
            SCOPED_TRACE("OAVAR m = " + std::to_string(m) + ", N_x = " + std::to_string(n_phase));
            const double exact = brute_force_edf(frequency_block_taps(2, m), 1, M);
            EXPECT_REL_NEAR(allan::edf_greenhall(0, 2, m, n_phase, true, false), exact, 1.5e-3);
        }
    }
}

TEST(EdfClosedForm, FlickerPmTableThreeIsCloseToTheUncappedSum) {
    // Case 3 (unmodified, flicker PM) past J_max uses Table 3's fit b0 + b1·ln m of sz(0, m, 1, d); the
    // exact EDF is the direct sum (eqs. 10 and 13) with no J_max cap. Agreement improves with m (observed
    // 1.5e-2 at m = 50, 2.4e-3 at m = 400 for r ≈ 28; <= 2.2e-2 for r < 3).
    namespace gh = allan::detail::greenhall;
    for (std::int64_t m : {50, 100, 400}) {
        for (double records : {3.5, 4.9, 30.0}) {
            const std::int64_t n_phase = static_cast<std::int64_t>(records * static_cast<double>(m)) + 1;
            const std::int64_t M = n_phase - 2 * m;
            const double md = static_cast<double>(m);
            const double z0 = gh::sz(0.0, md, 1, 2);
            const double exact = static_cast<double>(M) * z0 * z0 /
                                 gh::basic_sum(std::min<std::int64_t>(M, 3 * m), static_cast<double>(M), md, md, 1, 2);
            SCOPED_TRACE("m = " + std::to_string(m) + ", N_x = " + std::to_string(n_phase));
            EXPECT_REL_NEAR(allan::edf_greenhall(1, 2, m, n_phase, true, false), exact, 3e-2);
        }
    }
}

TEST(EdfClosedForm, NonOverlappedAllanWhiteFmIsTwoMSquaredOverThreeMMinusOne) {
    // Consecutive differences of iid cluster means have lag-1 correlation −1/2 and none beyond, so with
    // M terms edf = M / (1 + 2(1 − 1/M)/4) = 2M²/(3M − 1) (→ 2M/3). Greenhall's Case 2 gives exactly this
    // when m(d+1) > J_max (m' = ∞), e.g. Stable32's GPS ADEV row m = 40000 (M = 5, edf = 25/7).
    for (std::int64_t m : {34, 100, 1000, 40000}) {
        for (std::int64_t M : {1, 2, 5, 50, 997}) {
            const std::int64_t n_phase = (M + 1) * m + 1 + (m / 2);  // a partial cluster left over
            ASSERT_EQ(terms({2, false, false}, m, n_phase), M);
            const double Md = static_cast<double>(M);
            SCOPED_TRACE("m = " + std::to_string(m) + ", M = " + std::to_string(M));
            EXPECT_REL_NEAR(allan::edf_greenhall(0, 2, m, n_phase, false, false), 2.0 * Md * Md / (3.0 * Md - 1.0), 1e-12);
        }
    }
}

TEST(EdfClosedForm, NonOverlappedHadamardWhiteFmFromLagCorrelations) {
    // Second differences of iid cluster means: ρ1 = −2/3, ρ2 = 1/6.
    for (std::int64_t m : {34, 500}) {
        for (std::int64_t M : {1, 2, 3, 40}) {
            const std::int64_t n_phase = (M + 2) * m + 1;
            ASSERT_EQ(terms({3, false, false}, m, n_phase), M);
            const double Md = static_cast<double>(M);
            const double sum = 1.0 + 2.0 * std::max(0.0, 1.0 - 1.0 / Md) * (4.0 / 9.0) +
                               2.0 * std::max(0.0, 1.0 - 2.0 / Md) * (1.0 / 36.0);
            SCOPED_TRACE("m = " + std::to_string(m) + ", M = " + std::to_string(M));
            EXPECT_REL_NEAR(allan::edf_greenhall(0, 3, m, n_phase, false, false), Md / sum, 1e-12);
        }
    }
}

TEST(EdfClosedForm, TotdevTableSevenIsLinearInRecordLength) {
    // SP 1065 Table 7: edf = b·N/m − c.
    EXPECT_DOUBLE_EQ(allan::edf_totdev(0, 10, 1001), 1.5 * 100.1);
    EXPECT_DOUBLE_EQ(allan::edf_totdev(-1, 10, 1001), 1.17 * 100.1 - 0.22);
    EXPECT_DOUBLE_EQ(allan::edf_totdev(-2, 10, 1001), 0.93 * 100.1 - 0.36);
}

TEST(EdfGreenhall, EdfFallsAsClustersGrowAndOverlapHelps) {
    for (int alpha = -2; alpha <= 2; ++alpha) {
        double previous = std::numeric_limits<double>::infinity();
        for (std::int64_t m = 1; m <= 256; m *= 2) {
            SCOPED_TRACE("alpha = " + std::to_string(alpha) + ", m = " + std::to_string(m));
            const double adev = allan::edf_greenhall(alpha, 2, m, 10001, false, false);
            const double oadev = allan::edf_greenhall(alpha, 2, m, 10001, true, false);
            EXPECT_GT(adev, 0.0);
            EXPECT_GE(oadev, adev * (1.0 - 1e-12));
            EXPECT_LT(oadev, previous);
            previous = oadev;
        }
    }
}

// --- Arguments ---------------------------------------------------------------------------------

TEST(EdfArguments, GreenhallRejectsBadArguments) {
    EXPECT_THROW(allan::edf_greenhall(3, 2, 1, 1000, true, false), allan::invalid_argument);
    EXPECT_THROW(allan::edf_greenhall(-3, 2, 1, 1000, true, false), allan::invalid_argument);
    EXPECT_THROW(allan::edf_greenhall(0, 1, 1, 1000, true, false), allan::invalid_argument);
    EXPECT_THROW(allan::edf_greenhall(0, 4, 1, 1000, true, false), allan::invalid_argument);
    EXPECT_THROW(allan::edf_greenhall(0, 2, 0, 1000, true, false), allan::invalid_argument);
    EXPECT_THROW(allan::edf_greenhall(0, 2, -4, 1000, true, false), allan::invalid_argument);
    // L = 1 + 2m unmodified, 3m modified, 1 + 3m Hadamard: one point fewer than L is too few.
    EXPECT_THROW(allan::edf_greenhall(0, 2, 10, 20, true, false), allan::invalid_argument);
    EXPECT_NO_THROW(allan::edf_greenhall(0, 2, 10, 21, true, false));
    EXPECT_THROW(allan::edf_greenhall(0, 2, 10, 29, true, true), allan::invalid_argument);
    EXPECT_NO_THROW(allan::edf_greenhall(0, 2, 10, 30, true, true));
    EXPECT_THROW(allan::edf_greenhall(0, 3, 10, 30, false, false), allan::invalid_argument);
    EXPECT_NO_THROW(allan::edf_greenhall(0, 3, 10, 31, false, false));
    try {
        allan::edf_greenhall(5, 2, 1, 1000, true, false);
        FAIL() << "no exception";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("alpha = 5"), std::string::npos) << e.what();
    }
}

TEST(EdfArguments, TheStatisticOverloadRefusesStatisticsWithoutSuchAnEdf) {
    for (allan::Statistic stat : {allan::Statistic::theo1, allan::Statistic::theoh, allan::Statistic::mtie, allan::Statistic::tierms})
        EXPECT_THROW(allan::edf(stat, 0, 4, 1001), allan::invalid_argument) << allan::to_string(stat);
    // The same argument checks as the function it calls.
    EXPECT_THROW(allan::edf(allan::Statistic::oadev, 3, 4, 1001), allan::invalid_argument);
}

TEST(EdfArguments, TotdevRejectsBadArguments) {
    EXPECT_THROW(allan::edf_totdev(3, 1, 1000), allan::invalid_argument);
    EXPECT_THROW(allan::edf_totdev(-3, 1, 1000), allan::invalid_argument);
    EXPECT_THROW(allan::edf_totdev(0, 0, 1000), allan::invalid_argument);
    EXPECT_THROW(allan::edf_totdev(0, 10, 20), allan::invalid_argument);
    EXPECT_NO_THROW(allan::edf_totdev(0, 10, 21));
    for (int alpha = -2; alpha <= 2; ++alpha) EXPECT_GE(allan::edf_totdev(alpha, 10, 21), 1.0 - 1e-12);
}

}  // namespace
