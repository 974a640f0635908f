// The total variances (total.hpp): MTOTDEV, TTOTDEV and HTOTDEV against Stable32's PHASE.DAT tables (every row,
// the ones Stable32's stop ratio comments out with '#' included) and the NBS14 values, each against a plain
// definition written out here, and Stable32's bias corrections of TOTDEV and HTOTDEV: the factors in closed
// form, and a simulation of random-walk FM in which the corrected TOTVAR is unbiased and the raw one is low.

#include <allan/expected_statistic.hpp>
#include <allan/hadamard.hpp>
#include <allan/simulate.hpp>
#include <allan/total.hpp>

#include "support/random.hpp"
#include "support/reference.hpp"
#include "support/stable32.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using allan::BiasCorrection;
using allan::Curve;
using allan::DataKind;
using allan::GapOptions;
using allan::IntervalOptions;
using allan::Statistic;
using allan::TauGrid;
using namespace allan::test;

// ---------------------------------------------------------------------------------------------------------
// Reference files

struct Row {
    Stable32Row values;
    bool commented;  // beyond Stable32's stop ratio: the file keeps the row behind '#'
};

// Every row of a Stable32 result file, the commented ones too (load_stable32 skips those).
std::vector<Row> load_every_row(const std::string& name) {
    std::ifstream in(data_path("stable32/" + name));
    EXPECT_TRUE(in) << name;
    std::vector<Row> rows;
    std::string line;
    while (std::getline(in, line)) {
        const bool commented = !line.empty() && line[0] == '#';
        std::istringstream fields(commented ? line.substr(1) : line);
        double m, tau, n, alpha, lo, dev, hi;
        if (!(fields >> m >> tau >> n >> alpha >> lo >> dev >> hi)) continue;  // header and comment lines
        rows.push_back({{static_cast<std::int64_t>(m), tau, static_cast<std::int64_t>(n), static_cast<int>(alpha), lo, dev, hi},
                        commented});
    }
    EXPECT_FALSE(rows.empty()) << name;
    return rows;
}

std::vector<std::int64_t> cluster_sizes(const std::vector<Row>& rows) {
    std::vector<std::int64_t> m;
    for (const Row& r : rows) m.push_back(r.values.m);
    return m;
}

// One statistic of an NBS14 reference CSV (stat,dev_tau1,dev_tau2[,dev_tau3],source).
std::vector<double> nbs14_values(const std::string& file, const std::string& stat) {
    std::ifstream in(data_path("stable32/" + file));
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, stat.size() + 1, stat + ",") != 0) continue;
        std::vector<double> v;
        std::istringstream fields(line.substr(stat.size() + 1));
        std::string field;
        while (std::getline(fields, field, ',') && !field.empty() && field[0] != '"') v.push_back(std::stod(field));
        return v;
    }
    ADD_FAILURE() << stat << " not in " << file;
    return {};
}

Eigen::VectorXd phase_dat() { return load_series("stable32/PHASE.DAT"); }

// The largest relative deviation from a table, printed so that the report can quote it.
struct MaxDeviation {
    std::string name;
    double dev = 0, bound = 0;
    ~MaxDeviation() { std::printf("[ max rel. deviation ] %-58s dev %.2e  bounds %.2e\n", name.c_str(), dev, bound); }
};

enum class Bounds { none, fixed_alpha, identified_alpha };

// The point of one m computed with α given (for rows where Stable32's α is checked instead of ours).
using GivenAlpha = std::function<allan::CurvePoint(std::int64_t m, int alpha)>;

// Row-by-row: m, τ, n exact; dev to the printed 5 digits; bounds to 1e-3 when Stable32 had α fixed, 1e-2 with
// α identified, and then α equal to Stable32's. Where our α comes from the few-point fallbacks (B1 ratio,
// carried) and differs, Stable32 decided by a rule it does not publish: that row is checked with Stable32's α
// (`given`; HTOT's bias factor depends on α too) and listed.
void expect_rows(const Curve& c, const std::vector<Row>& rows, Bounds bounds, const std::string& name,
                 const GivenAlpha& given = {}, const std::vector<std::int64_t>& wider_rows = {}) {
    MaxDeviation worst{name};
    ASSERT_EQ(c.size(), rows.size()) << name;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Stable32Row& r = rows[i].values;
        SCOPED_TRACE(name + ", m = " + std::to_string(r.m) + (rows[i].commented ? " (commented row)" : ""));
        allan::CurvePoint p = c[i];
        if (bounds == Bounds::identified_alpha && p.alpha != r.alpha &&
            (p.alpha_method == allan::NoiseIdMethod::b1_ratio || p.alpha_method == allan::NoiseIdMethod::carried)) {
            std::printf("[ alpha differs ] %s m = %ld: ours %d (%s), Stable32 %d: row checked with Stable32's\n", name.c_str(),
                        static_cast<long>(r.m), p.alpha, allan::to_string(p.alpha_method), r.alpha);
            p = given(r.m, r.alpha);
        } else if (bounds == Bounds::identified_alpha) {
            EXPECT_EQ(p.alpha, r.alpha);
        }
        EXPECT_EQ(p.m, r.m);
        EXPECT_REL_NEAR(p.tau, r.tau, 1e-4);
        EXPECT_EQ(p.n, r.n);
        EXPECT_REL_NEAR(p.dev(), r.dev, kFiveDigits);
        worst.dev = std::max(worst.dev, std::abs(p.dev() / r.dev - 1));
        if (bounds == Bounds::none) continue;
        if (std::find(wider_rows.begin(), wider_rows.end(), r.m) != wider_rows.end()) {
            // A known difference of EDF (see the caller): our interval holds Stable32's.
            std::printf("[ wider interval ] %s m = %ld: ours [%.5g, %.5g], Stable32 [%.5g, %.5g]\n", name.c_str(),
                        static_cast<long>(r.m), p.ci_lo, p.ci_hi, r.lo, r.hi);
            EXPECT_LE(p.ci_lo, r.lo * (1 + kFiveDigits));
            EXPECT_GE(p.ci_hi, r.hi * (1 - kFiveDigits));
            continue;
        }
        const double tol = bounds == Bounds::fixed_alpha ? 1e-3 : 1e-2;
        EXPECT_REL_NEAR(p.ci_lo, r.lo, tol);
        EXPECT_REL_NEAR(p.ci_hi, r.hi, tol);
        worst.bound = std::max({worst.bound, std::abs(p.ci_lo / r.lo - 1), std::abs(p.ci_hi / r.hi - 1)});
    }
}

