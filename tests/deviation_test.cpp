// Every statistic against Stable32 (tests/data/stable32/SOURCE.md): deviations to 5 digits with n exact,
// noise type α equal to Stable32's, and interval bounds to 1e-3 (α fixed as Stable32 had it) or 1e-2
// (α identified here).

#include <allan/deviation.hpp>

#include "support/brute_force.hpp"
#include "support/random.hpp"
#include "support/reference.hpp"
#include "support/stable32.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include <ostream>
#include <limits>
#include <map>
#include <utility>
#include <vector>
#include <string>

namespace {

using allan::Curve;
using allan::DataKind;
using allan::IntervalOptions;
using allan::Statistic;
using allan::TauGrid;
using namespace allan::test;

enum class Check {
    values,            // dev and n only (Stable32 "all tau" runs without intervals)
    alpha_fixed_0,     // Stable32 run with α = 0 forced: bounds to 1e-3
    alpha_identified,  // Stable32 identified α: ours must be equal, bounds to 1e-2
    // As alpha_identified, except at the τ with fewer than 30 points (B1 fallback): Stable32's TOTDEV
    // there gives α that differs from its own OADEV α at the same τ of the same data (TIC m = 8192: 0 vs
    // 1), by a rule it does not publish; on those rows the bounds are checked with Stable32's α.
    alpha_identified_except_b1
};

struct Case {
    const char* reference;
    Statistic stat;
    const char* input;
    DataKind kind;
    double tau0;
    Check check;
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
    std::string name = info.param.reference;
    for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return name.substr(name.find('_') + 1);
}

class Stable32Reference : public testing::TestWithParam<Case> {};

TEST_P(Stable32Reference, Matches) {
    const Case& k = GetParam();
    const auto ref = load_stable32(std::string("stable32/") + k.reference);
    const IntervalOptions intervals = k.check == Check::values          ? IntervalOptions::none()
                                      : k.check == Check::alpha_fixed_0 ? IntervalOptions::with_alpha(0)
                                                                        : IntervalOptions::at(0.683);
    // Stable32's all-τ runs, without intervals, apply no bias correction to TOTDEV (its PHASE.DAT table is
    // the plain total deviation at every m, whatever α our B1 finds there); the runs with intervals do.
    const allan::BiasCorrection bias = k.check == Check::values ? allan::BiasCorrection::none : allan::BiasCorrection::stable32;
    const Curve c = allan::statistic_curve(k.stat, load_series(std::string("stable32/") + k.input), k.tau0,
                                           TauGrid::explicit_list(cluster_sizes_of(ref)), k.kind, intervals,
                                           allan::GapOptions::strict(), bias);
    if (k.check == Check::values) {
        expect_matches_stable32(c, ref);
    } else if (k.check == Check::alpha_fixed_0 && k.stat == Statistic::totdev) {
        // SP 1065 Table 7 gives 1.5·N_x/m degrees of freedom for white FM, more than the n = N_x − 2 terms
        // at m = 1, which no sum of n squares can have: there the interval is the one of EDF = n.
        expect_matches_stable32(c, ref);
        for (std::size_t i = 0; i < ref.size(); ++i) {
            SCOPED_TRACE("m = " + std::to_string(ref[i].m));
            const double table = allan::edf_totdev(0, ref[i].m, 1001);
            const double edf = std::min(table, static_cast<double>(ref[i].n));
            EXPECT_DOUBLE_EQ(c[i].edf, edf);
            if (table > static_cast<double>(ref[i].n)) {
                const allan::ConfidenceInterval ci = allan::chi_square_interval(c[i].dev(), edf, 0.683);
                EXPECT_DOUBLE_EQ(c[i].ci_lo, ci.lo);
                EXPECT_DOUBLE_EQ(c[i].ci_hi, ci.hi);
            } else {
                EXPECT_REL_NEAR(c[i].ci_lo, ref[i].lo, 1e-3);
                EXPECT_REL_NEAR(c[i].ci_hi, ref[i].hi, 1e-3);
            }
        }
    } else if (k.check != Check::alpha_identified_except_b1) {
        expect_intervals_match_stable32(c, ref, k.check == Check::alpha_fixed_0 ? 1e-3 : 1e-2);
    } else {
        expect_matches_stable32(c, ref);
        ASSERT_EQ(c.size(), ref.size());
        for (std::size_t i = 0; i < ref.size(); ++i) {
            SCOPED_TRACE("m = " + std::to_string(ref[i].m));
            double lo = c[i].ci_lo, hi = c[i].ci_hi;
            if (c[i].alpha_method == allan::NoiseIdMethod::b1_ratio || c[i].alpha_method == allan::NoiseIdMethod::carried) {
                const Curve given = allan::statistic_curve(k.stat, load_series(std::string("stable32/") + k.input), k.tau0,
                                                           TauGrid::explicit_list({ref[i].m}), k.kind,
                                                           IntervalOptions::with_alpha(ref[i].alpha));
                lo = given[0].ci_lo;
                hi = given[0].ci_hi;
            } else {
                EXPECT_EQ(c[i].alpha, ref[i].alpha);
            }
            EXPECT_REL_NEAR(lo, ref[i].lo, 1e-2);
            EXPECT_REL_NEAR(hi, ref[i].hi, 1e-2);
        }
    }
}

// Keeps test names readable in CTest's listing.
void PrintTo(const Case& k, std::ostream* os) { *os << k.reference; }

constexpr DataKind phase = DataKind::phase, rate = DataKind::rate;
constexpr const char* phase_dat = "PHASE.DAT";
constexpr const char* gps = "gps_1pps_phase_data.txt.gz";
constexpr const char* tic = "tic_phase.txt.gz";
constexpr const char* pink = "pink_frequency.txt";

INSTANTIATE_TEST_SUITE_P(
    PhaseDat, Stable32Reference,
    testing::Values(Case{"phase_dat_adev_octave.txt", Statistic::adev, phase_dat, phase, 1, Check::alpha_fixed_0},
                    Case{"phase_dat_oadev_octave.txt", Statistic::oadev, phase_dat, phase, 1, Check::alpha_fixed_0},
                    Case{"phase_dat_mdev_octave.txt", Statistic::mdev, phase_dat, phase, 1, Check::alpha_fixed_0},
                    Case{"phase_dat_tdev_octave.txt", Statistic::tdev, phase_dat, phase, 1, Check::alpha_fixed_0},
                    Case{"phase_dat_hdev_octave.txt", Statistic::hdev, phase_dat, phase, 1, Check::alpha_fixed_0},
                    Case{"phase_dat_ohdev_octave.txt", Statistic::ohdev, phase_dat, phase, 1, Check::alpha_fixed_0},
                    Case{"phase_dat_totdev_octave.txt", Statistic::totdev, phase_dat, phase, 1, Check::alpha_fixed_0},
                    Case{"phase_dat_adev.txt", Statistic::adev, phase_dat, phase, 1, Check::values},
                    Case{"phase_dat_oadev.txt", Statistic::oadev, phase_dat, phase, 1, Check::values},
                    Case{"phase_dat_mdev.txt", Statistic::mdev, phase_dat, phase, 1, Check::values},
                    Case{"phase_dat_tdev.txt", Statistic::tdev, phase_dat, phase, 1, Check::values},
                    Case{"phase_dat_hdev.txt", Statistic::hdev, phase_dat, phase, 1, Check::values},
                    Case{"phase_dat_ohdev.txt", Statistic::ohdev, phase_dat, phase, 1, Check::values},
                    Case{"phase_dat_totdev.txt", Statistic::totdev, phase_dat, phase, 1, Check::values}),
    case_name);

INSTANTIATE_TEST_SUITE_P(
    Gps1pps, Stable32Reference,
    testing::Values(Case{"stable32_ADEV_decade.txt", Statistic::adev, gps, phase, 1, Check::alpha_identified},
                    Case{"stable32_OADEV_octave.txt", Statistic::oadev, gps, phase, 1, Check::alpha_identified},
                    Case{"stable32_MDEV_octave.txt", Statistic::mdev, gps, phase, 1, Check::alpha_identified},
                    Case{"stable32_TDEV_octave.txt", Statistic::tdev, gps, phase, 1, Check::alpha_identified},
                    Case{"stable32_HDEV_octave.txt", Statistic::hdev, gps, phase, 1, Check::alpha_identified},
                    Case{"stable32_OHDEV_octave.txt", Statistic::ohdev, gps, phase, 1, Check::alpha_identified},
                    Case{"stable32_TOTDEV_octave.txt", Statistic::totdev, gps, phase, 1, Check::alpha_identified_except_b1}),
    case_name);

INSTANTIATE_TEST_SUITE_P(
    KeysightTic, Stable32Reference,
    testing::Values(Case{"tic_adev.txt", Statistic::adev, tic, phase, 1, Check::values},
                    Case{"tic_oadev.txt", Statistic::oadev, tic, phase, 1, Check::alpha_identified},
                    Case{"tic_mdev.txt", Statistic::mdev, tic, phase, 1, Check::alpha_identified},
                    Case{"tic_tdev.txt", Statistic::tdev, tic, phase, 1, Check::alpha_identified},
                    Case{"tic_hdev.txt", Statistic::hdev, tic, phase, 1, Check::alpha_identified},
                    Case{"tic_ohdev.txt", Statistic::ohdev, tic, phase, 1, Check::alpha_identified},
                    Case{"tic_totdev.txt", Statistic::totdev, tic, phase, 1, Check::alpha_identified_except_b1}),
    case_name);

INSTANTIATE_TEST_SUITE_P(
    PinkFrequency, Stable32Reference,
    testing::Values(Case{"pink_adev.txt", Statistic::adev, pink, rate, 42, Check::values},
                    Case{"pink_oadev.txt", Statistic::oadev, pink, rate, 42, Check::values},
                    Case{"pink_mdev.txt", Statistic::mdev, pink, rate, 42, Check::values},
                    Case{"pink_tdev.txt", Statistic::tdev, pink, rate, 42, Check::values},
                    Case{"pink_hdev.txt", Statistic::hdev, pink, rate, 42, Check::values},
                    Case{"pink_ohdev.txt", Statistic::ohdev, pink, rate, 42, Check::values},
                    Case{"pink_totdev_alpha0.txt", Statistic::totdev, pink, rate, 42, Check::values},
                    // This Stable32 run took τ0 = 1 s (its Tau column equals AF).
                    Case{"pink_s32_oadev_octave.txt", Statistic::oadev, pink, rate, 1, Check::alpha_identified}),
    case_name);

// --- every statistic against its definition, evaluated directly (tests/support/brute_force.hpp) ------

Eigen::VectorXd with_gaps(Eigen::VectorXd v) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (Eigen::Index k : {0, 17, 18, 19, 100, 250, 251, 400, 401, 402, 403, 404, 405, 599}) v(k) = nan;
    for (Eigen::Index k = 300; k < 340; ++k) v(k) = nan;
    return v;
}

