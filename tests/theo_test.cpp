// Thêo1, ThêoBR and ThêoH (theo.hpp) against Stable32's PHASE.DAT tables and the NBS14 values, a literal
// evaluation of SP 1065 eq. 29 (with its δ indices as printed), the fast form against the direct sum, closed
// forms of the white-noise expectations, a simulation of the EDF, and ThêoH against its definition.

#include <allan/theo.hpp>

#include <allan/deviation.hpp>
#include <allan/detail/theo1_sums.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"
#include "support/random.hpp"
#include "support/reference.hpp"
#include "support/stable32.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace {

using allan::BiasCorrection;
using allan::Curve;
using allan::DataKind;
using allan::IntervalOptions;
using allan::TauGrid;
using namespace allan::test;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd phase_dat() { return load_series("stable32/PHASE.DAT"); }

// Stable32's Thêo1 tables print "#" to 5 significant digits too (1.0246e+05 for 102459): n must round to it.
double five_digits(double v) {
    const double scale = std::pow(10.0, std::floor(std::log10(std::abs(v))) - 4);
    return std::round(v / scale) * scale;
}

void expect_matches_theo1_table(const Curve& c, const std::vector<Stable32Row>& ref) {
    ASSERT_EQ(c.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
        SCOPED_TRACE("m = " + std::to_string(ref[i].m));
        EXPECT_EQ(c[i].m, ref[i].m);
        EXPECT_REL_NEAR(c[i].tau, ref[i].tau, 1e-4);
        EXPECT_EQ(c[i].n, (1001 - c[i].m) * c[i].m / 2);
        EXPECT_EQ(five_digits(static_cast<double>(c[i].n)), static_cast<double>(ref[i].n));
        EXPECT_REL_NEAR(c[i].dev(), ref[i].dev, kFiveDigits);
    }
}

// x_k = Σ_{j<k} y_j, x_0 = 0.
Eigen::VectorXd cumulative(const Eigen::VectorXd& y) {
    Eigen::VectorXd x(y.size() + 1);
    x(0) = 0;
    for (Eigen::Index i = 0; i < y.size(); ++i) x(i + 1) = x(i) + y(i);
    return x;
}

// SP 1065 eq. 29 as printed, 0-based i, with NaN propagating: each δ is averaged over its finite terms
// (the strict gap rule), T = Σ_δ mean_δ/(m/2 − δ), Thêo1 = T/(0.75 (mτ0)²); n = finite terms.
struct Literal {
    double var = 0;
    std::int64_t n = 0;
};
Literal literal_theo1(const Eigen::VectorXd& x, std::int64_t m, double tau0) {
    const std::int64_t nx = x.size(), h = m / 2;
    long double total = 0;
    Literal r;
    for (std::int64_t delta = 0; delta < h; ++delta) {
        long double sum = 0;
        std::int64_t count = 0;
        for (std::int64_t i = 0; i < nx - m; ++i) {
            const double b = (x(i) - x(i - delta + h)) + (x(i + m) - x(i + delta + h));
            if (std::isnan(b)) continue;
            sum += static_cast<long double>(b) * b;
            ++count;
        }
        total += sum / count / (h - delta);
        r.n += count;
    }
    r.var = static_cast<double>(total / (0.75L * m * m * tau0 * tau0));
    return r;
}

// --- Stable32 PHASE.DAT (phase, τ0 = 1, 1001 points) ---------------------------------------------

TEST(Theo1Stable32, PhaseDatAlpha0EveryRow) {
    // Stable32 with the noise type set to white FM: no bias factor (theo1_bias(0, m) = 1).
    const auto ref = load_stable32("stable32/phase_dat_theo1_alpha0.txt");
    const Curve c = allan::theo1(phase_dat(), 1.0, TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase,
                                 IntervalOptions::with_alpha(0));
    expect_matches_theo1_table(c, ref);
    for (const auto& p : c) EXPECT_EQ(p.bias, 1.0);
}

TEST(Theo1Stable32, PhaseDatAlpha0Decade) {
    const auto ref = load_stable32("stable32/phase_dat_theo1_alpha0_decade.txt");
    const Curve c = allan::theo1(phase_dat(), 1.0, TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase,
                                 IntervalOptions::none(), allan::GapOptions::strict(), BiasCorrection::none);
    expect_matches_theo1_table(c, ref);
}