// A curve function of (grid, intervals, bias) on PHASE.DAT, as modified_total_var etc. take them.
template <class F>
GivenAlpha given_on_phase_dat(F curve) {
    return [curve](std::int64_t m, int alpha) {
        return curve(TauGrid::explicit_list({m}), IntervalOptions::with_alpha(alpha))[0];
    };
}

// Stable32 1.53's all-τ MTOT/TTOT tables divide by the MTOT bias factor of the noise type it identified at each
// m (Howe & Vernotte 1999; SP 1065's MTOT bias table: white PM 0.94, flicker PM 0.83, white FM 0.73, flicker FM
// 0.70, random-walk FM 0.69), a type it does not print. Every row must be the uncorrected value over the root
// of one of those factors, to the printed digits; the rows of each factor are counted.
void expect_rows_with_mtot_bias(const Curve& c, const std::vector<Row>& rows, const std::string& name) {
    const double factors[5] = {0.94, 0.83, 0.73, 0.70, 0.69};
    const char* noise[5] = {"white PM", "flicker PM", "white FM", "flicker FM", "random-walk FM"};
    int count[5] = {0, 0, 0, 0, 0};
    std::string flicker_pm_rows;
    MaxDeviation worst{name + " (over the factor)"};
    ASSERT_EQ(c.size(), rows.size()) << name;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Stable32Row& r = rows[i].values;
        SCOPED_TRACE(name + ", m = " + std::to_string(r.m));
        EXPECT_EQ(c[i].m, r.m);
        EXPECT_EQ(c[i].n, r.n);
        int found = -1;
        for (int k = 0; k < 5 && found < 0; ++k)
            if (std::abs(c[i].dev() / std::sqrt(factors[k]) / r.dev - 1) <= kFiveDigits) found = k;
        EXPECT_GE(found, 0) << "dev " << c[i].dev() << " vs " << r.dev << ": no factor of the table fits";
        if (found >= 0) {
            ++count[found];
            worst.dev = std::max(worst.dev, std::abs(c[i].dev() / std::sqrt(factors[found]) / r.dev - 1));
        }
        if (found == 1) flicker_pm_rows += " " + std::to_string(r.m);
    }
    std::printf("[ 1.53 MTOT bias ] %s:", name.c_str());
    for (int k = 0; k < 5; ++k)
        if (count[k] > 0) std::printf(" %s (%.2f) %d rows;", noise[k], factors[k], count[k]);
    std::printf(" flicker-PM rows m =%s\n", flicker_pm_rows.c_str());
    EXPECT_GT(count[2], static_cast<int>(rows.size()) / 2);  // PHASE.DAT is white FM
}

// ---------------------------------------------------------------------------------------------------------
// Plain definitions (SP 1065 §5.2.12, §5.2.14), written out with the 9m-point extension built explicitly.