void expect_matches_definition(Statistic stat, const Eigen::VectorXd& data, DataKind kind, double tau0) {
    SCOPED_TRACE(std::string(allan::to_string(stat)) + " of " + allan::to_string(kind) + " data");
    // The definitions are of the sums as they stand: no bias correction.
    const Curve c = allan::statistic_curve(stat, data, tau0, TauGrid::all(), kind, IntervalOptions::none(),
                                           allan::GapOptions::strict(), allan::BiasCorrection::none);
    ASSERT_GT(c.size(), 10u);
    for (const allan::CurvePoint& p : c) {
        const BruteForce b = kind == DataKind::phase ? brute_force_phase(stat, data, tau0, p.m)
                                                     : brute_force_rate(stat, data, tau0, p.m);
        EXPECT_EQ(p.n, b.n) << "m = " << p.m;
        EXPECT_REL_NEAR(p.avar, b.var, 1e-9) << "m = " << p.m;
    }
}

TEST(Definition, EveryStatisticWithoutGaps) {
    const Eigen::VectorXd y = gaussian_white(500, 5);
    const Eigen::VectorXd x = load_series("stable32/PHASE.DAT").head(500);
    for (Statistic stat : allan::difference_statistics) {
        expect_matches_definition(stat, y, DataKind::rate, 0.5);
        expect_matches_definition(stat, x, DataKind::phase, 2.0);
    }
}

