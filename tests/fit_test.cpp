// The fit (fit.hpp) on exact curves (it must recover the model) and on series simulated from the paper's
// Table 3 up-axis model over 8 seeds (statistics of the seeds, never one seed's outcome). The seeds here
// are not the ones the estimator was tried on while it was written (1–8).

#include <allan/detail/non_negative_least_squares.hpp>
#include <allan/fit.hpp>
#include <allan/fit_check.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/model_spec.hpp>
#include <allan/parallel.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"
#include "support/reference.hpp"

#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace {

using allan::Curve;
using allan::FitOptions;
using allan::FitResult;
using allan::Model;
using allan::TauGrid;

const Model kUpAxis = allan::parse_model("white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3) + gm(tc=1240, sigma=9.3e-3)");
const double kTruth[] = {3.9e-3, 175.4, 9.1e-3, 1240, 9.3e-3};  // N, tc1, sigma1, tc2, sigma2
constexpr std::uint64_t kFirstSeed = 101;
constexpr int kSeeds = 8;

Curve simulated_curve(std::uint64_t seed) {
    return allan::overlapping_avar(allan::simulate(kUpAxis, 1.0, 86400, seed), 1.0, TauGrid::per_decade(10));
}

// The parameters of a fitted white + gm + gm model in kTruth's order.
std::vector<double> values_of(const FitResult& r, bool sd = false) {
    std::vector<double> white, gm;
    for (const auto& p : r.parameters) (p.term == "white" ? white : gm).push_back(sd ? p.sd : p.value);
    white.insert(white.end(), gm.begin(), gm.end());
    return white;
}

TEST(Fit, RecoversAModelFromItsExactCurve) {
    // Points carrying the exact discrete AVAR of the model and an EDF: the optimum is the model itself.
    Curve c;
    c.samples = 86400;
    for (std::int64_t m : TauGrid::per_decade(10).cluster_sizes(20000)) {
        allan::CurvePoint p;
        p.m = m;
        p.tau = static_cast<double>(m);
        // The curve the log-domain fit targets: the geometric mean of the estimator, E[ln â] = ln a + ψ(ν/2) − ln(ν/2)
        // for ν·â/a ~ χ²_ν (the log-mean of a χ² variable; Johnson, Kotz & Balakrishnan, ch. 18).
        p.edf = 86400.0 / static_cast<double>(m);
        p.avar = allan::avar_discrete(kUpAxis, m, 1.0) * std::exp(boost::math::digamma(p.edf / 2) - std::log(p.edf / 2));
        c.points.push_back(p);
    }
    FitOptions o;
    o.tau0 = 1.0;
    const FitResult r = allan::fit(c, allan::parse_model("white(N=1e-2) + gm(tc=50, sigma=2e-2) + gm(tc=5000, sigma=2e-2)"), o);
    const std::vector<double> v = values_of(r);
    for (int i = 0; i < 5; ++i) EXPECT_REL_NEAR(v[static_cast<std::size_t>(i)], kTruth[i], 1e-5) << "parameter " << i;
    EXPECT_LT(r.cost, 1e-10);
}

TEST(Fit, AutoFindsTheUpAxisStructureInMostSeeds) {
    FitOptions o;
    o.tau0 = 1.0;
    int found = 0;
    for (int s = 0; s < kSeeds; ++s) {
        const FitResult r = allan::fit_auto(simulated_curve(kFirstSeed + static_cast<std::uint64_t>(s)), o);
        int white = 0, gm = 0, other = 0;
        for (const auto& t : r.model.terms) {
            const std::string name = allan::term_name(t);
            (name == "white" ? white : name == "gm" ? gm : other) += 1;
        }
        found += white == 1 && gm == 2 && other == 0;
    }
    EXPECT_GE(found, 6) << "white + 2 GM found in " << found << " of " << kSeeds;
}