// One window v[first … first + 3m − 1]: half-average slope removed, mirrored at both ends to 9m values, the
// mean of the 6m squared second differences of m-value averages.
double reflected_window_mean_square(const std::vector<double>& v, std::size_t first, std::size_t m) {
    const std::size_t length = 3 * m, half = length / 2;
    std::vector<double> w(v.begin() + static_cast<std::ptrdiff_t>(first), v.begin() + static_cast<std::ptrdiff_t>(first + length));
    double early = 0, late = 0;
    for (std::size_t q = 0; q < half; ++q) {
        early += w[q] / static_cast<double>(half);
        late += w[length - half + q] / static_cast<double>(half);
    }
    const double slope = (late - early) / static_cast<double>(length - half);
    for (std::size_t q = 0; q < length; ++q) w[q] -= slope * static_cast<double>(q);
    std::vector<double> e;
    for (std::size_t q = length; q-- > 0;) e.push_back(w[q]);
    for (std::size_t q = 0; q < length; ++q) e.push_back(w[q]);
    for (std::size_t q = length; q-- > 0;) e.push_back(w[q]);
    double sum = 0;
    for (std::size_t j = 0; j < 6 * m; ++j) {
        double a = 0, b = 0, c = 0;
        for (std::size_t q = 0; q < m; ++q) {
            a += e[j + q];
            b += e[j + m + q];
            c += e[j + 2 * m + q];
        }
        const double d = (a - 2 * b + c) / static_cast<double>(m);
        sum += d * d;
    }
    return sum / static_cast<double>(6 * m);
}

struct Plain {
    double var;
    std::int64_t n;
};

// MTOT of phase points x at tau0: windows of 3m points; a window with a NaN is left out.
Plain plain_mtot(const std::vector<double>& x, double tau0, std::size_t m) {
    double sum = 0;
    std::int64_t n = 0;
    for (std::size_t i = 0; i + 3 * m <= x.size(); ++i) {
        const double t = reflected_window_mean_square(x, i, m);
        if (std::isnan(t)) continue;
        sum += t;
        ++n;
    }
    const double tau = static_cast<double>(m) * tau0;
    return {sum / (2 * tau * tau * static_cast<double>(n)), n};
}

// HTOT of rate samples y: windows of 3m samples.
Plain plain_htot(const std::vector<double>& y, std::size_t m) {
    double sum = 0;
    std::int64_t n = 0;
    for (std::size_t i = 0; i + 3 * m <= y.size(); ++i) {
        const double t = reflected_window_mean_square(y, i, m);
        if (std::isnan(t)) continue;
        sum += t;
        ++n;
    }
    return {sum / (6 * static_cast<double>(n)), n};
}

std::vector<double> to_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// x_0 = 0, x_{k+1} = x_k + τ0·y_k (docs/design.md §2).
Eigen::VectorXd integrate(const Eigen::VectorXd& y, double tau0) {
    Eigen::VectorXd x(y.size() + 1);
    x(0) = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) x(k + 1) = x(k) + tau0 * y(k);
    return x;
}

// ---------------------------------------------------------------------------------------------------------
// Stable32's PHASE.DAT tables

Curve mtot_phase_dat(const TauGrid& grid, const IntervalOptions& intervals) {
    return allan::modified_total_var(phase_dat(), 1.0, grid, DataKind::phase, intervals);
}
Curve ttot_phase_dat(const TauGrid& grid, const IntervalOptions& intervals) {
    return allan::time_total_var(phase_dat(), 1.0, grid, DataKind::phase, intervals);
}
Curve htot_phase_dat(const TauGrid& grid, const IntervalOptions& intervals) {
    return allan::hadamard_total_var(phase_dat(), 1.0, grid, DataKind::phase, intervals);
}

TEST(ModifiedTotal, PhaseDatOctaveWithIdentifiedAlpha) {
    const Curve c = mtot_phase_dat(TauGrid::octave(), {});
    EXPECT_EQ(c.bias_correction, BiasCorrection::stable32);
    for (const auto& p : c) EXPECT_EQ(p.bias, 1.0);  // Stable32 1.60 corrects no MTOT
    expect_rows(c, load_every_row("phase_dat_mtotdev_octave.txt"), Bounds::identified_alpha, "phase_dat_mtotdev_octave",
                given_on_phase_dat(mtot_phase_dat));
}

TEST(ModifiedTotal, PhaseDatOctaveWithAlphaZero) {
    expect_rows(mtot_phase_dat(TauGrid::octave(), IntervalOptions::with_alpha(0)), load_every_row("phase_dat_mtotdev_octave_alpha0.txt"),
                Bounds::fixed_alpha, "phase_dat_mtotdev_octave_alpha0");
}

TEST(ModifiedTotal, PhaseDatDecade) {
    expect_rows(mtot_phase_dat(TauGrid::decade(), {}), load_every_row("phase_dat_mtotdev_decade.txt"), Bounds::identified_alpha,
                "phase_dat_mtotdev_decade", given_on_phase_dat(mtot_phase_dat));
}

TEST(ModifiedTotal, Stable32_1_60AppliesNoBiasFactor) {
    // The 1.60 octave runs with α identified (α = 1 at m = 128, 256) and with α = 0 print the same deviations.
    const auto identified = load_every_row("phase_dat_mtotdev_octave.txt");
    const auto alpha0 = load_every_row("phase_dat_mtotdev_octave_alpha0.txt");
    ASSERT_EQ(identified.size(), alpha0.size());
    bool alphas_differ = false;
    for (std::size_t i = 0; i < identified.size(); ++i) {
        EXPECT_EQ(identified[i].values.dev, alpha0[i].values.dev);
        alphas_differ = alphas_differ || identified[i].values.alpha != alpha0[i].values.alpha;
    }
    EXPECT_TRUE(alphas_differ);
    const Curve none = allan::modified_total_var(phase_dat(), 1.0, TauGrid::octave(), DataKind::phase, {}, GapOptions::strict(),
                                                 BiasCorrection::none);
    const Curve stable = mtot_phase_dat(TauGrid::octave(), {});
    for (std::size_t i = 0; i < none.size(); ++i) EXPECT_EQ(none[i].avar, stable[i].avar);
}