TEST(Definition, EveryStatisticWithGaps) {
    const Eigen::VectorXd y = with_gaps(gaussian_white(600, 21));
    const Eigen::VectorXd x = with_gaps(load_series("stable32/PHASE.DAT").head(600));
    for (Statistic stat : allan::difference_statistics) {
        expect_matches_definition(stat, y, DataKind::rate, 1.0);
        expect_matches_definition(stat, x, DataKind::phase, 1.0);
    }
}

// --- NBS14 published values (NIST SP 1065 pp. 107–108; tests/data/stable32/nbs14_*_reference.csv) ------

struct Published {
    Statistic stat;
    double dev[3];
};

TEST(Nbs14, ThousandPointSetEveryStatistic) {
    const Eigen::VectorXd y = load_series("stable32/nbs14_1000point_freq.txt");
    const Eigen::VectorXd x = load_series("stable32/PHASE.DAT");  // its phase, [0, cumsum(y − ȳ)]
    const Published table[] = {{Statistic::adev, {0.2922319, 0.09965736, 0.03897804}},
                               {Statistic::oadev, {0.2922319, 0.09159953, 0.03241343}},
                               {Statistic::mdev, {0.2922319, 0.06172376, 0.02170921}},
                               {Statistic::tdev, {0.1687202, 0.3563623, 1.253382}},
                               {Statistic::hdev, {0.2943883, 0.1052754, 0.0391086}},
                               {Statistic::ohdev, {0.2943883, 0.09581083, 0.03237638}},
                               {Statistic::totdev, {0.2922319, 0.09134743, 0.0340653}}};
    for (const Published& row : table) {
        SCOPED_TRACE(allan::to_string(row.stat));
        for (DataKind kind : {DataKind::rate, DataKind::phase}) {
            const Curve c = allan::statistic_curve(row.stat, kind == DataKind::rate ? y : x, 1.0,
                                                   TauGrid::explicit_list({1, 10, 100}), kind, IntervalOptions::none());
            for (int i = 0; i < 3; ++i) EXPECT_REL_NEAR(c[static_cast<std::size_t>(i)].dev(), row.dev[i], 1e-6);
        }
    }
}