// White + flicker + GM (a receiver's U axis: white at short τ, a GM hump, a flicker floor beyond it; the shape
// of benchmarks/speed_figures.sh's U axis). From the best single term, a flicker floor at the curve's mean level,
// no single addition lowers the criterion: the short τ's many degrees of freedom hold the flicker up until white
// noise takes them over, and the GM's start at the worst-explained point (τ0) collapses into white noise. The
// pair step and the GM starts at each hump find a model that fits: white, the hump's GM, and a floor (flicker,
// or a short GM standing in for flicker's short-τ part; sometimes a small rw beside). Found here: white within
// 2 % (2e5 samples: ~0.3 %), a GM within 30 % of the hump's tc and 20 % of its σ, and an acceptable verdict. The
// single-term search found it in 1 of these 8 seeds (flicker alone in 7, 3× above the data at long τ).
TEST(Fit, AutoFindsWhiteFlickerAndAGaussMarkovHump) {
    const Model truth = allan::parse_model("white(N=0.008) + flicker(B=0.002) + gm(tc=300, sigma=0.01)");
    FitOptions o;
    o.tau0 = 1.0;
    int found = 0;
    for (std::uint64_t seed = 401; seed <= 408; ++seed) {
        const Curve c = allan::overlapping_avar(allan::simulate(truth, 1.0, 200000, seed), 1.0, TauGrid::per_decade(10));
        const FitResult r = allan::fit_auto(c, o);
        bool white = false, hump = false;
        for (const auto& t : r.model.terms) {
            if (const auto* w = std::get_if<allan::WhiteNoise>(&t)) white = std::abs(w->N / 0.008 - 1) < 0.02;
            if (const auto* g = std::get_if<allan::GaussMarkov>(&t))
                hump = hump || (std::abs(g->tc / 300 - 1) < 0.3 && std::abs(g->sigma / 0.01 - 1) < 0.2);
        }
        const allan::FitVerdict v = allan::judge_fit(c, allan::model_curve(r.model, c, 1.0), r.parameters.size(), o.min_edf);
        EXPECT_TRUE(v.acceptable) << "seed " << seed << ": " << allan::to_string(r.model);
        found += white && hump && v.acceptable;
    }
    EXPECT_GE(found, 6) << "white + the GM hump found in " << found << " of 8";
}

TEST(Fit, MedianNearTheTruthAndBootstrapSdHonest) {
    FitOptions o;
    o.tau0 = 1.0;
    o.bootstrap = 20;
    const Model start = allan::parse_model("white(N=5e-3) + gm(tc=100, sigma=5e-3) + gm(tc=2000, sigma=5e-3)");
    std::vector<std::vector<double>> values(5), sds(5), naive(5);
    for (int s = 0; s < kSeeds; ++s) {
        const Curve c = simulated_curve(kFirstSeed + static_cast<std::uint64_t>(s));
        o.seed = 1000 + static_cast<std::uint64_t>(s);
        const FitResult r = allan::fit(c, start, o);
        EXPECT_EQ(r.uncertainty, "bootstrap 20");
        EXPECT_EQ(r.uncertainty_method, allan::UncertaintyMethod::bootstrap);
        EXPECT_EQ(r.bootstrap_fitted, 20);
        FitOptions plain = o;
        plain.bootstrap = 0;
        const FitResult g = allan::fit(c, start, plain);
        EXPECT_EQ(g.uncertainty_method, allan::UncertaintyMethod::gauss_newton);
        EXPECT_EQ(g.bootstrap_fitted, 0);
        const std::vector<double> v = values_of(r), sd = values_of(r, true), gn = values_of(g, true);
        for (std::size_t i = 0; i < 5; ++i) {
            values[i].push_back(v[i]);
            sds[i].push_back(sd[i]);
            naive[i].push_back(gn[i]);
        }
    }
    auto median = [](std::vector<double> x) {
        std::sort(x.begin(), x.end());
        return 0.5 * (x[x.size() / 2 - 1] + x[x.size() / 2]);
    };
    int covered = 0, covered_naive = 0;
    for (std::size_t i = 0; i < 5; ++i) {
        // The median of 8 unbiased estimates has an sd of about 0.44 of one estimate's: within one
        // (median) reported sd of the truth with ~98 % probability.
        EXPECT_NEAR(median(values[i]), kTruth[i], median(sds[i])) << "parameter " << i;
        for (int s = 0; s < kSeeds; ++s) {
            const double error = std::abs(values[i][static_cast<std::size_t>(s)] - kTruth[i]);
            covered += error <= sds[i][static_cast<std::size_t>(s)];
            covered_naive += error <= naive[i][static_cast<std::size_t>(s)];
        }
    }
    // ±1 sd should cover 68 % of the 40 estimates; 2 binomial sd of 40 is ±15 %.
    const double rate = covered / 40.0;
    EXPECT_GE(rate, 0.50) << "bootstrap sd covered " << covered << " of 40";
    EXPECT_LE(rate, 0.90) << "bootstrap sd covered " << covered << " of 40";
    // The Gauss–Newton sd treats overlapping Allan points as independent: it covers less (documented).
    EXPECT_LT(covered_naive, covered) << "Gauss-Newton covered " << covered_naive << ", bootstrap " << covered;
}