TEST(ModifiedTotal, PhaseDatAllTauOfStable32_1_53CarriesTheMtotBias) {
    const auto rows = load_every_row("phase_dat_mtotdev.txt");
    expect_rows_with_mtot_bias(mtot_phase_dat(TauGrid::explicit_list(cluster_sizes(rows)), IntervalOptions::none()), rows,
                               "phase_dat_mtotdev (1.53)");
}

TEST(TimeTotal, PhaseDatOctaveAndDecade) {
    expect_rows(ttot_phase_dat(TauGrid::octave(), {}), load_every_row("phase_dat_ttotdev_octave.txt"), Bounds::identified_alpha,
                "phase_dat_ttotdev_octave", given_on_phase_dat(ttot_phase_dat));
    expect_rows(ttot_phase_dat(TauGrid::decade(), {}), load_every_row("phase_dat_ttotdev_decade.txt"), Bounds::identified_alpha,
                "phase_dat_ttotdev_decade", given_on_phase_dat(ttot_phase_dat));
}

TEST(TimeTotal, PhaseDatAllTauCarriesTheMtotBias) {
    const auto rows = load_every_row("phase_dat_ttotdev_all.txt");
    expect_rows_with_mtot_bias(ttot_phase_dat(TauGrid::explicit_list(cluster_sizes(rows)), IntervalOptions::none()), rows,
                               "phase_dat_ttotdev_all");
}

TEST(TimeTotal, IsTauSquaredOverThreeTimesModifiedTotal) {
    // SP 1065 §5.2.13, same n and the same interval in relative terms.
    const Eigen::VectorXd x = phase_dat();
    const double tau0 = 2.5;
    const Curve m = allan::modified_total_var(x, tau0, TauGrid::octave(), DataKind::phase);
    const Curve t = allan::time_total_var(x, tau0, TauGrid::octave(), DataKind::phase);
    ASSERT_EQ(m.size(), t.size());
    for (std::size_t i = 0; i < m.size(); ++i) {
        EXPECT_EQ(m[i].n, t[i].n);
        EXPECT_REL_NEAR(t[i].avar, m[i].tau * m[i].tau / 3 * m[i].avar, 1e-13);
        EXPECT_REL_NEAR(t[i].ci_lo / t[i].dev(), m[i].ci_lo / m[i].dev(), 1e-13);
    }
}

TEST(HadamardTotal, PhaseDatOctaveWithBiasCorrection) {
    // Stable32's bias-corrected run, α identified: white FM (factor 0.995 beyond m = 1), then flicker PM at
    // m = 128, 256, where no factor applies. For flicker PM edf_htotdev takes SP 1065 Table 5 (16.5 degrees
    // of freedom at m = 256); Stable32's interval there implies 18.6, by a rule it does not publish, and is
    // 1.4 % narrower than ours (m = 128: 0.2 %, within the 1e-2 of the other rows).
    const Curve c = htot_phase_dat(TauGrid::octave(), {});
    EXPECT_EQ(c.bias_correction, BiasCorrection::stable32);
    for (const auto& p : c) EXPECT_DOUBLE_EQ(p.bias, p.m == 1 || p.alpha > 0 ? 1.0 : 0.995) << "m = " << p.m;
    expect_rows(c, load_every_row("phase_dat_htotdev_octave.txt"), Bounds::identified_alpha, "phase_dat_htotdev_octave",
                given_on_phase_dat(htot_phase_dat), {256});
}

TEST(HadamardTotal, OctaveOfTheEquivalentFrequencyDataWithoutBiasCorrection) {
    // Stable32 computed this table from the NBS14 frequency data with α = 2 given: no factor applies.
    const auto rows = load_every_row("phase_dat_htotdev_octave_nobias.txt");
    const Eigen::VectorXd y = load_series("stable32/nbs14_1000point_freq.txt");
    expect_rows(allan::hadamard_total_var(y, 1.0, TauGrid::octave(), DataKind::rate, IntervalOptions::with_alpha(2)), rows,
                Bounds::fixed_alpha, "phase_dat_htotdev_octave_nobias");
    // The same values from the phase data without the correction.
    expect_rows(allan::hadamard_total_var(phase_dat(), 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::none(),
                                          GapOptions::strict(), BiasCorrection::none),
                rows, Bounds::none, "phase_dat_htotdev_octave_nobias (phase data, BiasCorrection::none)");
}

