// Welch PSD (psd.hpp) of simulated series against the catalogue's closed forms (docs/design.md §2), Parseval,
// the slope fit, and gaps: short ones filled and counted, long ones shortening the segments, none usable.

#include <allan/models.hpp>
#include <allan/psd.hpp>
#include <allan/simulate.hpp>

#include "support/matchers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace {

using allan::Psd;

// Fraction of averaged points whose interval holds the expected density.
template <class Expected>
double covered(const Psd& p, Expected expected) {
    int in = 0;
    for (const auto& q : p.points) in += q.ci_lo <= expected(q.f) && expected(q.f) <= q.ci_hi;
    return static_cast<double>(in) / static_cast<double>(p.points.size());
}

TEST(Psd, WhiteLevelIsTwoNSquared) {
    const double N = 0.3, tau0 = 0.5;
    const Psd p = allan::welch_psd(allan::simulate(allan::WhiteNoise::from_density(N), tau0, 1 << 17, 3), tau0);
    EXPECT_EQ(p.segment_length, 1 << 15);
    EXPECT_EQ(p.segments, 7);  // 4 segments with 50 % overlap: 2·4 − 1
    // The 68.3 % intervals hold 2N² at about their rate (within 15 % over the ~40 bins).
    EXPECT_NEAR(covered(p, [&](double) { return 2 * N * N; }), 0.683, 0.15);
    double mean = 0;
    for (double g : p.raw) mean += g / static_cast<double>(p.raw.size());
    EXPECT_REL_NEAR(mean, 2 * N * N, 0.01);  // 2^14 estimates of 7 segments: 0.3 % standard error
}

TEST(Psd, RandomWalkSlopeAndLevel) {
    // Sampled random walk: G(f) = 2K²τ0²/(2 sin(πfτ0))², → 2K²/(2πf)² at low f.
    const double K = 0.01, tau0 = 1.0;
    allan::PsdOptions line;
    line.detrend_line = true;
    const double pi = 3.141592653589793;
    auto exact = [&](double f) {
        const double s = 2 * std::sin(pi * f * tau0);
        return 2 * K * K * tau0 * tau0 / (s * s);
    };
    // The 68.3 % intervals hold the exact spectrum at about their rate: the coverage of one series' ~40
    // bins spreads by about ±0.1, so its mean over 16 series is held to ±0.1 (about 5 of its sd).
    double coverage = 0;
    for (std::uint64_t seed = 1; seed <= 16; ++seed)
        coverage += covered(allan::welch_psd(allan::simulate(allan::RandomWalk::from_density(K), tau0, 1 << 17, seed), tau0, line),
                            exact) / 16;
    EXPECT_NEAR(coverage, 0.683, 0.1);
    const Psd p = allan::welch_psd(allan::simulate(allan::RandomWalk::from_density(K), tau0, 1 << 17, 4), tau0, line);
    const allan::PsdSlope s = allan::psd_slope(p, 1e-3, 3e-2);
    EXPECT_NEAR(s.slope, -2.0, 4 * s.slope_sd + 0.01);
    EXPECT_REL_NEAR(s.level_at_1hz, 2 * K * K / (4 * pi * pi), 0.15);
    EXPECT_REL_NEAR(allan::psd(allan::RandomWalk::from_density(K), 1e-3), 2 * K * K / std::pow(2 * pi * 1e-3, 2), 1e-12);
}

TEST(Psd, GaussMarkovFollowsItsLorentzian) {
    const allan::GaussMarkov gm = allan::GaussMarkov::from_sigma(50.0, 2.0);
    const Psd p = allan::welch_psd(allan::simulate(gm, 1.0, 1 << 18, 5), 1.0);
    // Below 0.05 Hz the sampled AR(1) spectrum is the continuous 4σ²Tc/(1 + (2πfTc)²) within 1 %.
    int in = 0, total = 0;
    for (const auto& q : p.points)
        if (q.f < 0.05) {
            const double g = allan::psd(gm, q.f);
            in += q.ci_lo <= g && g <= q.ci_hi;
            ++total;
        }
    EXPECT_NEAR(static_cast<double>(in) / total, 0.683, 0.2) << in << " of " << total;
}

TEST(Psd, ParsevalIntegralIsTheVariance) {
    const Eigen::VectorXd y = allan::simulate(allan::GaussMarkov::from_sigma(10.0, 1.5), 1.0, 1 << 16, 6);
    const Psd p = allan::welch_psd(y, 1.0);
    double integral = 0;
    for (double g : p.raw) integral += g / (static_cast<double>(p.segment_length) * 1.0);  // Δf = 1/(Lτ0)
    const double variance = (y.array() - y.mean()).square().mean();
    EXPECT_REL_NEAR(integral, variance, 0.05);  // the segments' own means removed: a little lower
}

allan::PsdOptions segments_of(std::int64_t L, double max_fill = 0.01) {
    allan::PsdOptions o;
    o.segment = L;
    o.max_fill = max_fill;
    return o;
}