TEST(Fit, PppTable7StructureFlickerPlusGaussMarkov) {
    // Paper Table 7, U axis: flicker B = 4.9 mm, GM 130.5 s / 16.4 mm; one day at 1 Hz, 8 seeds.
    const Model truth = allan::parse_model("flicker(B=4.9e-3) + gm(tc=130.5, sigma=16.4e-3)");
    const double values[] = {4.9e-3, 130.5, 16.4e-3};
    FitOptions o;
    o.tau0 = 1.0;
    o.bootstrap = 10;
    int found = 0;
    std::vector<std::vector<double>> estimates(3), sds(3);
    for (int s = 0; s < kSeeds; ++s) {
        const Curve c = allan::overlapping_avar(allan::simulate(truth, 1.0, 86400, 301 + static_cast<std::uint64_t>(s)), 1.0,
                                                TauGrid::per_decade(10));
        FitOptions plain = o;
        plain.bootstrap = 0;
        const FitResult a = allan::fit_auto(c, plain);
        found += a.model.terms.size() == 2 && std::any_of(a.model.terms.begin(), a.model.terms.end(), [](const allan::Term& t) {
                     return allan::term_name(t) == "flicker";
                 });
        o.seed = 2000 + static_cast<std::uint64_t>(s);
        const FitResult r = allan::fit(c, allan::parse_model("flicker(B=3e-3) + gm(tc=60, sigma=1e-2)"), o);
        for (std::size_t i = 0; i < 3; ++i) {
            estimates[i].push_back(r.parameters[i].value);
            sds[i].push_back(r.parameters[i].sd);
        }
    }
    // fit_auto finds flicker + GM in 25 of 40 seeds (301–340; 27 of 40 with the earlier polar-method normals):
    // p ≈ 0.62, and P(found <= 2 | 8, 0.62) = 0.04.
    EXPECT_GE(found, 3) << "flicker + GM found in " << found << " of " << kSeeds;
    for (std::size_t i = 0; i < 3; ++i) {
        std::sort(estimates[i].begin(), estimates[i].end());
        std::sort(sds[i].begin(), sds[i].end());
        const double median = 0.5 * (estimates[i][3] + estimates[i][4]), sd = 0.5 * (sds[i][3] + sds[i][4]);
        EXPECT_NEAR(median, values[i], sd) << "parameter " << i;
    }
}

TEST(Fit, BootstrapReportsEachReplicaInOrder) {
    // The progress hook sees (1, K), (2, K), … (K, K) once each, and a hook changes no estimate.
    const Model truth = allan::parse_model("white(N=1) + gm(tc=30, sigma=0.5)");
    const Curve c = allan::overlapping_avar(allan::simulate(truth, 1.0, 20000, 7), 1.0, TauGrid::per_decade(10));
    FitOptions o;
    o.tau0 = 1.0;
    o.bootstrap = 5;
    const FitResult quiet = allan::fit(c, truth, o);
    std::vector<std::pair<int, int>> seen;
    o.on_bootstrap_replica = [&](int done, int all) { seen.emplace_back(done, all); };
    const FitResult reported = allan::fit(c, truth, o);
    ASSERT_EQ(seen.size(), 5u);
    for (int b = 0; b < 5; ++b) EXPECT_EQ(seen[static_cast<std::size_t>(b)], std::make_pair(b + 1, 5));
    for (std::size_t i = 0; i < quiet.parameters.size(); ++i) EXPECT_EQ(reported.parameters[i].sd, quiet.parameters[i].sd);
}

TEST(Fit, BootstrapIsBitwiseTheSameForAnyThreadCount) {
    // Replica b keeps seed + b and slot b (parallel.hpp): 1, 2 and 3 threads give the same sd to the bit,
    // and the progress hook, called under a lock from whichever thread, still counts 1, 2, … K in order.
    const Model truth = allan::parse_model("white(N=1) + gm(tc=30, sigma=0.5) + rw(K=0.002)");
    const Curve c = allan::overlapping_avar(allan::simulate(truth, 1.0, 20000, 11), 1.0, TauGrid::per_decade(10));
    FitOptions o;
    o.tau0 = 1.0;
    o.bootstrap = 13;  // not a multiple of 2 or 3: the threads end unevenly
    o.seed = 77;
    std::vector<FitResult> results;
    for (unsigned threads : {1u, 2u, 3u}) {
        const allan::ScopedThreads scope(threads);
        std::vector<int> seen;
        o.on_bootstrap_replica = [&](int done, int all) {
            EXPECT_EQ(all, 13);
            seen.push_back(done);
        };
        results.push_back(allan::fit(c, truth, o));
        ASSERT_EQ(seen.size(), 13u) << threads << " threads";
        for (int b = 0; b < 13; ++b) EXPECT_EQ(seen[static_cast<std::size_t>(b)], b + 1) << threads << " threads";
    }
    ASSERT_EQ(results[0].uncertainty, "bootstrap 13");
    for (std::size_t t = 1; t < results.size(); ++t) {
        ASSERT_EQ(results[t].parameters.size(), results[0].parameters.size());
        for (std::size_t i = 0; i < results[0].parameters.size(); ++i) {
            EXPECT_EQ(results[t].parameters[i].value, results[0].parameters[i].value) << "parameter " << i;
            EXPECT_EQ(results[t].parameters[i].sd, results[0].parameters[i].sd) << "parameter " << i << ", " << t + 1 << " threads";
        }
    }
}