TEST(HadamardTotal, IsTheOverlappingHadamardVarianceAtMEqualsOne) {
    const Eigen::VectorXd x = phase_dat();
    const Curve h = allan::hadamard_total_var(x, 1.0, TauGrid::explicit_list({1}), DataKind::phase);
    const Curve o = allan::overlapping_hadamard_var(x, 1.0, TauGrid::explicit_list({1}), DataKind::phase);
    EXPECT_EQ(h[0].n, o[0].n);
    EXPECT_REL_NEAR(h[0].avar, o[0].avar, 1e-14);
    EXPECT_REL_NEAR(h[0].dev(), 2.9439e-01, kFiveDigits);  // both Stable32 HTOTDEV tables
}

// ---------------------------------------------------------------------------------------------------------
// NBS14 (SP 1065 §4 test suite; nbs14_*_reference.csv)

TEST(TotalNbs14, TenPointFromPhaseAndFromFrequency) {
    const Eigen::VectorXd x = load_series("stable32/nbs14_10point_phase.txt");
    const Eigen::VectorXd y = load_series("stable32/nbs14_10point_freq.txt");
    const std::string csv = "nbs14_10point_reference.csv";
    const auto mtot = nbs14_values(csv, "mtotdev"), ttot = nbs14_values(csv, "ttotdev"), htot = nbs14_values(csv, "htotdev");
    const TauGrid grid = TauGrid::explicit_list({1, 2});
    MaxDeviation worst{"nbs14_10point (mtot, ttot, htot; phase and rate)"};
    for (DataKind kind : {DataKind::phase, DataKind::rate}) {
        SCOPED_TRACE(allan::to_string(kind));
        const Eigen::VectorXd& data = kind == DataKind::phase ? x : y;
        const Curve m = allan::modified_total_var(data, 1.0, grid, kind, IntervalOptions::none());
        const Curve t = allan::time_total_var(data, 1.0, grid, kind, IntervalOptions::none());
        // Published HTOTDEV carries the white-FM factor 0.995 at τ = 2 (OHDEV at τ = 1).
        const Curve h = allan::hadamard_total_var(data, 1.0, grid, kind, IntervalOptions::with_alpha(0));
        const Curve h_none = allan::hadamard_total_var(data, 1.0, grid, kind, IntervalOptions::none(), GapOptions::strict(),
                                                       BiasCorrection::none);
        for (std::size_t i = 0; i < 2; ++i) {
            EXPECT_REL_NEAR(m[i].dev(), mtot[i], kFiveDigits);
            EXPECT_REL_NEAR(t[i].dev(), ttot[i], kFiveDigits);
            EXPECT_REL_NEAR(h[i].dev(), htot[i], 1e-6);
            worst.dev = std::max({worst.dev, std::abs(m[i].dev() / mtot[i] - 1), std::abs(t[i].dev() / ttot[i] - 1),
                                  std::abs(h[i].dev() / htot[i] - 1)});
        }
        EXPECT_EQ(m[0].n, 8);
        EXPECT_EQ(m[1].n, 5);
        EXPECT_EQ(h[0].n, 7);
        EXPECT_EQ(h[1].n, 4);
        EXPECT_REL_NEAR(h_none[1].dev(), std::sqrt(0.995) * htot[1], 1e-6);
    }
}

TEST(TotalNbs14, ThousandPointFrequencyData) {
    const Eigen::VectorXd y = load_series("stable32/nbs14_1000point_freq.txt");
    const std::string csv = "nbs14_1000point_reference.csv";
    const TauGrid grid = TauGrid::explicit_list({1, 10, 100});
    const Curve m = allan::modified_total_var(y, 1.0, grid, DataKind::rate, IntervalOptions::none());
    const Curve t = allan::time_total_var(y, 1.0, grid, DataKind::rate, IntervalOptions::none());
    const Curve h = allan::hadamard_total_var(y, 1.0, grid, DataKind::rate, IntervalOptions::with_alpha(0));
    const auto mtot = nbs14_values(csv, "mtotdev"), ttot = nbs14_values(csv, "ttotdev"), htot = nbs14_values(csv, "htotdev");
    MaxDeviation worst{"nbs14_1000point (mtot, ttot, htot)"};
    for (std::size_t i = 0; i < 3; ++i) {
        SCOPED_TRACE("m = " + std::to_string(m[i].m));
        EXPECT_REL_NEAR(m[i].dev(), mtot[i], kFiveDigits);
        EXPECT_REL_NEAR(t[i].dev(), ttot[i], 5e-4);  // printed to 4 digits
        EXPECT_REL_NEAR(h[i].dev(), htot[i], 1e-6);
        worst.dev = std::max({worst.dev, std::abs(m[i].dev() / mtot[i] - 1), std::abs(t[i].dev() / ttot[i] - 1),
                              std::abs(h[i].dev() / htot[i] - 1)});
    }
    EXPECT_EQ(m[1].n, 1001 - 30 + 1);
    EXPECT_EQ(h[2].n, 1001 - 300);
}

// ---------------------------------------------------------------------------------------------------------
// Against the plain definitions