TEST(Theo1Stable32, PhaseDatAutomaticIsThetaBr) {
    // Stable32's Thêo1 with the noise type automatic is ThêoBR: one ratio for every τ (the table over the
    // α = 0 one is 0.6028 at every row), and the run's noise type read off it is its Alpha column.
    const auto ref = load_stable32("stable32/phase_dat_theo1.txt");
    const Curve c = allan::theo_br(phase_dat(), 1.0, TauGrid::explicit_list(cluster_sizes_of(ref)), DataKind::phase,
                                   IntervalOptions::none());
    expect_matches_theo1_table(c, ref);
    EXPECT_EQ(c.bias_correction, BiasCorrection::stable32);
    for (std::size_t i = 0; i < c.size(); ++i) {
        EXPECT_EQ(c[i].bias, c[0].bias);
        EXPECT_EQ(allan::theo_br_alpha(1.0 / c[i].bias), ref[i].alpha);
    }
}

TEST(Theo1Stable32, RateInputMatchesPhase) {
    // PHASE.DAT is [0, cumsum(y − ȳ)] of the NBS14 1000-point frequency set (to 1e-13).
    const TauGrid grid = TauGrid::explicit_list({2, 10, 64, 500, 1000});
    const Curve phase = allan::theo1(phase_dat(), 1.0, grid, DataKind::phase, IntervalOptions::none(),
                                     allan::GapOptions::strict(), BiasCorrection::none);
    const Curve rate = allan::theo1(load_series("stable32/nbs14_1000point_freq.txt"), 1.0, grid, DataKind::rate,
                                    IntervalOptions::none(), allan::GapOptions::strict(), BiasCorrection::none);
    ASSERT_EQ(phase.size(), rate.size());
    for (std::size_t i = 0; i < phase.size(); ++i) {
        EXPECT_EQ(phase[i].n, rate[i].n);
        EXPECT_REL_NEAR(rate[i].avar, phase[i].avar, 1e-10);
    }
}

TEST(Theo1Nbs14, PublishedThousandPointValues) {
    // nbs14_1000point_reference.csv, row theo1: Stable32 Thêo1 at m = 10, 100, 1000, no bias correction.
    const std::vector<std::int64_t> m = {10, 100, 1000};
    const double dev[] = {1.0757e-01, 3.1789e-02, 5.0524e-03};
    const Curve c = allan::theo1(load_series("stable32/nbs14_1000point_freq.txt"), 1.0, TauGrid::explicit_list(m),
                                 DataKind::rate, IntervalOptions::none(), allan::GapOptions::strict(), BiasCorrection::none);
    ASSERT_EQ(c.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(c[i].m, m[i]);
        EXPECT_DOUBLE_EQ(c[i].tau, 0.75 * static_cast<double>(m[i]));
        EXPECT_EQ(c[i].n, (1001 - m[i]) * m[i] / 2);
        EXPECT_REL_NEAR(c[i].dev(), dev[i], kFiveDigits);
    }
}

// --- The definition, the fast form ---------------------------------------------------------------

TEST(Theo1Definition, LiteralSumEveryPath) {
    const Eigen::VectorXd w = gaussian_white(3001, 11), y = gaussian_white(3000, 12);
    Eigen::VectorXd x = cumulative(y) + 3.0 * w;
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 1e3 + 0.25 * static_cast<double>(i);
    // Small m (direct), mid m (fast form), m >= 2N/3 (direct again), the largest m = N_x − 1.
    const std::vector<std::int64_t> ms = {2, 4, 16, 64, 256, 1024, 1998, 2500, 3000};
    const Curve c = allan::theo1(x, 0.5, TauGrid::explicit_list(ms), DataKind::phase, IntervalOptions::none(),
                                 allan::GapOptions::strict(), BiasCorrection::none);
    ASSERT_EQ(c.size(), ms.size());
    for (std::size_t j = 0; j < ms.size(); ++j) {
        SCOPED_TRACE("m = " + std::to_string(ms[j]));
        const Literal ref = literal_theo1(x, ms[j], 0.5);
        EXPECT_EQ(c[j].n, ref.n);
        EXPECT_EQ(c[j].n, (3001 - ms[j]) * ms[j] / 2);
        EXPECT_DOUBLE_EQ(c[j].tau, 0.75 * 0.5 * static_cast<double>(ms[j]));
        EXPECT_REL_NEAR(c[j].avar, ref.var, 1e-10);
    }
}