TEST(Psd, GapsSkipTheirSegmentsWhenFillingIsOff) {
    Eigen::VectorXd y = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 4096, 7);
    y(100) = std::numeric_limits<double>::quiet_NaN();
    const Psd p = allan::welch_psd(y, 1.0, segments_of(1024, 0.0));
    EXPECT_EQ(p.skipped, 1);  // only the first segment holds sample 100 (the second starts at 512)
    EXPECT_EQ(p.segments, 6);
    EXPECT_EQ(p.segment_length, 1024);  // 6 of 7 usable: at least min_segments = 4, no shortening
    EXPECT_EQ(p.filled, 0);
    EXPECT_THROW(allan::welch_psd(y, 0.0), allan::invalid_argument);
    // With the default 1 % (10 samples of 1024) the one gap is filled instead, once, in its one segment.
    const Psd f = allan::welch_psd(y, 1.0, segments_of(1024));
    EXPECT_EQ(f.skipped, 0);
    EXPECT_EQ(f.segments, 7);
    EXPECT_EQ(f.filled, 1);
    EXPECT_EQ(f.filled_segments, 1);
}

// Message of what welch_psd throws ("" when it does not throw).
template <class Series>
std::string psd_error(const Series& y, const allan::PsdOptions& o = {}) {
    try {
        allan::welch_psd(y, 1.0, o);
    } catch (const allan::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(Psd, TooShortASeriesSaysHowManySamplesItNeeds) {
    EXPECT_EQ(psd_error(Eigen::VectorXd::Ones(3)), "psd needs at least 8 samples, got 3");
    EXPECT_EQ(psd_error(Eigen::VectorXd::Ones(4096), segments_of(8192)), "psd needs at least 8192 samples for segments of 8192, got 4096");
    EXPECT_EQ(psd_error(Eigen::VectorXd::LinSpaced(8, 0, 7)), "");  // 8 samples: one segment of 8
}

// White + GM with a Garmin log's gap pattern: 3 missing samples every 900 of 22 000.
constexpr Eigen::Index kGarminSamples = 22000, kGapEvery = 900, kGapLength = 3;
const allan::Model kWhiteGm{{allan::WhiteNoise::from_density(0.5), allan::GaussMarkov::from_sigma(60.0, 1.0)}};

Eigen::VectorXd with_short_gaps(Eigen::VectorXd y) {
    for (Eigen::Index start = kGapEvery / 2; start + kGapLength <= y.size(); start += kGapEvery)
        y.segment(start, kGapLength).setConstant(std::numeric_limits<double>::quiet_NaN());
    return y;
}

TEST(Psd, ShortGapsAreFilledCountedAndKeepTheLevel) {
    const Eigen::VectorXd clean = allan::simulate(kWhiteGm, 1.0, kGarminSamples, 11), gappy = with_short_gaps(clean);
    const Psd reference = allan::welch_psd(clean, 1.0), p = allan::welch_psd(gappy, 1.0);
    // Welch's segmentation: L = 4096 (largest power of two <= 22000/4), stride 2048, ⌊(22000 − 4096)/2048⌋ + 1
    // = 9 segments covering samples [0, 8·2048 + 4096); every one holds 4 or 5 gaps of 3 (<= 40 = 1 % of L).
    const Eigen::Index L = 4096, covered = ((kGarminSamples - L) / (L / 2)) * (L / 2) + L;
    Eigen::Index missing_covered = 0;
    for (Eigen::Index i = 0; i < covered; ++i) missing_covered += std::isnan(gappy(i));
    EXPECT_EQ(p.segment_length, L);
    EXPECT_EQ(p.requested_length, L);
    EXPECT_EQ(p.segments, 9);
    EXPECT_EQ(p.skipped, 0);
    EXPECT_EQ(p.filled_segments, 9);
    EXPECT_EQ(p.filled, missing_covered);  // each sample once, though the segments overlap
    EXPECT_EQ(missing_covered, 69);        // 23 gaps start before 20480 (at 450 + 900k)
    // Filling 0.3 % of the samples moves each averaged point by far less than the estimate's own relative sd
    // √(2/EDF): ask for that sd.
    ASSERT_EQ(p.points.size(), reference.points.size());
    for (std::size_t k = 0; k < p.points.size(); ++k) {
        const double edf = allan::detail::spectral::point_edf(reference.segments, reference.points[k].n);
        EXPECT_EQ(p.points[k].f, reference.points[k].f);
        EXPECT_REL_NEAR(p.points[k].psd, reference.points[k].psd, std::sqrt(2 / edf)) << "f = " << p.points[k].f;
    }
}

TEST(Psd, InterpolationRestoresALineExactly) {
    // A line is its own linear interpolation: the gap-filled PSD is the gap-free one (rounding aside).
    const Eigen::VectorXd line = Eigen::VectorXd::LinSpaced(4096, 0.25, 40.0);
    Eigen::VectorXd gappy = line;
    for (Eigen::Index i : {5, 6, 7, 700, 2047, 2048, 3000}) gappy(i) = std::numeric_limits<double>::quiet_NaN();
    const Psd a = allan::welch_psd(line, 1.0), b = allan::welch_psd(gappy, 1.0);
    EXPECT_EQ(b.filled, 7);
    ASSERT_EQ(a.raw.size(), b.raw.size());
    for (std::size_t j = 0; j < a.raw.size(); ++j) EXPECT_NEAR(b.raw[j], a.raw[j], 1e-9 * a.raw.front()) << j;
}

TEST(Psd, LongGapsShortenTheSegments) {
    // White N = 1, 16384 samples, a gap of 50 every 2048 (at 1000 + 2048k): every segment of 4096 or 2048
    // holds 50 missing samples (> 1 %); of the segments of 1024 at stride 512, those starting 1536 + 2048k
    // (k = 0 … 6) hold none and the other 24 hold 24 to 50 (> 10): 7 usable >= min_segments = 4.
    Eigen::VectorXd y = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 16384, 12);
    for (Eigen::Index start = 1000; start < y.size(); start += 2048) y.segment(start, 50).setConstant(std::numeric_limits<double>::quiet_NaN());
    const Psd p = allan::welch_psd(y, 1.0);
    EXPECT_EQ(p.requested_length, 4096);
    EXPECT_EQ(p.segment_length, 1024);
    EXPECT_EQ(p.segments, 7);
    EXPECT_EQ(p.skipped, 24);
    EXPECT_EQ(p.filled, 0);
    // The level is still 2N² = 2: 7 disjoint segments × 512 bins, ~1.5 bins per independent estimate, give
    // the mean a relative sd of 1/√(7·512/1.5) = 2 %; allow 3 sd.
    double mean = 0;
    for (double g : p.raw) mean += g / static_cast<double>(p.raw.size());
    EXPECT_REL_NEAR(mean, 2.0, 3 / std::sqrt(7 * 512 / 1.5));
}

TEST(Psd, FewerThanEnoughSegmentsAnywhereTakesTheLongestWithOne) {
    // 64 samples, a gap at every 4th of 32 … 63 (a segment of 8 or more that reaches them may fill none):
    // only [0, 32) is clean. L = 32 (stride 16): 1 usable of 3; L = 16 (stride 8): [0,16), [8,24), [16,32),
    // 3 of 7, fewer than 4; L = 8 (stride 4): [0,8) … [24,32), 7 of 15: that length is taken.
    Eigen::VectorXd y = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 64, 13);
    for (Eigen::Index i = 32; i < 64; i += 4) y(i) = std::numeric_limits<double>::quiet_NaN();
    allan::PsdOptions o = segments_of(32);
    const Psd p = allan::welch_psd(y, 1.0, o);
    EXPECT_EQ(p.segment_length, 8);
    EXPECT_EQ(p.segments, 7);  // [0,8) … [24,32) at stride 4
    // Asking for 8 segments, which no length reaches, keeps the longest length that has one: 32.
    o.min_segments = 8;
    const Psd q = allan::welch_psd(y, 1.0, o);
    EXPECT_EQ(q.segment_length, 32);
    EXPECT_EQ(q.segments, 1);
    EXPECT_EQ(q.skipped, 2);
}