TEST(TotalPlainDefinition, SmallRandomSeriesEveryM) {
    const Eigen::VectorXd y = gaussian_white(41, 7) + Eigen::VectorXd::LinSpaced(41, 0.0, 3.0);  // with a drift
    const double tau0 = 0.5;
    const Eigen::VectorXd x = integrate(y, tau0);
    const std::vector<double> xs = to_vector(x), ys = to_vector(y);
    for (std::int64_t m = 1; m <= 14; ++m) {  // HTOT to m = 13
        SCOPED_TRACE("m = " + std::to_string(m));
        const TauGrid grid = TauGrid::explicit_list({m});
        const Plain mt = plain_mtot(xs, tau0, static_cast<std::size_t>(m));
        for (DataKind kind : {DataKind::rate, DataKind::phase}) {
            const Eigen::VectorXd& data = kind == DataKind::rate ? y : x;
            const Curve c = allan::modified_total_var(data, tau0, grid, kind, IntervalOptions::none());
            EXPECT_EQ(c[0].n, mt.n);
            EXPECT_REL_NEAR(c[0].avar, mt.var, 1e-11);
            if (m == 1 || m == 14) continue;  // HTOT is OHDEV at m = 1, has no window of 42 at m = 14
            const Plain ht = plain_htot(ys, static_cast<std::size_t>(m));
            const Curve h = allan::hadamard_total_var(data, tau0, grid, kind, IntervalOptions::none(), GapOptions::strict(),
                                                      BiasCorrection::none);
            EXPECT_EQ(h[0].n, ht.n);
            EXPECT_REL_NEAR(h[0].avar, ht.var, 1e-11);
        }
    }
}

TEST(TotalPlainDefinition, WindowsWithAGapAreLeftOut) {
    Eigen::VectorXd y = gaussian_white(60, 11);
    y(20) = NAN;
    std::vector<double> ys = to_vector(y);
    // Phase points of the rate data: x_k is known for k <= 20 and, up to an unknown constant, after it; the
    // definition's windows must not contain y_20, i.e. not the points x_20 and x_21 together.
    for (std::size_t m : {1u, 2u, 3u, 5u}) {
        SCOPED_TRACE("m = " + std::to_string(m));
        const TauGrid grid = TauGrid::explicit_list({static_cast<std::int64_t>(m)});
        // HTOT (rate windows of 3m samples): the plain loop drops windows holding the NaN by itself.
        if (m > 1) {
            const Plain ht = plain_htot(ys, m);
            const Curve h = allan::hadamard_total_var(y, 1.0, grid, DataKind::rate, IntervalOptions::none(), GapOptions::strict(),
                                                      BiasCorrection::none);
            EXPECT_EQ(h[0].n, ht.n);
            EXPECT_REL_NEAR(h[0].avar, ht.var, 1e-11);
            // The tolerant policy keeps the strict window rule for HTOT.
            const Curve t = allan::hadamard_total_var(y, 1.0, grid, DataKind::rate, IntervalOptions::none(),
                                                      GapOptions::tolerant(0.5), BiasCorrection::none);
            EXPECT_EQ(t[0].n, ht.n);
            EXPECT_EQ(t[0].avar, h[0].avar);
            EXPECT_EQ(t.gap_policy, allan::GapPolicy::strict);
        }
        // MTOT of phase data with a missing point.
        Eigen::VectorXd x = integrate(gaussian_white(60, 12), 1.0);
        x(33) = NAN;
        const Plain mt = plain_mtot(to_vector(x), 1.0, m);
        const Curve c = allan::modified_total_var(x, 1.0, grid, DataKind::phase, IntervalOptions::none());
        EXPECT_EQ(c[0].n, mt.n);
        EXPECT_REL_NEAR(c[0].avar, mt.var, 1e-10);
    }
}

TEST(TotalPlainDefinition, RateAndPhaseFormsAgreeAndAnOffsetChangesNothing) {
    const Eigen::VectorXd y = gaussian_white(3000, 21);
    const double tau0 = 0.2;
    const Eigen::VectorXd x = integrate(y, tau0);
    const Eigen::VectorXd shifted = y.array() + 6.4e6;
    for (Statistic stat : {Statistic::mtotdev, Statistic::ttotdev, Statistic::htotdev}) {
        SCOPED_TRACE(allan::to_string(stat));
        const Curve r = allan::detail::statistic_curve<double>(stat, y, tau0, TauGrid::octave(), DataKind::rate, IntervalOptions::none());
        const Curve p = allan::detail::statistic_curve<double>(stat, x, tau0, TauGrid::octave(), DataKind::phase, IntervalOptions::none());
        const Curve o = allan::detail::statistic_curve<double>(stat, shifted, tau0, TauGrid::octave(), DataKind::rate,
                                                               IntervalOptions::none());
        ASSERT_EQ(r.size(), p.size());
        for (std::size_t i = 0; i < r.size(); ++i) {
            EXPECT_EQ(r[i].n, p[i].n);
            EXPECT_REL_NEAR(r[i].avar, p[i].avar, 1e-9);
            EXPECT_REL_NEAR(o[i].avar, r[i].avar, 1e-7);  // docs/design.md §2
        }
    }
}

// ---------------------------------------------------------------------------------------------------------
// Bias corrections