TEST(Theo1Definition, StrictGapsPhaseAndRate) {
    Eigen::VectorXd y = gaussian_white(800, 21);
    Eigen::VectorXd x = cumulative(y) + gaussian_white(801, 22);
    for (Eigen::Index i : {5, 6, 7, 300, 301, 640}) x(i) = kNaN;
    const std::vector<std::int64_t> ms = {2, 8, 40, 200, 600};
    const Curve c = allan::theo1(x, 1.0, TauGrid::explicit_list(ms), DataKind::phase, IntervalOptions::none(),
                                 allan::GapOptions::tolerant(), BiasCorrection::none);
    EXPECT_EQ(c.gap_policy, allan::GapPolicy::strict);  // tolerant is answered by the strict rule
    ASSERT_EQ(c.size(), ms.size());
    for (std::size_t j = 0; j < ms.size(); ++j) {
        const Literal ref = literal_theo1(x, ms[j], 1.0);
        EXPECT_EQ(c[j].n, ref.n);
        EXPECT_REL_NEAR(c[j].avar, ref.var, 1e-11);
    }
    // Rate data: a difference x_b − x_a is valid when the samples y_a … y_{b−1} between are.
    for (Eigen::Index i : {10, 11, 790}) y(i) = kNaN;
    const Curve cr = allan::theo1(y, 1.0, TauGrid::explicit_list(ms), DataKind::rate, IntervalOptions::none(),
                                  allan::GapOptions::strict(), BiasCorrection::none);
    ASSERT_EQ(cr.size(), ms.size());
    for (std::size_t j = 0; j < ms.size(); ++j) {
        const std::int64_t m = ms[j], h = m / 2;
        long double total = 0;
        std::int64_t n = 0;
        auto valid = [&](std::int64_t a, std::int64_t b) {
            for (std::int64_t k = a; k < b; ++k)
                if (std::isnan(y(k))) return false;
            return true;
        };
        const double mean = [&] {
            double s = 0;
            int v = 0;
            for (Eigen::Index i = 0; i < y.size(); ++i)
                if (!std::isnan(y(i))) s += y(i), ++v;
            return s / v;
        }();
        Eigen::VectorXd xc(y.size() + 1);
        xc(0) = 0;
        for (Eigen::Index i = 0; i < y.size(); ++i) xc(i + 1) = xc(i) + (std::isnan(y(i)) ? 0.0 : y(i) - mean);
        for (std::int64_t delta = 0; delta < h; ++delta) {
            long double sum = 0;
            std::int64_t count = 0;
            for (std::int64_t i = 0; i + m <= y.size(); ++i) {
                if (!valid(i, i - delta + h) || !valid(i + delta + h, i + m)) continue;
                const double b = (xc(i) - xc(i - delta + h)) + (xc(i + m) - xc(i + delta + h));
                sum += static_cast<long double>(b) * b;
                ++count;
            }
            total += sum / count / (h - delta);
            n += count;
        }
        EXPECT_EQ(cr[j].n, n);
        EXPECT_REL_NEAR(cr[j].avar, static_cast<double>(total / (0.75L * m * m)), 1e-11);
    }
}

// The four power-law phase types the fast form must handle: white PM, white FM, flicker FM, random-walk FM.
Eigen::VectorXd power_law_phase(int type, Eigen::Index n, std::uint64_t seed) {
    switch (type) {
        case 0: return gaussian_white(n, seed);
        case 1: return cumulative(gaussian_white(n - 1, seed));
        case 2: return cumulative(allan::simulate(allan::FlickerNoise::from_coefficient(1.0), 1.0, n - 1, seed));
        default: return cumulative(cumulative(gaussian_white(n - 2, seed)));
    }
}

TEST(Theo1FastForm, MatchesDirectSumWhereUsed) {
    const std::int64_t n = 20001;
    for (int type = 0; type < 4; ++type) {
        Eigen::VectorXd x = power_law_phase(type, n, 100 + static_cast<std::uint64_t>(type));
        for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 6.4e6 + 1e-3 * static_cast<double>(i);  // offset, frequency offset
        const auto s = allan::detail::make_phase_series<double>(x, 1.0, DataKind::phase);
        const allan::detail::Theo1Correlations<double> fast(s);
        std::vector<std::int64_t> ms;  // even m from 16 growing by 1.5 while 3m < 2N (the fast form's range)
        for (double v = 16; 3 * 2 * std::llround(v / 2) < 2 * n; v *= 1.5) ms.push_back(2 * std::llround(v / 2));
        const std::vector<allan::detail::Theo1Terms> ladder = fast.ladder(ms);
        int used = 0;
        for (std::size_t j = 0; j < ms.size(); ++j) {
            SCOPED_TRACE("type " + std::to_string(type) + ", m = " + std::to_string(ms[j]));
            const allan::detail::Theo1Terms direct = allan::detail::theo1_direct(s, ms[j]);
            const allan::detail::Theo1Terms separate = fast.at(ms[j]);
            EXPECT_EQ(separate.n, direct.n);
            EXPECT_EQ(ladder[j].n, direct.n);
            // The bound holds wherever it is computed, accepted or not.
            EXPECT_LE(std::abs(separate.weighted_mean - direct.weighted_mean), separate.error_bound * direct.weighted_mean);
            EXPECT_LE(std::abs(ladder[j].weighted_mean - direct.weighted_mean), ladder[j].error_bound * direct.weighted_mean);
            if (separate.complete) {
                EXPECT_REL_NEAR(separate.weighted_mean, direct.weighted_mean, 1e-10);
                ++used;
            }
            if (ladder[j].complete) {
                EXPECT_REL_NEAR(ladder[j].weighted_mean, direct.weighted_mean, 1e-10);
            }
            // Where the bound refuses it, the fast form is only less accurate, not wrong.
            EXPECT_REL_NEAR(separate.weighted_mean, direct.weighted_mean, 1e-3);
        }
        EXPECT_GT(used, static_cast<int>(ms.size()) / 3);  // the fast form is used for the larger m of every type
    }
}