TEST(Nbs14, TenPointSetEveryStatistic) {
    const Eigen::VectorXd x = load_series("stable32/nbs14_10point_phase.txt");
    const Eigen::VectorXd y = load_series("stable32/nbs14_10point_freq.txt");
    const Published table[] = {{Statistic::adev, {91.22945, 115.8082, 0}},  {Statistic::oadev, {91.22945, 85.95287, 0}},
                               {Statistic::mdev, {91.22945, 74.78849, 0}},  {Statistic::tdev, {52.67135, 86.35831, 0}},
                               {Statistic::hdev, {70.80608, 116.798, 0}},   {Statistic::ohdev, {70.80607, 85.61487, 0}},
                               {Statistic::totdev, {91.22945, 93.90379, 0}}};
    for (const Published& row : table) {
        SCOPED_TRACE(allan::to_string(row.stat));
        for (DataKind kind : {DataKind::rate, DataKind::phase}) {
            const Curve c = allan::statistic_curve(row.stat, kind == DataKind::rate ? y : x, 1.0,
                                                   TauGrid::explicit_list({1, 2}), kind, IntervalOptions::none());
            EXPECT_REL_NEAR(c[0].dev(), row.dev[0], 1e-6);
            EXPECT_REL_NEAR(c[1].dev(), row.dev[1], 1e-6);
        }
    }
}

// --- identities and invariances of every statistic ------------------------------------------------