TEST(TotalBias, TotvarFactorInClosedForm) {
    // Random-walk FM: α = −2 where identified; the corrected variance is the raw one over 1 − a·m/N_x.
    const Eigen::VectorXd y = integrate(gaussian_white(4000, 5), 1.0).head(4000);
    const std::int64_t points = 4001;
    const TauGrid grid = TauGrid::octave();
    const Curve raw = allan::total_var(y, 1.0, grid, DataKind::rate, IntervalOptions::none(), GapOptions::strict(), BiasCorrection::none);
    const Curve corrected = allan::total_var(y, 1.0, grid, DataKind::rate, IntervalOptions::none());
    EXPECT_EQ(raw.bias_correction, BiasCorrection::none);
    EXPECT_EQ(corrected.bias_correction, BiasCorrection::stable32);
    ASSERT_EQ(raw.size(), corrected.size());
    int corrected_points = 0;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        const auto& p = corrected[i];
        SCOPED_TRACE("m = " + std::to_string(p.m) + ", alpha " + std::to_string(p.alpha));
        EXPECT_NE(p.alpha_method, allan::NoiseIdMethod::none);  // identified although intervals are off
        const double a = p.alpha == -1 ? 1.0 / (3.0 * std::log(2.0)) : p.alpha == -2 ? 0.75 : 0.0;
        const double factor = 1.0 - a * static_cast<double>(p.m) / static_cast<double>(points);
        EXPECT_DOUBLE_EQ(p.bias, factor);
        EXPECT_REL_NEAR(p.avar, raw[i].avar / factor, 1e-14);
        EXPECT_EQ(raw[i].bias, 1.0);
        corrected_points += factor < 1;
    }
    EXPECT_GE(corrected_points, 8);
    // With α given, the factor is that of the given α, and the interval is the corrected value's.
    const Curve given = allan::total_var(y, 1.0, TauGrid::explicit_list({1000}), DataKind::rate, IntervalOptions::with_alpha(-1));
    const Curve given_raw = allan::total_var(y, 1.0, TauGrid::explicit_list({1000}), DataKind::rate,
                                             IntervalOptions::with_alpha(-1), GapOptions::strict(), BiasCorrection::none);
    const double factor = 1.0 - 1000.0 / (3.0 * std::log(2.0) * 4001.0);
    EXPECT_REL_NEAR(given[0].avar, given_raw[0].avar / factor, 1e-14);
    EXPECT_REL_NEAR(given[0].ci_lo, given_raw[0].ci_lo / std::sqrt(factor), 1e-14);
    EXPECT_REL_NEAR(given[0].ci_hi, given_raw[0].ci_hi / std::sqrt(factor), 1e-14);
    EXPECT_EQ(given[0].edf, given_raw[0].edf);
}

TEST(TotalBias, HtotvarFactorInClosedForm) {
    const Eigen::VectorXd x = phase_dat();
    const double a[3] = {-0.005, -0.149, -0.229};  // Howe et al. 2000: α = 0, −1, −2
    for (int alpha = 2; alpha >= -2; --alpha) {
        SCOPED_TRACE("alpha " + std::to_string(alpha));
        const Curve c = allan::hadamard_total_var(x, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::with_alpha(alpha));
        const Curve raw = allan::hadamard_total_var(x, 1.0, TauGrid::octave(), DataKind::phase, IntervalOptions::with_alpha(alpha),
                                                    GapOptions::strict(), BiasCorrection::none);
        for (std::size_t i = 0; i < c.size(); ++i) {
            const double factor = c[i].m == 1 || alpha > 0 ? 1.0 : 1.0 + a[-alpha];
            EXPECT_REL_NEAR(c[i].avar, raw[i].avar / factor, 1e-14);
        }
    }
}

TEST(TotalBias, CorrectedTotvarOfRandomWalkFmIsUnbiased) {
    // 400 records of random-walk FM, 512 samples each. At τ = T/4 and T/2 raw TOTVAR is low by 1 − 0.75·τ/T
    // (0.81, 0.63); the corrected mean must lie within 4 standard errors (from the spread of the 400 records)
    // of the expected Allan variance of the sampled random walk (expected_statistic), and the raw mean more
    // than 4 standard errors below it.
    const allan::Term rw = allan::RandomWalk::from_density(0.3);
    const std::int64_t count = 512, runs = 400;
    const std::vector<std::int64_t> ms = {128, 256};
    std::vector<double> sum(ms.size(), 0), sum_sq(ms.size(), 0), raw_sum(ms.size(), 0), raw_sq(ms.size(), 0);
    for (std::int64_t run = 0; run < runs; ++run) {
        const Eigen::VectorXd y = allan::simulate(rw, 1.0, count, 1000 + static_cast<std::uint64_t>(run));
        const Curve c = allan::total_var(y, 1.0, TauGrid::explicit_list(ms), DataKind::rate, IntervalOptions::with_alpha(-2));
        const Curve r = allan::total_var(y, 1.0, TauGrid::explicit_list(ms), DataKind::rate, IntervalOptions::none(),
                                         GapOptions::strict(), BiasCorrection::none);
        for (std::size_t j = 0; j < ms.size(); ++j) {
            sum[j] += c[j].avar;
            sum_sq[j] += c[j].avar * c[j].avar;
            raw_sum[j] += r[j].avar;
            raw_sq[j] += r[j].avar * r[j].avar;
        }
    }
    for (std::size_t j = 0; j < ms.size(); ++j) {
        SCOPED_TRACE("m = " + std::to_string(ms[j]));
        const double expected = allan::expected_statistic(rw, Statistic::oadev, ms[j], 1.0);
        const double n = static_cast<double>(runs);
        const double mean = sum[j] / n, se = std::sqrt((sum_sq[j] / n - mean * mean) / (n - 1));
        const double raw_mean = raw_sum[j] / n, raw_se = std::sqrt((raw_sq[j] / n - raw_mean * raw_mean) / (n - 1));
        std::printf("[ totvar bias ] m = %ld: corrected/AVAR %.3f ± %.3f, raw/AVAR %.3f ± %.3f, 1 - 0.75 m/N_x = %.3f\n",
                    static_cast<long>(ms[j]), mean / expected, se / expected, raw_mean / expected, raw_se / expected,
                    1 - 0.75 * static_cast<double>(ms[j]) / static_cast<double>(count + 1));
        EXPECT_LT(std::abs(mean - expected), 4 * se);
        EXPECT_LT(raw_mean, expected - 4 * raw_se);
    }
}