TEST(Theo1FastForm, WindowCorrelationsByBlocks) {
    // Above 512 points the end-window sums go by blocks of √m; against the two sums written out.
    for (std::int64_t m : {513, 1000, 4099}) {
        const Eigen::VectorXd w = gaussian_white(m, static_cast<std::uint64_t>(m)).array() + 3.0;
        const auto r = allan::detail::window_correlations(w.data(), m);
        for (std::int64_t g = 0; g < m; g += (g < 40 ? 1 : 37)) {
            long double all = 0, below = 0;
            for (std::int64_t p = 0; p + g < m; ++p) {
                all += static_cast<long double>(w(p)) * w(p + g);
                if (2 * p + g < m) below += static_cast<long double>(w(p)) * w(p + g);
            }
            const double scale = w.squaredNorm();  // the sums' own magnitude: an absolute comparison
            EXPECT_NEAR(r.ac[static_cast<std::size_t>(g)], static_cast<double>(all), 1e-13 * scale) << "m " << m << ", g " << g;
            EXPECT_NEAR(r.triangle[static_cast<std::size_t>(g)], static_cast<double>(below), 1e-13 * scale) << "m " << m << ", g " << g;
        }
    }
}

TEST(Theo1FastForm, CurveEqualsLiteralOnAllPowerLaws) {
    // The whole call at N = 1e4 on an octave grid (both routes, chosen per m) against the literal sum.
    for (int type = 0; type < 4; ++type) {
        const Eigen::VectorXd x = power_law_phase(type, 10001, 200 + static_cast<std::uint64_t>(type));
        const Curve c = allan::theo1(x, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::none(),
                                     allan::GapOptions::strict(), BiasCorrection::none);
        ASSERT_EQ(c.size(), 13u);  // m = 2 … 8192
        for (const auto& p : c) {
            if (p.m < 64 || p.m > 4096) continue;  // the literal sum is slow; these cover both routes
            SCOPED_TRACE("type " + std::to_string(type) + ", m = " + std::to_string(p.m));
            EXPECT_REL_NEAR(p.avar, literal_theo1(x, p.m, 1.0).var, 1e-10);
        }
    }
}

TEST(Theo1Invariance, OffsetAndFrequencyOffset) {
    // A constant offset (docs/design.md §2), with the default noise identification and bias; and a frequency
    // offset (a phase ramp), which Thêo1 cancels term by term (the noise identification does not).
    const Eigen::VectorXd x = power_law_phase(1, 5001, 7);
    Eigen::VectorXd offset = x, ramp = x;
    for (Eigen::Index i = 0; i < x.size(); ++i) offset(i) += 6.4e6, ramp(i) += 0.3 * static_cast<double>(i);
    const Curve a = allan::theo1(x, 1.0, TauGrid::octave(), DataKind::phase);
    const Curve b = allan::theo1(offset, 1.0, TauGrid::octave(), DataKind::phase);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_REL_NEAR(b[i].avar, a[i].avar, allan::ScalarTraits<double>::offset_tolerance);
    const auto raw = [](const Eigen::VectorXd& v) {
        return allan::theo1(v, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::none(), allan::GapOptions::strict(),
                            BiasCorrection::none);
    };
    const Curve c = raw(x), d = raw(ramp);
    for (std::size_t i = 0; i < c.size(); ++i) EXPECT_REL_NEAR(d[i].avar, c[i].avar, 1e-9);
}

// --- Expectations under white noise (closed forms) -----------------------------------------------