TEST(Identity, TdevIsTauOverRootThreeTimesMdev) {
    const Eigen::VectorXd x = load_series("stable32/gps_1pps_phase_data.txt.gz");
    const Curve m = allan::statistic_curve(Statistic::mdev, x, 1.0, TauGrid::octave(), DataKind::phase);
    const Curve t = allan::statistic_curve(Statistic::tdev, x, 1.0, TauGrid::octave(), DataKind::phase);
    ASSERT_EQ(m.size(), t.size());
    for (std::size_t i = 0; i < m.size(); ++i) {
        EXPECT_REL_NEAR(t[i].dev(), m[i].tau / std::sqrt(3.0) * m[i].dev(), 1e-12);
        EXPECT_REL_NEAR(t[i].ci_lo, m[i].tau / std::sqrt(3.0) * m[i].ci_lo, 1e-12);
        EXPECT_EQ(t[i].alpha, m[i].alpha);
    }
}

TEST(Invariance, EveryStatisticSameFromRateAndFromItsPhase) {
    const Eigen::VectorXd y = gaussian_white(3000, 8);
    const double tau0 = 0.25;
    Eigen::VectorXd x(y.size() + 1);
    x(0) = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) x(k + 1) = x(k) + tau0 * y(k);
    for (Statistic stat : allan::difference_statistics) {
        SCOPED_TRACE(allan::to_string(stat));
        const Curve r = allan::statistic_curve(stat, y, tau0, TauGrid::octave(), DataKind::rate, IntervalOptions::none());
        const Curve p = allan::statistic_curve(stat, x, tau0, TauGrid::octave(), DataKind::phase, IntervalOptions::none());
        ASSERT_EQ(r.size(), p.size());
        for (std::size_t i = 0; i < r.size(); ++i) {
            EXPECT_EQ(r[i].n, p[i].n);
            // Phase data in s give dimensionless variances; rate data in u give u²: y was in "1/s · s".
            EXPECT_REL_NEAR(r[i].avar, p[i].avar, 1e-9);
        }
    }
}

TEST(Invariance, EveryStatisticIgnoresAnEcefSizedOffset) {
    const Eigen::VectorXd y = gaussian_white(20000, 9);
    const Eigen::VectorXd shifted = y.array() + 6.4e6;
    for (Statistic stat : allan::difference_statistics) {
        SCOPED_TRACE(allan::to_string(stat));
        for (DataKind kind : {DataKind::rate, DataKind::phase}) {
            const Curve a = allan::statistic_curve(stat, y, 1.0, TauGrid::octave(), kind, IntervalOptions::none());
            const Curve b = allan::statistic_curve(stat, shifted, 1.0, TauGrid::octave(), kind, IntervalOptions::none());
            ASSERT_EQ(a.size(), b.size());
            for (std::size_t i = 0; i < a.size(); ++i) EXPECT_REL_NEAR(b[i].dev(), a[i].dev(), 1e-7);
        }
    }
}

TEST(Precision, ModifiedRangeSumsStayExactOnALargeFrequencyOffset) {
    // White FM phase on a large frequency offset (50 units per sample): the prefix sums of x reach 1e12
    // times the terms; the double-double prefix keeps MDEV to 1e-9 of a direct evaluation (a plain double
    // prefix is off by up to 5e-7 here).
    const Eigen::VectorXd y = gaussian_white(400000, 10);
    Eigen::VectorXd x(y.size() + 1);
    x(0) = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) x(k + 1) = x(k) + 50.0 + y(k);
    const Curve c = allan::statistic_curve(Statistic::mdev, x, 1.0, TauGrid::explicit_list({1, 2, 3, 8}),
                                           DataKind::phase, IntervalOptions::none());
    for (const allan::CurvePoint& p : c) EXPECT_REL_NEAR(p.avar, brute_force_phase(Statistic::mdev, x, 1.0, p.m).var, 1e-9);
}

// --- the intervals are honest: coverage over simulated white FM ------------------------------------

// Exact MVAR of unit white rate noise at m (σ_y = 1): the term of SP 1065 eq. 16 is Σ c_l·y_l with
// c from its double sum, so E[term²] = Σ c_l², and MVAR = Σ c_l² / (2m⁴).
double white_fm_mvar(std::int64_t m) {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(3 * m);
    for (std::int64_t i = 0; i < m; ++i)
        for (std::int64_t k = i; k < i + m; ++k) {
            c(k + m) += 1;
            c(k) -= 1;
        }
    const double md = static_cast<double>(m);
    return c.squaredNorm() / (2 * md * md * md * md);
}