TEST(Fit, BootstrapSdMatchesTheScatterOfIndependentFits) {
    // The bootstrap's replicas reuse the data's EDF (its weights) and compute only the fitted points' m: its
    // sd must still be the scatter of the estimator. Reference: the sd over 24 independent series of the
    // same model, each analysed in full (OADEV with intervals, its own EDF) and fitted. The bootstrap sd of
    // ln p from 40 replicas and the reference from 24 series each scatter by about 1/sqrt(2(n-1)) (11 %,
    // 15 %), so ln of their ratio has an sd of about 0.19: the ratio lies in exp(±3 × 0.19) = [0.57, 1.75].
    const Model truth = allan::parse_model("white(N=1) + gm(tc=40, sigma=0.6)");
    constexpr std::int64_t kSamples = 20000;
    constexpr int kSeries = 24;
    std::vector<std::vector<double>> logs(3);
    for (int s = 0; s < kSeries; ++s) {
        const Curve c = allan::overlapping_avar(allan::simulate(truth, 1.0, kSamples, 500 + static_cast<std::uint64_t>(s)), 1.0,
                                                TauGrid::per_decade(10));
        FitOptions o;
        o.tau0 = 1.0;
        const FitResult r = allan::fit(c, truth, o);
        for (std::size_t i = 0; i < 3; ++i) logs[i].push_back(std::log(r.parameters[i].value));
    }
    FitOptions o;
    o.tau0 = 1.0;
    o.bootstrap = 40;
    o.seed = 9000;
    const Curve data = allan::overlapping_avar(allan::simulate(truth, 1.0, kSamples, 499), 1.0, TauGrid::per_decade(10));
    const FitResult b = allan::fit(data, truth, o);
    ASSERT_EQ(b.uncertainty, "bootstrap 40");
    for (std::size_t i = 0; i < 3; ++i) {
        double mean = 0, sq = 0;
        for (double v : logs[i]) mean += v / kSeries;
        for (double v : logs[i]) sq += (v - mean) * (v - mean);
        const double reference = std::sqrt(sq / (kSeries - 1));  // sd of ln p over the independent fits
        const double bootstrap = b.parameters[i].sd / b.parameters[i].value;  // fit() reports |p|·sd(ln p)
        EXPECT_GT(bootstrap / reference, 0.57) << b.parameters[i].name << ": bootstrap " << bootstrap << ", independent fits " << reference;
        EXPECT_LT(bootstrap / reference, 1.75) << b.parameters[i].name << ": bootstrap " << bootstrap << ", independent fits " << reference;
    }
}

TEST(Fit, AutoKeepsNoTermThatContributesNothing) {
    // Real data no model fits well (MADOCA PPP-AR with its float stretches, all epochs): once chosen, every
    // term must carry at least 1 % of the model's Allan variance at some fitted τ; a term below that
    // everywhere costs a parameter for nothing, and the backward pass must drop it.
    const allan::io::ErrorSeries s = allan::io::gnss_errors(
        allan::io::read_solution(allan::test::example_data_path("madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.pos")),
        allan::io::ReferenceChoice::mean());
    FitOptions o;
    o.tau0 = s.grid.tau0;
    for (const Eigen::VectorXd* axis : {&s.e, &s.n, &s.u}) {
        const Curve c = allan::overlapping_avar(*axis, o.tau0, TauGrid::per_decade(10));
        const FitResult r = allan::fit_auto(c, o);
        for (const allan::Term& t : r.model.terms) {
            double largest_share = 0;
            for (const allan::CurvePoint& p : c) {
                if (!(p.edf >= o.min_edf)) continue;
                const double one = allan::detail::fitting::model_avar(Model{{t}}, p.m, p.tau, o.tau0);
                largest_share = std::max(largest_share, one / allan::detail::fitting::model_avar(r.model, p.m, p.tau, o.tau0));
            }
            EXPECT_GT(largest_share, 0.01) << allan::to_string(r.model);
        }
    }
}

// The auto model's Allan deviation over the data's, at every point of `c` with τ <= span/`fraction`:
// the largest factor either way (≥ 1).
double worst_factor(const Curve& c, const Model& model, double tau0, double fraction) {
    const double span = static_cast<double>(c.samples) * tau0;
    double worst = 1;
    for (const allan::CurvePoint& p : c) {
        if (p.tau > span / fraction) break;
        const double ratio = std::sqrt(allan::avar_discrete(model, p.m, tau0) / p.avar);
        worst = std::max({worst, ratio, 1 / ratio});
    }
    return worst;
}