TEST(Theo1Bias, WhitePmTableAgreesWithClosedForm) {
    // White PM of variance σ²: E b² = 4σ² (2 for the k = m/2 term, whose middle points coincide: 6σ²), so
    // E Thêo1 = σ²(4H_{m/2−1} + 6/(m/2))/(0.75 m²), and AVAR(τ = 0.75mτ0) = 3σ²/(0.75m)²: their ratio
    // 4/(4H_{m/2−1} + 12/m) is what the fit a + b/(0.75m)^c of white PM approximates.
    for (std::int64_t m : {10, 20, 50, 100, 300, 1000}) {
        const double ratio = 4.0 / (4.0 * allan::detail::harmonic(m / 2 - 1) + 12.0 / static_cast<double>(m));
        EXPECT_REL_NEAR(allan::theo1_bias(2, m), ratio, 0.04);
    }
    // White FM: Thêo1 is unbiased (E b² = 2k·q for increments of variance q), the fit is 1 exactly.
    for (std::int64_t m : {2, 10, 1000}) EXPECT_EQ(allan::theo1_bias(0, m), 1.0);
}

TEST(Theo1Bias, AppliedByNoiseType) {
    const Eigen::VectorXd x = phase_dat();
    const TauGrid grid = TauGrid::explicit_list({10, 100, 500});
    const Curve raw = allan::theo1(x, 1.0, grid, DataKind::phase, IntervalOptions::none(), allan::GapOptions::strict(),
                                   BiasCorrection::none);
    for (int alpha = -2; alpha <= 2; ++alpha) {
        const Curve c = allan::theo1(x, 1.0, grid, DataKind::phase, IntervalOptions::with_alpha(alpha));
        ASSERT_EQ(c.size(), raw.size());
        EXPECT_EQ(c.bias_correction, BiasCorrection::stable32);
        for (std::size_t i = 0; i < c.size(); ++i) {
            // SP 1065 / Howe (2006): AVAR/Thêo1 = a + b/(0.75 m)^c, multiplied in.
            static constexpr double a[5] = {0.09, 0.14, 1.0, 1.87, 2.70}, b[5] = {0.74, 0.82, 0.0, -1.05, -1.53},
                                    e[5] = {0.40, 0.30, 0.0, 0.79, 0.85};
            const int r = 2 - alpha;
            const double factor = a[r] + b[r] / std::pow(0.75 * static_cast<double>(c[i].m), e[r]);
            EXPECT_REL_NEAR(c[i].avar, raw[i].avar * factor, 1e-14);
            EXPECT_REL_NEAR(c[i].bias, 1.0 / factor, 1e-14);
            EXPECT_EQ(c[i].alpha, alpha);
        }
    }
}

TEST(Theo1Edf, TauFormMatchesHoweAveragingFactorForm) {
    // Howe (2006) writes the fits in the averaging factor m; SP 1065 in r = 0.75m with rounded coefficients.
    const double n = 1001;
    for (double m : {10.0, 40.0, 100.0, 300.0, 600.0}) {
        const double howe[5] = {
            m / (m + 1.52) * (0.86 * (n + 1) * (n - m) / (n - 0.75 * m)),
            m / (m + 0.4) * (5.54 * n * n - 5.52 * n * m + 10.727 * m) / (std::sqrt(m + 48.8) * (n - 0.75 * m)),
            std::pow(m, 1.5) / (std::pow(m, 1.5) + 8) * ((5.5 * n + 1.07) / m - (3.1 * n + 6.5) / n),
            m * m * m / (m * m * m + 5.45) * (2.7 * n * n - 1.3 * n * m - 3.5 * m) / (m * n),
            (4.4 * n - 2) / (2.175 * m) * ((4.4 * n - 1) * (4.4 * n - 1) - 6.45 * m * (4.4 * n - 1) + 6.413 * m * m) /
                ((4.4 * n - 3) * (4.4 * n - 3)),
        };
        for (int alpha = 2; alpha >= -2; --alpha) {
            SCOPED_TRACE("alpha " + std::to_string(alpha) + ", m = " + std::to_string(m));
            EXPECT_REL_NEAR(allan::edf_theo1(alpha, static_cast<std::int64_t>(m), 1001), howe[2 - alpha], 0.03);
        }
    }
}