// Coverage of the true deviation by each point's interval, over `runs` simulated white FM series of 1000
// samples (σ_y = 1, so AVAR = HVAR = 1/m).
std::map<std::pair<Statistic, std::int64_t>, double> white_fm_coverage(const std::vector<Statistic>& stats,
                                                                        const std::vector<std::int64_t>& ms, int runs) {
    std::map<std::pair<Statistic, std::int64_t>, double> covered;
    for (int run = 0; run < runs; ++run) {
        const Eigen::VectorXd y = gaussian_white(1000, 1000 + static_cast<std::uint64_t>(run));
        for (Statistic stat : stats) {
            const Curve c = allan::statistic_curve(stat, y, 1.0, TauGrid::explicit_list(ms));
            for (const allan::CurvePoint& p : c) {
                const double truth = std::sqrt(stat == Statistic::mdev ? white_fm_mvar(p.m) : 1.0 / static_cast<double>(p.m));
                if (p.ci_lo <= truth && truth <= p.ci_hi) covered[{stat, p.m}] += 1.0 / runs;
            }
        }
    }
    return covered;
}

constexpr int kRuns = 2000;

TEST(Coverage, IntervalsCoverTheTrueDeviationAtTheirConfidence) {
    // The bound asked of the intervals: 68.3 % ± 5 % (4 binomial standard errors of 2000 runs are 4.2 %). The overlapping
    // estimators sit at the top of it at m = 8 (72 % for OHDEV): Greenhall's EDF is conservative there.
    const std::vector<Statistic> stats = {Statistic::adev,  Statistic::oadev, Statistic::mdev,
                                          Statistic::hdev,  Statistic::ohdev, Statistic::totdev};
    const auto covered = white_fm_coverage(stats, {8, 64}, kRuns);
    for (Statistic stat : stats)
        for (std::int64_t m : {8, 64})
            EXPECT_NEAR(covered.at({stat, m}), 0.683, 0.05) << allan::to_string(stat) << " at m = " << m;
}

TEST(Coverage, AtOneSampleStable32IntervalsAreAsNarrowAsTheirEdfPredicts) {
    // At m = 1 every Allan-family estimator of N_x = 1001 points is the mean of M = 999 squared first
    // differences of white y, whose exact EDF is 2M²/(3M − 1) = 666. Stable32 (and so this library, which
    // reproduces it) uses 782 (Greenhall's algorithm) and, for TOTDEV, SP 1065 Table 7's 1.5·N/m = 1502:
    // the 68.3 % intervals then cover less often, by exactly what χ² with 666 degrees of freedom predicts.
    const auto covered = white_fm_coverage({Statistic::oadev, Statistic::totdev}, {1}, kRuns);
    const Eigen::VectorXd y = gaussian_white(1000, 1);
    const double M = 999, exact = 2 * M * M / (3 * M - 1);
    for (Statistic stat : {Statistic::oadev, Statistic::totdev}) {
        const double used = allan::statistic_curve(stat, y, 1.0, TauGrid::explicit_list({1}))[0].edf;
        const boost::math::chi_squared used_chi2(used), true_chi2(exact);
        // The interval covers σ² iff χ²_used(lo) <= used·s²/σ² <= χ²_used(hi), and used·s²/σ² ≈ (used/exact)·χ²_exact.
        const double lo = quantile(used_chi2, (1 - 0.683) / 2) * exact / used;
        const double hi = quantile(used_chi2, (1 + 0.683) / 2) * exact / used;
        const double predicted = cdf(true_chi2, hi) - cdf(true_chi2, lo);
        EXPECT_NEAR(covered.at({stat, 1}), predicted, 4 * std::sqrt(0.25 / kRuns)) << allan::to_string(stat);
        EXPECT_LT(covered.at({stat, 1}), 0.683 - 0.03) << allan::to_string(stat);
    }
}

}  // namespace