TEST(Fit, LogResidualCostsTooHighAndTooLowAlike) {
    // A point with ν = 10: a model 2× above the value that gives a zero residual costs what one 2× below does,
    // ln²2/ψ′(5) each (the old weights 2a²/ν made "too high" saturate at ν/2).
    const allan::detail::fitting::Point p = allan::detail::fitting::make_point(1, 1.0, 1.0, 10.0);
    const double centre = std::exp(-(boost::math::digamma(5.0) - std::log(5.0)));
    const double high = allan::detail::fitting::residual(p, 2 * centre), low = allan::detail::fitting::residual(p, centre / 2);
    EXPECT_NEAR(high * high, low * low, 1e-12);
    EXPECT_NEAR(high * high, std::log(2.0) * std::log(2.0) / boost::math::trigamma(5.0), 1e-12);
    EXPECT_NEAR(allan::detail::fitting::residual(p, centre), 0.0, 1e-12);
    // 100× too high costs far more than 2× too high: no saturation.
    EXPECT_GT(std::abs(allan::detail::fitting::residual(p, 100 * centre)), 6 * std::abs(high));
}

constexpr int kImuSeeds = 24;

TEST(Fit, ImuLikeWhiteGaussMarkovRandomWalkAt100Hz) {
    // White N = 0.01 + GM(20 s, 0.002) + RW K = 2e-4 at 100 Hz for one hour. No GM outside
    // [2τ0, span]; the model within ×1.3 of the data up to span/20 and ×2 up to span/5, in every seed. The
    // three terms are found in about half the seeds (19 and 20 of 40, seeds 501–540, with and without the FM
    // floor of noise_id.hpp): 24 seeds, and the binomial bound P(found <= 7 | 24, 1/2) = 0.03.
    const Model truth = allan::parse_model("white(N=0.01) + gm(tc=20, sigma=0.002) + rw(K=2e-4)");
    const double tau0 = 0.01;
    FitOptions o;
    o.tau0 = tau0;
    int found = 0, beyond_two = 0;
    for (int s = 0; s < kImuSeeds; ++s) {
        const Curve c = allan::overlapping_avar(allan::simulate(truth, tau0, 360000, 501 + static_cast<std::uint64_t>(s)), tau0,
                                                TauGrid::per_decade(10));
        const FitResult r = allan::fit_auto(c, o);
        int white = 0, gm = 0, rw = 0;
        for (const allan::Term& t : r.model.terms) {
            const std::string name = allan::term_name(t);
            white += name == "white";
            rw += name == "rw";
            if (const auto* g = std::get_if<allan::GaussMarkov>(&t)) {
                ++gm;
                EXPECT_GE(g->tc, 2 * tau0) << allan::to_string(r.model);
                EXPECT_LE(g->tc, 3600.0) << allan::to_string(r.model);
            }
        }
        found += white == 1 && gm >= 1 && rw == 1;
        const Curve octave = allan::overlapping_avar(allan::simulate(truth, tau0, 360000, 501 + static_cast<std::uint64_t>(s)), tau0,
                                                     TauGrid::octave());
        EXPECT_LE(worst_factor(octave, r.model, tau0, 20), 1.3) << "seed " << s << ": " << allan::to_string(r.model);
        const double worst = worst_factor(octave, r.model, tau0, 5);
        beyond_two += worst > 2.0;
        for (const auto& p : r.parameters) EXPECT_FALSE(std::isnan(p.sd)) << p.term << " " << p.name;
    }
    // Where the GM is missed, its cost reduction is below the criterion's 2·ln(points): in 3 of 20 seeds of this
    // case it lowers the cost by less than 4 (not detectable in one hour).
    EXPECT_GE(found, 8) << "white + GM + rw found in " << found << " of " << kImuSeeds;
    // Beyond ×2 up to span/5: 1 of 40 seeds (501–540; 0 of 40 with the earlier polar-method normals), where
    // white + flicker is chosen: p ≈ 1/40, and P(beyond_two >= 3 | 24, 1/40) = 0.02.
    EXPECT_LE(beyond_two, 2) << "seeds beyond x2 up to span/5";
}

TEST(Fit, SelectiveAvailabilityLikeSecondOrderGaussMarkov) {
    // gm2(σ = 30 m, ω₀ = 0.012 rad/s) + white 0.3 m, 22 000 s at 1 Hz, 8 seeds: the auto model within
    // ×1.5 of the data at every octave τ <= span/20 and ×2 up to span/5; gm2 chosen in at least 6 of 8, with
    // σ within 20 % and ω₀ within 30 %.
    const Model truth = allan::parse_model("gm2(sigma=30, w0=0.012) + white(N=0.3)");
    FitOptions o;
    o.tau0 = 1.0;
    int chosen = 0, close = 0;
    for (int s = 0; s < kSeeds; ++s) {
        const Eigen::VectorXd y = allan::simulate(truth, 1.0, 22000, 701 + static_cast<std::uint64_t>(s));
        const FitResult r = allan::fit_auto(allan::overlapping_avar(y, 1.0, TauGrid::per_decade(10)), o);
        const Curve octave = allan::overlapping_avar(y, 1.0, TauGrid::octave());
        EXPECT_LE(worst_factor(octave, r.model, 1.0, 20), 1.5) << "seed " << s << ": " << allan::to_string(r.model);
        EXPECT_LE(worst_factor(octave, r.model, 1.0, 5), 2.0) << "seed " << s << ": " << allan::to_string(r.model);
        for (const allan::Term& t : r.model.terms)
            if (const auto* g = std::get_if<allan::SecondOrderGaussMarkov>(&t)) {
                ++chosen;
                close += std::abs(g->sigma / 30 - 1) <= 0.2 && std::abs(g->w0 / 0.012 - 1) <= 0.3;
            }
    }
    EXPECT_GE(chosen, 6) << "gm2 chosen in " << chosen << " of " << kSeeds;
    EXPECT_GE(close, 6) << "gm2 within 20 % (sigma) and 30 % (w0) in " << close << " of " << kSeeds;
}