TEST(Theo1Edf, SimulatedWhiteNoiseSpread) {
    // EDF = 2·E[Thêo1]²/Var[Thêo1] over 400 series of 1001 points, against the fit; the sample EDF of 400
    // draws has a relative standard error of about √(2/400) ≈ 7 %, so 25 % is beyond 3σ.
    for (int alpha : {2, 0}) {
        for (std::int64_t m : {20, 200}) {
            std::vector<double> v;
            for (std::uint64_t seed = 1; seed <= 400; ++seed) {
                const Eigen::VectorXd x = alpha == 2 ? power_law_phase(0, 1001, seed) : power_law_phase(1, 1001, seed);
                v.push_back(allan::theo1(x, 1.0, TauGrid::explicit_list({m}), DataKind::phase, IntervalOptions::none(),
                                         allan::GapOptions::strict(), BiasCorrection::none)[0]
                                .avar);
            }
            double mean = 0, var = 0;
            for (double a : v) mean += a;
            mean /= static_cast<double>(v.size());
            for (double a : v) var += (a - mean) * (a - mean);
            var /= static_cast<double>(v.size() - 1);
            SCOPED_TRACE("alpha " + std::to_string(alpha) + ", m = " + std::to_string(m));
            EXPECT_REL_NEAR(2 * mean * mean / var, allan::edf_theo1(alpha, m, 1001), 0.25);
        }
    }
}

TEST(Theo1Edf, IntervalsUseTheFitAtTheIdentifiedNoise) {
    const Curve c = allan::theo1(phase_dat(), 1.0, TauGrid::octave(), DataKind::phase);
    EXPECT_DOUBLE_EQ(c.confidence, 0.683);
    ASSERT_EQ(c[0].m, 2);  // m = 1 of the octave grid is odd: skipped
    for (const auto& p : c) {
        SCOPED_TRACE("m = " + std::to_string(p.m));
        EXPECT_NE(p.alpha_method, allan::NoiseIdMethod::none);
        // The noise type at the Allan m nearest τ, round(0.75 m), while the lag-1 method has 30 points
        // (m_A <= 1000/30 = 33); beyond, that of m_A = 33.
        const std::int64_t nearest = std::max<std::int64_t>(1, std::llround(0.75 * static_cast<double>(p.m)));
        const auto id = allan::identify_noise(phase_dat(), std::min<std::int64_t>(nearest, 33), DataKind::phase);
        EXPECT_EQ(p.alpha, id.alpha);
        if (nearest > 33) {
            EXPECT_EQ(p.alpha_method, allan::NoiseIdMethod::carried);
        }
        const double edf = std::clamp(allan::edf_theo1(p.alpha, p.m, 1001), 1.0, static_cast<double>(p.n));
        EXPECT_DOUBLE_EQ(p.edf, edf);
        const auto ci = allan::chi_square_interval(p.dev(), edf, 0.683);
        EXPECT_DOUBLE_EQ(p.ci_lo, ci.lo);
        EXPECT_DOUBLE_EQ(p.ci_hi, ci.hi);
        EXPECT_LT(p.ci_lo, p.dev());
        EXPECT_GT(p.ci_hi, p.dev());
    }
}

// --- ThêoBR and ThêoH against their definitions (SP 1065 eqs. 33, 34) ----------------------------

// (1/(n+1)) Σ_{i=0}^{n} AVAR(9+3i)/Thêo1(12+4i), n = ⌊N/6⌋ − 3, N = N_x − 1 frequency samples; Thêo1 from
// the literal sum (`literal`) or from theo1.
double definition_ratio(const Eigen::VectorXd& x, bool literal) {
    const std::int64_t n = (x.size() - 1) / 6 - 3;
    std::vector<std::int64_t> ma, mt;
    for (std::int64_t i = 0; i <= n; ++i) ma.push_back(9 + 3 * i), mt.push_back(12 + 4 * i);
    const Curve avar = allan::overlapping_avar(x, 1.0, TauGrid::explicit_list(ma), DataKind::phase, IntervalOptions::none());
    const Curve theo = allan::theo1(x, 1.0, TauGrid::explicit_list(mt), DataKind::phase, IntervalOptions::none(),
                                    allan::GapOptions::strict(), BiasCorrection::none);
    EXPECT_EQ(avar.size(), ma.size());
    double sum = 0;
    for (std::size_t i = 0; i < avar.size(); ++i)
        sum += avar[i].avar / (literal ? literal_theo1(x, mt[i], 1.0).var : theo[i].avar);
    return sum / static_cast<double>(avar.size());
}

TEST(ThetaBr, DefinitionOnRedNoise) {
    const Eigen::VectorXd x = power_law_phase(2, 1500, 31);  // flicker FM
    const double k = definition_ratio(x, true);
    const TauGrid grid = TauGrid::octave();
    const Curve br = allan::theo_br(x, 1.0, grid, DataKind::phase, IntervalOptions::none());
    const Curve raw = allan::theo1(x, 1.0, grid, DataKind::phase, IntervalOptions::none(), allan::GapOptions::strict(),
                                   BiasCorrection::none);
    ASSERT_EQ(br.size(), raw.size());
    for (std::size_t i = 0; i < br.size(); ++i) {
        EXPECT_REL_NEAR(br[i].avar, k * raw[i].avar, 1e-12);
        EXPECT_REL_NEAR(br[i].bias, 1 / k, 1e-12);
    }
    EXPECT_GT(std::abs(k - 1), 0.01);  // a real correction, not the identity
}