TEST(Psd, NoUsableSegmentSaysWhy) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Eigen::VectorXd few = Eigen::VectorXd::Constant(2000, nan);
    for (Eigen::Index i : {3, 500, 501, 1999}) few(i) = 1.0 * static_cast<double>(i);
    EXPECT_EQ(psd_error(few), "psd needs at least 8 valid samples, got 4 (of 2000; the rest are gaps)");
    // Every 5th sample missing: each segment of 8 holds one or two (limit 0), each longer one 20 % (> 1 %).
    Eigen::VectorXd sieve = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 2000, 14);
    for (Eigen::Index i = 0; i < sieve.size(); i += 5) sieve(i) = nan;
    EXPECT_EQ(psd_error(sieve), "psd: every segment of 256 down to 8 samples has more gaps than can be filled (at most 1 % of a segment); "
                                "1600 of 2000 samples are valid");
}

}  // namespace

TEST(PsdSummary, OneOfAnythingReadsInTheSingular) {
    allan::Psd p;
    p.segments = 1;
    p.segment_length = 512;
    p.requested_length = 512;
    p.filled = 1;
    p.filled_segments = 1;
    EXPECT_EQ(allan::psd_summary(p),
              "1 segment of 512 samples (0 skipped for gaps), 1 missing sample filled by linear interpolation in 1 segment");
    p.segments = p.filled = p.filled_segments = 2;
    EXPECT_EQ(allan::psd_summary(p),
              "2 segments of 512 samples (0 skipped for gaps), 2 missing samples filled by linear interpolation in 2 segments");
}