TEST(Fit, GaussMarkovStartFarOffConvergesToTheSameOptimumOrIsRefused) {
    // A start 100× off in tc and σ (both ways) must end at the optimum of a good start, or throw; never NaN.
    const Model truth = allan::parse_model("white(N=0.3) + gm(tc=200, sigma=2)");
    const Curve c = allan::overlapping_avar(allan::simulate(truth, 1.0, 40000, 77), 1.0, TauGrid::per_decade(10));
    FitOptions o;
    o.tau0 = 1.0;
    const FitResult good = allan::fit(c, truth, o);
    for (double k : {100.0, 0.01}) {
        const Model start{{allan::WhiteNoise::from_density(0.3 * k), allan::GaussMarkov::from_sigma(200 * k, 2 * k)}};
        try {
            const FitResult r = allan::fit(c, start, o);
            ASSERT_EQ(r.parameters.size(), good.parameters.size());
            for (std::size_t i = 0; i < r.parameters.size(); ++i) {
                EXPECT_REL_NEAR(r.parameters[i].value, good.parameters[i].value, 1e-4) << "start x" << k << ", " << r.parameters[i].name;
                EXPECT_FALSE(std::isnan(r.parameters[i].sd));
            }
            EXPECT_NEAR(r.cost, good.cost, 1e-6 * good.cost);
        } catch (const allan::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("fit:"), std::string::npos) << e.what();
        }
    }
}

TEST(Fit, CorrelationTimesStayInsideTheIdentifiableRange) {
    // White noise alone, fitted as white + GM: the GM has nothing to follow. Its tc must stay in
    // [τ0/2, 2·span], with the sd unknown (+∞) and a note when it sits at an end, never NaN.
    const Curve c = allan::overlapping_avar(allan::simulate(allan::parse_model("white(N=1)"), 1.0, 20000, 5), 1.0, TauGrid::per_decade(10));
    FitOptions o;
    o.tau0 = 1.0;
    const FitResult r = allan::fit(c, allan::parse_model("white(N=1) + gm(tc=100, sigma=0.1)"), o);
    const auto& g = std::get<allan::GaussMarkov>(r.model.terms[1]);
    EXPECT_GE(g.tc, 0.5 * (1 - 1e-9));
    EXPECT_LE(g.tc, 40000 * (1 + 1e-9));
    for (const auto& p : r.parameters) {
        EXPECT_FALSE(std::isnan(p.sd)) << p.name;
        if (!std::isfinite(p.sd)) {
            EXPECT_FALSE(p.note.empty()) << p.name;
        }
        EXPECT_EQ(p.identifiable, p.note.empty()) << p.name;
    }
}

TEST(Fit, AutoOnTheBundledRealFilesStaysWithinTwiceTheData) {
    // On every real file in examples/data, per axis, the auto model within ×2 of the data up to span/5.
    for (const char* file : {"madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.pos",
                             "madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.spp.pos", "rtklib_demo1/out.pos"}) {
        const allan::io::ErrorSeries s =
            allan::io::gnss_errors(allan::io::read_solution(allan::test::example_data_path(file)), allan::io::ReferenceChoice::mean());
        FitOptions o;
        o.tau0 = s.grid.tau0;
        for (const Eigen::VectorXd* axis : {&s.e, &s.n, &s.u}) {
            const Curve c = allan::overlapping_avar(*axis, o.tau0, TauGrid::per_decade(10));
            const FitResult r = allan::fit_auto(c, o);
            EXPECT_LE(worst_factor(c, r.model, o.tau0, 5), 2.0) << file << ": " << allan::to_string(r.model);
        }
    }
}