TEST(ThetaBr, DefinitionWithGaps) {
    Eigen::VectorXd x = power_law_phase(1, 400, 33);
    for (Eigen::Index i : {17, 18, 250}) x(i) = kNaN;
    const double k = definition_ratio(x, true);  // AVAR and the literal Thêo1 skip the terms touching a gap
    const Curve br = allan::theo_br(x, 1.0, TauGrid::explicit_list({20, 100, 300}), DataKind::phase, IntervalOptions::none());
    ASSERT_EQ(br.size(), 3u);
    for (const auto& p : br) {
        const Literal raw = literal_theo1(x, p.m, 1.0);
        EXPECT_EQ(p.n, raw.n);
        EXPECT_REL_NEAR(p.avar, k * raw.var, 1e-11);
    }
}

TEST(ThetaH, DefinitionPieces) {
    // One hour of a 1 Hz position error: white noise plus a random walk, as rate data.
    const Eigen::VectorXd y = gaussian_white(3600, 41) + cumulative(gaussian_white(3599, 42)) * 0.05;
    const Eigen::VectorXd x = cumulative(y);  // the same series as phase data (mean removal does not matter)
    const Curve h = allan::theoh(y, 1.0, TauGrid::octave());
    const std::int64_t nx = 3601, k = (nx - 1) / 5;  // 720: the largest τ/τ0 <= 20 % of T
    // The ratio is that of the phase series.
    const double ratio = definition_ratio(x, false);
    std::vector<std::int64_t> allan_m, theo_m;
    for (std::int64_t m = 1; m <= nx - 1; m *= 2) (m < k ? allan_m : theo_m).push_back(m);
    theo_m.erase(std::remove_if(theo_m.begin(), theo_m.end(), [&](std::int64_t m) { return 4 * k > 3 * m; }), theo_m.end());
    const Curve avar = allan::overlapping_avar(y, 1.0, TauGrid::explicit_list(allan_m));
    const Curve theo = allan::theo1(y, 1.0, TauGrid::explicit_list(theo_m), DataKind::rate, IntervalOptions::none(),
                                    allan::GapOptions::strict(), BiasCorrection::none);
    ASSERT_EQ(h.size(), avar.size() + theo.size());
    EXPECT_EQ(h.stat, allan::Statistic::theoh);
    for (std::size_t i = 0; i < avar.size(); ++i) {
        SCOPED_TRACE("Allan m = " + std::to_string(avar[i].m));
        EXPECT_EQ(h[i].m, avar[i].m);
        EXPECT_EQ(h[i].n, avar[i].n);
        EXPECT_REL_NEAR(h[i].avar, avar[i].avar, 1e-13);
        EXPECT_REL_NEAR(h[i].ci_lo, avar[i].ci_lo, 1e-13);  // the Allan part keeps its own intervals
        EXPECT_EQ(h[i].bias, 1.0);
    }
    for (std::size_t i = 0; i < theo.size(); ++i) {
        const auto& p = h[avar.size() + i];
        SCOPED_TRACE("ThêoBR m = " + std::to_string(p.m));
        EXPECT_EQ(p.m, theo[i].m);
        EXPECT_DOUBLE_EQ(p.tau, 0.75 * static_cast<double>(p.m));
        EXPECT_EQ(p.n, theo[i].n);
        EXPECT_REL_NEAR(p.avar, ratio * theo[i].avar, 1e-10);
        EXPECT_TRUE(std::isfinite(p.edf));
    }
    // τ reaches 0.75 of the record on the octave grid's last even m (2048 → 1536 s of 3600 s) …
    EXPECT_EQ(h.points.back().m, 2048);
    // … and 0.75·(N_x − 1)·τ0 = 45 min with m = N_x − 1 listed.
    const Curve last = allan::theoh(y, 1.0, TauGrid::explicit_list({3600}), DataKind::rate, IntervalOptions::none());
    EXPECT_DOUBLE_EQ(last[0].tau, 2700.0);
}

// --- The dispatcher, float data ------------------------------------------------------------------

