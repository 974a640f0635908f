// Noise identification as a function of the data and τ only: each τ alone gives what it gives
// inside any list, and at the long τ of long series the interval is never narrower than the true noise
// type allows.

#include <allan/deviation.hpp>
#include <allan/edf.hpp>
#include <allan/expected_statistic.hpp>
#include <allan/variance.hpp>

#include "support/random.hpp"
#include "support/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>

namespace {

using allan::Curve;
using allan::DataKind;
using allan::IntervalOptions;
using allan::NoiseIdMethod;
using allan::Statistic;
using allan::TauGrid;
using namespace allan::test;

struct Dataset {
    const char* file;
    DataKind kind;
};

// The Stable32 reference inputs: long phase records with PM and FM types (GPS 1PPS, TIC), simulated
// flicker FM as rate data whose octave grid ends in the carried rung (pink), and PHASE.DAT.
constexpr Dataset kDatasets[] = {{"gps_1pps_phase_data.txt.gz", DataKind::phase},
                                 {"tic_phase.txt.gz", DataKind::phase},
                                 {"pink_frequency.txt", DataKind::rate},
                                 {"PHASE.DAT", DataKind::phase}};

void expect_same_point(const allan::CurvePoint& alone, const allan::CurvePoint& listed, const char* list) {
    SCOPED_TRACE(std::string("m = ") + std::to_string(alone.m) + " alone and in the " + list + " list");
    EXPECT_EQ(alone.alpha, listed.alpha);
    EXPECT_EQ(alone.alpha_method, listed.alpha_method);
    EXPECT_EQ(alone.edf, listed.edf);  // bitwise: the same computation, whatever else was asked
    EXPECT_EQ(alone.ci_lo, listed.ci_lo);
    EXPECT_EQ(alone.ci_hi, listed.ci_hi);
}

TEST(NoiseIdGrid, EachTauAloneGivesWhatItGivesInTheOctaveAndDecadeLists) {
    for (const Dataset& d : kDatasets) {
        const Eigen::VectorXd data = load_series(std::string("stable32/") + d.file);
        for (Statistic stat : allan::difference_statistics) {
            SCOPED_TRACE(std::string(d.file) + ", " + allan::to_string(stat));
            const Curve octave = allan::statistic_curve(stat, data, 1.0, TauGrid::octave(), d.kind);
            const Curve decade = allan::statistic_curve(stat, data, 1.0, TauGrid::decade(), d.kind);
            std::map<std::int64_t, const char*> seen;
            for (const Curve* list : {&octave, &decade}) {
                for (const allan::CurvePoint& p : *list) {
                    const Curve alone = allan::statistic_curve(stat, data, 1.0, TauGrid::explicit_list({p.m}), d.kind);
                    ASSERT_EQ(alone.size(), 1u);
                    expect_same_point(alone[0], p, list == &octave ? "octave" : "decade");
                }
            }
        }
    }
}

// A series of N rate samples of one FM type, and the Allan variance that type gives at m.
struct FmType {
    const char* name;
    int alpha;
    Eigen::VectorXd (*make)(Eigen::Index n, std::uint64_t seed);
    allan::Term term;
};

Eigen::VectorXd white(Eigen::Index n, std::uint64_t seed) { return gaussian_white(n, seed); }
Eigen::VectorXd random_walk(Eigen::Index n, std::uint64_t seed) {
    Eigen::VectorXd w = gaussian_white(n, seed);
    for (Eigen::Index k = 1; k < n; ++k) w(k) += w(k - 1);
    return w;
}

// 5e5 samples of white or random-walk FM at m = n/clusters: over 30 seeds, never a PM type, an EDF below
// twice the true type's, and the 68.3 % intervals covering the true deviation at their nominal rate.
void expect_fm_sized_intervals(std::int64_t clusters) {
    constexpr Eigen::Index n = 500000;
    const std::int64_t m = n / clusters;
    const FmType types[] = {{"white FM", 0, white, allan::WhiteNoise{1.0}},
                            {"random-walk FM", -2, random_walk, allan::RandomWalk{1.0}}};
    for (const FmType& type : types) {
        SCOPED_TRACE(type.name);
        const double true_edf = allan::edf_greenhall(type.alpha, 2, m, n + 1, true, false);
        const double truth = std::sqrt(allan::expected_statistic(type.term, Statistic::oadev, m, 1.0));
        int covered = 0;
        constexpr int seeds = 30;
        for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
            const Curve c = allan::overlapping_avar(type.make(n, seed), 1.0, TauGrid::explicit_list({m}));
            const allan::CurvePoint& p = c[0];
            EXPECT_LE(p.alpha, 0) << "seed " << seed << ": " << allan::to_string(p.alpha_method);
            EXPECT_LT(p.edf, 2.0 * true_edf) << "seed " << seed << ", alpha " << p.alpha;
            covered += p.ci_lo <= truth && truth <= p.ci_hi;
        }
        // Coverage of the 68.3 % intervals over the seeds: binomial, 3 standard deviations below nominal.
        EXPECT_GE(covered, static_cast<int>(seeds * (0.683 - 3.0 * std::sqrt(0.683 * 0.317 / seeds))));
    }
}

TEST(NoiseIdSanity, LongWhiteAndRandomWalkFmAtNOverFiftyNeverGetAPmSizedInterval) {
    // 50 clusters: the lag-1 method decides from 50 points, where 2ρ has a standard error of ≈ 0.28 and a
    // PM verdict (EDF of order N instead of N/m) is a matter of chance. The EDF the data support is that of
    // the true type; identifying the neighbour type moves it by less than a factor 2 among the FM types,
    // while a PM type would multiply it by ≳ 50.
    expect_fm_sized_intervals(50);
}

TEST(NoiseIdSanity, LongWhiteAndRandomWalkFmAtFifteenClustersNeverGetAPmSizedInterval) {
    // 15 clusters: too few points for the lag-1 method, so B1 decides, from 15 cluster means; when it
    // points to PM, R(n) tells the FM data apart.
    expect_fm_sized_intervals(15);
}

}  // namespace