TEST(Fit, EveryOfferedStatisticIsFittedWithItsOwnModelCurve) {
    // White N = 1 once came back as 0.82 from an MDEV curve and rw K = 0.01 as 0.0075 from an HDEV curve,
    // because the fit used the Allan variance for every statistic. Simulate, fit the statistic's own curve,
    // recover: each estimate within 3 bootstrap sd (honest by construction) of the truth, in every statistic.
    const Model truth = allan::parse_model("white(N=1) + rw(K=0.01)");
    FitOptions o;
    o.tau0 = 1.0;
    o.bootstrap = 20;
    const Eigen::VectorXd y = allan::simulate(truth, 1.0, 200000, 4242);
    for (allan::Statistic stat : {allan::Statistic::adev, allan::Statistic::oadev, allan::Statistic::mdev, allan::Statistic::tdev,
                                  allan::Statistic::hdev, allan::Statistic::ohdev}) {
        const Curve c = allan::statistic_curve(stat, y, 1.0, TauGrid::per_decade(5));
        const FitResult r = allan::fit(c, allan::parse_model("white(N=2) + rw(K=0.02)"), o);
        ASSERT_EQ(r.parameters.size(), 2u);
        EXPECT_NEAR(r.parameters[0].value, 1.0, 3 * r.parameters[0].sd) << allan::to_string(stat);
        EXPECT_NEAR(r.parameters[1].value, 0.01, 3 * r.parameters[1].sd) << allan::to_string(stat);
        EXPECT_LT(r.parameters[0].sd, 0.05) << allan::to_string(stat);  // and the sd says something
        EXPECT_LT(r.parameters[1].sd, 0.004) << allan::to_string(stat);
    }
    // TOTDEV has no model curve (its expectation depends on the reflected record): refused, with the way out.
    const Curve total = allan::statistic_curve(allan::Statistic::totdev, y, 1.0, TauGrid::octave());
    try {
        allan::fit(total, truth, o);
        ADD_FAILURE() << "totdev was fitted";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("fit oadev"), std::string::npos) << e.what();
    }
    // A statistic other than the Allan variance needs the sample interval of the series.
    FitOptions no_tau0;
    EXPECT_THROW(allan::fit(allan::statistic_curve(allan::Statistic::mdev, y, 1.0, TauGrid::octave()), truth, no_tau0), allan::invalid_argument);
}

TEST(Fit, NonNegativeLeastSquaresOnSmallProblems) {
    // min (x1 − 1)² + (x2 + 1)² + (x1 + x2 − 0.5)² with x >= 0: x2 = 0 and then x1 = 0.75.
    Eigen::MatrixXd A(3, 2);
    A << 1, 0, 0, 1, 1, 1;
    const Eigen::VectorXd x = allan::detail::non_negative_least_squares(A, Eigen::Vector3d(1, -1, 0.5));
    EXPECT_NEAR(x(0), 0.75, 1e-12);
    EXPECT_EQ(x(1), 0.0);
    // A positive unconstrained solution is returned as it is.
    const Eigen::VectorXd y = allan::detail::non_negative_least_squares(A, Eigen::Vector3d(1, 2, 3));
    EXPECT_NEAR(y(0), 1.0, 1e-12);
    EXPECT_NEAR(y(1), 2.0, 1e-12);
}

TEST(Fit, BadInputThrows) {
    FitOptions o;
    o.tau0 = 1.0;
    const Curve c = simulated_curve(1);
    EXPECT_THROW(allan::fit(c, allan::parse_model("sine(A=1, f=0.01)"), o), allan::invalid_argument);
    EXPECT_THROW(allan::fit(c, Model{}, o), allan::invalid_argument);
    EXPECT_THROW(allan::fit(c, allan::parse_model("white(N=0)"), o), allan::invalid_argument);
    Curve few = c;
    few.points.resize(2);
    EXPECT_THROW(allan::fit(few, kUpAxis, o), allan::invalid_argument);
}

// Fitting is scale invariant: the same series in another unit (×k) gives the same structure,
// the same correlation times and amplitudes ×k, to 1e-9, even at k = 1e±100 (variances 1e±200).
TEST(Fit, AutoIsScaleInvariantAtOneInTenToThePlusMinus100) {
    const Eigen::VectorXd y = allan::simulate(allan::parse_model("white(N=1) + gm(tc=50, sigma=0.5) + rw(K=0.01)"), 1.0, 20000, 107);
    FitOptions o;
    o.tau0 = 1.0;
    const FitResult unit = allan::fit_auto(allan::overlapping_avar(y, 1.0, TauGrid::octave()), o);
    ASSERT_GE(unit.parameters.size(), 3u);
    for (double k : {1e-100, 1e100}) {
        SCOPED_TRACE(k);
        const Eigen::VectorXd scaled_y = k * y;
        const FitResult r = allan::fit_auto(allan::overlapping_avar(scaled_y, 1.0, TauGrid::octave()), o);
        ASSERT_EQ(r.parameters.size(), unit.parameters.size()) << allan::to_string(r.model) << " vs " << allan::to_string(unit.model);
        for (std::size_t i = 0; i < r.parameters.size(); ++i) {
            const allan::FittedParameter& p = r.parameters[i];
            const allan::FittedParameter& q = unit.parameters[i];
            EXPECT_EQ(p.term + " " + p.name, q.term + " " + q.name);
            const double expected = p.role == allan::ParameterRole::amplitude ? k * q.value : q.value;
            EXPECT_NEAR(p.value / expected, 1.0, 1e-9) << p.term << " " << p.name;
            if (std::isfinite(q.sd)) {
                const double sd = p.role == allan::ParameterRole::amplitude ? k * q.sd : q.sd;
                EXPECT_NEAR(p.sd / sd, 1.0, 1e-6) << p.term << " " << p.name << " sd";
            }
        }
    }
}