TEST(Theo1Dispatch, StatisticCurveRoutesHere) {
    const Eigen::VectorXd y = load_series("stable32/nbs14_1000point_freq.txt");
    const Curve a = allan::statistic_curve(allan::Statistic::theo1, y, 1.0, TauGrid::octave(), DataKind::rate, {},
                                           allan::GapOptions::tolerant(), BiasCorrection::none);
    const Curve b = allan::theo1(y, 1.0, TauGrid::octave(), DataKind::rate, {}, allan::GapOptions::strict(), BiasCorrection::none);
    const Curve h = allan::statistic_curve(allan::Statistic::theoh, y, 1.0, TauGrid::octave());
    const Curve g = allan::theoh(y, 1.0, TauGrid::octave());
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(h.size(), g.size());
    EXPECT_EQ(a.bias_correction, BiasCorrection::none);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].avar, b[i].avar);
    for (std::size_t i = 0; i < h.size(); ++i) EXPECT_EQ(h[i].avar, g[i].avar);
}

TEST(Theo1Float, MatchesDouble) {
    const Eigen::VectorXd x = phase_dat();
    const Eigen::VectorXf xf = x.cast<float>();
    const allan::BasicCurve<float> f = allan::theo1(xf, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::with_alpha(0));
    const Curve d = allan::theo1(x, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::with_alpha(0));
    ASSERT_EQ(f.size(), d.size());
    for (std::size_t i = 0; i < f.size(); ++i) EXPECT_REL_NEAR(f[i].avar, d[i].avar, 1e-5);  // float rounding of the input
}

// --- Grids and bad input ---------------------------------------------------------------------------

TEST(Theo1Grid, OddAndOutOfRange) {
    const Eigen::VectorXd x = phase_dat();
    EXPECT_THROW(allan::theo1(x, 1.0, TauGrid::explicit_list({10, 15}), DataKind::phase), allan::invalid_argument);
    EXPECT_THROW(allan::theo1(x, 1.0, TauGrid::explicit_list({1002}), DataKind::phase), allan::invalid_argument);
    const Curve c = allan::theo1(x, 1.0, TauGrid::explicit_list({10, 15, 1000, 1002}).skip_out_of_range(), DataKind::phase);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c.skipped, (std::vector<std::int64_t>{15, 1002}));
    // A decade grid keeps its even m: 2, 4, 10, 20, 40, 100, 200, 400, 1000.
    const Curve d = allan::theo1(x, 1.0, TauGrid::decade(), DataKind::phase, IntervalOptions::none());
    EXPECT_EQ(d.size(), 9u);
    EXPECT_EQ(d.points.back().m, 1000);
}

TEST(Theo1Grid, ThetaHHasNoPointBetweenItsParts) {
    const Eigen::VectorXd x = phase_dat();  // k/τ0 = 200: AVAR below 200, ThêoBR from 0.75m >= 200
    EXPECT_THROW(allan::theoh(x, 1.0, TauGrid::explicit_list({100, 250}), DataKind::phase), allan::invalid_argument);
    const Curve c = allan::theoh(x, 1.0, TauGrid::explicit_list({100, 199, 200, 266, 268, 1000}).skip_out_of_range(),
                                 DataKind::phase, IntervalOptions::none());
    EXPECT_EQ(c.skipped, (std::vector<std::int64_t>{200, 266}));
    ASSERT_EQ(c.size(), 4u);
    EXPECT_EQ(c[2].m, 268);
    EXPECT_DOUBLE_EQ(c[2].tau, 201.0);
}

TEST(Theo1BadInput, Refused) {
    const Eigen::VectorXd x = phase_dat();
    EXPECT_THROW(allan::theo1(x, 0.0, TauGrid::octave(), DataKind::phase), allan::invalid_argument);
    EXPECT_THROW(allan::theo1(x, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::with_alpha(3)), allan::invalid_argument);
    EXPECT_THROW(allan::theo1(x, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::at(1.5)), allan::invalid_argument);
    EXPECT_THROW(allan::theoh(x.head(18), 1.0, TauGrid::octave(), DataKind::phase), allan::invalid_argument);
    EXPECT_NO_THROW(allan::theoh(x.head(19), 1.0, TauGrid::octave(), DataKind::phase));
    EXPECT_THROW(allan::theo1_bias(-3, 10), allan::invalid_argument);
    EXPECT_THROW(allan::edf_theo1(0, 1001, 1001), allan::invalid_argument);
    EXPECT_THROW(allan::theo_br_alpha(0.0), allan::invalid_argument);
    Eigen::VectorXd gappy = x;
    gappy.segment(0, 1000).setConstant(kNaN);  // one valid point
    EXPECT_THROW(allan::theo1(gappy, 1.0, TauGrid::octave(), DataKind::phase), allan::invalid_argument);
}

}  // namespace