// ---------------------------------------------------------------------------------------------------------
// EDF and bad input

TEST(TotalEdf, FitsAndTheirLimits) {
    // MTOT: the modified Allan EDF up to m = 8, the fit b·N/m − c beyond (white FM 1.33, 1.89).
    EXPECT_DOUBLE_EQ(allan::edf_mtotdev(0, 8, 1001), allan::edf_greenhall(0, 2, 8, 1001, true, true));
    EXPECT_DOUBLE_EQ(allan::edf_mtotdev(0, 16, 1001), 1.33 * 1001.0 / 16.0 - 1.89);
    EXPECT_DOUBLE_EQ(allan::edf_mtotdev(-2, 100, 1001), 0.79 * 10.01 - 0.37);
    // HTOT: SP 1065 Table 5 below m = 16 and for PM noise, the fit (T/τ)/(b0 + b1·τ/T) beyond (white FM 0.559, 1.004).
    EXPECT_DOUBLE_EQ(allan::edf_htotdev(0, 1, 1001), (3.0 * 1000 / 2 - 2.0 * 999 / 1001) * 4.0 / 9.0);
    EXPECT_DOUBLE_EQ(allan::edf_htotdev(2, 64, 1001), 1002.0 * (1001 - 128) / (2.0 * (1001 - 64)));
    const double r = 1001.0 / 32;
    EXPECT_DOUBLE_EQ(allan::edf_htotdev(0, 32, 1001), r / (0.559 + 1.004 / r));
    EXPECT_DOUBLE_EQ(allan::edf_htotdev(-1, 32, 1001), r / (0.868 + 1.140 / r));
    for (int alpha = -2; alpha <= 2; ++alpha)
        for (std::int64_t m : {1, 5, 16, 100, 333}) {
            EXPECT_GE(allan::edf_mtotdev(alpha, m, 1001), 1.0);
            EXPECT_GE(allan::edf_htotdev(alpha, m, 1001), 1.0);
        }
    EXPECT_THROW(allan::edf_mtotdev(3, 1, 100), allan::invalid_argument);
    EXPECT_THROW(allan::edf_mtotdev(0, 0, 100), allan::invalid_argument);
    EXPECT_THROW(allan::edf_mtotdev(0, 34, 100), allan::invalid_argument);
    EXPECT_THROW(allan::edf_htotdev(-3, 1, 100), allan::invalid_argument);
    EXPECT_THROW(allan::edf_htotdev(0, 33, 99), allan::invalid_argument);
}

TEST(TotalBadInput, ClearErrors) {
    const Eigen::VectorXd x = phase_dat();
    // An explicit m beyond the last window: invalid_argument naming m and the statistic.
    try {
        allan::modified_total_var(x, 1.0, TauGrid::explicit_list({334}), DataKind::phase);
        ADD_FAILURE() << "m = 334 accepted";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("334"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("mtotdev"), std::string::npos) << e.what();
    }
    EXPECT_EQ(allan::modified_total_var(x, 1.0, TauGrid::explicit_list({333}), DataKind::phase)[0].n, 3);
    EXPECT_THROW(allan::hadamard_total_var(x, 1.0, TauGrid::explicit_list({334}), DataKind::phase), allan::invalid_argument);
    EXPECT_EQ(allan::hadamard_total_var(x, 1.0, TauGrid::explicit_list({333}), DataKind::phase)[0].n, 2);
    EXPECT_THROW(allan::time_total_var(x, 0.0, TauGrid::octave(), DataKind::phase), allan::invalid_argument);
    EXPECT_THROW(allan::hadamard_total_var(Eigen::VectorXd::Zero(2), 1.0, TauGrid::octave(), DataKind::phase),
                 allan::invalid_argument);
}

}  // namespace