TEST(Fit, ConstantSeriesSaysSoInsteadOfFailingOnStartingValues) {
    const Eigen::VectorXd flat = Eigen::VectorXd::Constant(4096, 1.288185);
    try {
        allan::require_fittable_series(flat);
        ADD_FAILURE() << "a constant series accepted";
    } catch (const allan::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).find("the series is constant (every value is 1.288185)"), 0u) << e.what();
    }
    Eigen::VectorXd gappy = flat;
    gappy(3) = std::numeric_limits<double>::quiet_NaN();  // a gap is no variation
    EXPECT_THROW(allan::require_fittable_series(gappy), allan::invalid_argument);
    // Values 1e-310 apart: every variance (≈ 1e-620) underflows to 0 — refused as such, not as constant.
    Eigen::VectorXd denormal = Eigen::VectorXd::Zero(4096);
    for (Eigen::Index k = 0; k < denormal.size(); k += 2) denormal(k) = 1e-310;
    try {
        allan::require_fittable_series(denormal);
        ADD_FAILURE() << "a denormal-scale series accepted";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("rescale"), std::string::npos) << e.what();
    }
    // 1e-140 apart: variances near 1e-280, which the fit handles as any scale.
    EXPECT_NO_THROW(allan::require_fittable_series(Eigen::VectorXd(denormal * 1e170)));
    // The curve of a constant series is all zeros; the fit says why it cannot model it.
    FitOptions o;
    o.tau0 = 1.0;
    const Curve zeros = allan::overlapping_avar(flat, 1.0, TauGrid::octave());
    for (const allan::CurvePoint& p : zeros) EXPECT_EQ(p.avar, 0.0);
    for (auto fit : {+[](const Curve& c, const FitOptions& f) { return allan::fit_auto(c, f); },
                     +[](const Curve& c, const FitOptions& f) { return allan::fit(c, allan::parse_model("white(N=1)"), f); }}) {
        try {
            fit(zeros, o);
            ADD_FAILURE() << "a zero curve fitted";
        } catch (const allan::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("the series is constant"), std::string::npos) << e.what();
        }
    }
}

// FitOptions::max_gm bounds the Gauss–Markov terms fit_auto may add (the deprecated three-argument form
// sets it), and each fitted parameter names its term's position in the model.
TEST(FitAuto, MaxGmBoundsTheGaussMarkovTermsAndParametersIndexTheirTerm) {
    const Model truth = allan::parse_model("white(N=0.02) + gm(tc=5, sigma=0.05) + gm(tc=2000, sigma=0.05)");
    const Eigen::VectorXd y = allan::simulate(truth, 1.0, 200000, 7);
    const Curve c = allan::overlapping_avar(y, 1.0, TauGrid::per_decade(10));
    auto gm_terms = [](const FitResult& r) {
        return std::count_if(r.model.terms.begin(), r.model.terms.end(),
                             [](const allan::Term& t) { return allan::term_name(t) == "gm"; });
    };
    for (int max_gm : {0, 1, 3}) {
        SCOPED_TRACE("max_gm = " + std::to_string(max_gm));
        FitOptions o;
        o.tau0 = 1;
        o.max_gm = max_gm;
        const FitResult r = allan::fit_auto(c, o);
        EXPECT_LE(gm_terms(r), max_gm);
        if (max_gm == 3) {
            EXPECT_EQ(gm_terms(r), 2) << allan::to_string(r.model);  // both humps, far apart
        }
        std::size_t previous = 0;
        for (const allan::FittedParameter& p : r.parameters) {
            ASSERT_LT(p.term_index, r.model.terms.size());
            EXPECT_EQ(allan::term_name(r.model.terms[p.term_index]), p.term);
            EXPECT_GE(p.term_index, previous);
            previous = p.term_index;
        }
        if (max_gm == 1) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
            FitOptions other = o;
            other.max_gm = 3;  // the third argument overrides it
            const FitResult old_form = allan::fit_auto(c, other, 1);
#pragma GCC diagnostic pop
            EXPECT_EQ(allan::to_string(old_form.model), allan::to_string(r.model));
        }
    }
}

}  // namespace
