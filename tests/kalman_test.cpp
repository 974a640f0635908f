// Tests of the Kalman export (kalman.hpp). Each is checked against something the export does not use: the
// Allan variance of its output against models.hpp's closed-form discrete curves (derived separately), the
// closed-form Φ, Qd against Van Loan's matrix exponential (Eigen's MatrixFunctions), the flicker bank's
// curve against the plateau at every m of the band, a direct simulation of the state-space model against
// avar_of_state_space within chi-square bounds, and the NEES of the paper's two filters against the
// chi-square band of a consistent filter.

#include <allan/confidence.hpp>
#include <allan/normal_generator.hpp>
#include <allan/edf.hpp>
#include <allan/kalman.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/variance.hpp>

#include "kalman_consistency.hpp"
#include "support/matchers.hpp"

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include <unsupported/Eigen/MatrixFunctions>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace {

using allan::FlickerNoise;
using allan::GaussMarkov;
using allan::KalmanOptions;
using allan::Model;
using allan::Quantization;
using allan::RandomWalk;
using allan::RateRamp;
using allan::SecondOrderGaussMarkov;
using allan::Sinusoid;
using allan::StateSpaceModel;
using allan::Term;
using allan::WhiteNoise;

// Worst relative difference seen was 4e-13 (GM, dt = 0.02 s); the brief asks for 1e-9 or better.
constexpr double kRoundTripTolerance = 1e-11;
constexpr double kVanLoanTolerance = 1e-12;

// The paper's Table 3, up axis [m], with a random walk and a ramp added.
Model table3_up_plus_rw_and_ramp() {
    return Model{{WhiteNoise::from_density(3.9e-3), GaussMarkov::from_sigma(175.4, 9.1e-3),
                  GaussMarkov::from_sigma(1240.0, 9.3e-3), RandomWalk::from_density(2.0e-5), RateRamp::from_slope(1.0e-6)}};
}

std::vector<Term> every_exact_term() {
    return {WhiteNoise::from_density(3.9e-3), GaussMarkov::from_sigma(175.4, 9.1e-3), GaussMarkov::from_sigma(0.042, 2e-3),
            RandomWalk::from_density(2.0e-5),  RateRamp::from_slope(-1.0e-6),         Quantization::from_coefficient(1e-3),
            Sinusoid::from_amplitude(2e-3, 0.013)};
}

// m = 1 … 16, then 2^k and 3·2^k up to 2^12.
std::vector<std::int64_t> round_trip_cluster_sizes() {
    std::vector<std::int64_t> m;
    for (std::int64_t k = 1; k <= 16; ++k) m.push_back(k);
    for (std::int64_t k = 32; k <= 4096; k *= 2) {
        m.push_back(3 * k / 4);
        m.push_back(k);
    }
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    return m;
}

void expect_round_trip(const Model& model, double dt, const std::string& name) {
    const StateSpaceModel s = allan::to_state_space(model, dt);
    for (std::int64_t m : round_trip_cluster_sizes()) {
        SCOPED_TRACE(name + ", dt = " + std::to_string(dt) + " s, m = " + std::to_string(m));
        EXPECT_REL_NEAR(allan::avar_of_state_space(s, m), allan::avar_discrete(model, m, dt), kRoundTripTolerance);
    }
}

// ---------------------------------------------------------------------------------------------------------
// 1. The round trip: the exact Allan variance of the exported states equals the closed-form sampled curve.

TEST(KalmanRoundTrip, EveryExactTermAtSeveralSteps) {
    for (const Term& t : every_exact_term())
        for (double dt : {0.02, 1.0, 30.0}) expect_round_trip(Model{{t}}, dt, allan::term_name(t));
}

TEST(KalmanRoundTrip, PaperTable3UpAxisWithRandomWalkAndRamp) {
    for (double dt : {0.02, 1.0, 30.0}) expect_round_trip(table3_up_plus_rw_and_ramp(), dt, "table 3 up + rw + ramp");
}

TEST(KalmanRoundTrip, EveryTermTogether) {
    Model all;
    for (const Term& t : every_exact_term()) all.terms.push_back(t);
    for (double dt : {0.1, 1.0}) expect_round_trip(all, dt, "every term");
}

// The gm2's state-space side loses digits as its output is smooth: the cluster differences a = Σ c_k·H·Φ^k
// cancel to O(ω₀dt) while P0 is O(1), so a relative error ~ε/(ω₀dt) enters (ω₀dt down to 2.4e-4 here); the
// brief asks for 1e-9, worst seen 1.3e-13.
constexpr double kGm2RoundTripTolerance = 1e-9;

std::vector<SecondOrderGaussMarkov> gm2_cases() {
    // The SA model of the literature (σ = 30 m, ω₀ = 0.012 rad/s, ζ = 1/√2), light and heavy damping.
    return {SecondOrderGaussMarkov::from_sigma(30.0, 0.012), SecondOrderGaussMarkov::from_sigma(1.0, 2.0, 0.2),
            SecondOrderGaussMarkov::from_sigma(0.5, 0.3, 0.95)};
}

TEST(KalmanRoundTrip, SecondOrderGaussMarkov) {
    for (const SecondOrderGaussMarkov& g : gm2_cases())
        for (double dt : {0.02, 1.0, 30.0}) {
            const Model model{{g, WhiteNoise::from_density(0.3)}};
            const StateSpaceModel s = allan::to_state_space(model, dt);
            ASSERT_EQ(s.size(), 2);
            for (std::int64_t m : round_trip_cluster_sizes()) {
                SCOPED_TRACE("gm2 w0 = " + std::to_string(g.w0) + ", zeta = " + std::to_string(g.zeta) + ", dt = " + std::to_string(dt) +
                             " s, m = " + std::to_string(m));
                EXPECT_REL_NEAR(allan::avar_of_state_space(s, m), allan::avar_discrete(model, m, dt), kGm2RoundTripTolerance);
            }
        }
}

// ---------------------------------------------------------------------------------------------------------
// 2. The closed-form discretisation against Van Loan (1978): exp([−F, LQcLᵀ; 0, Fᵀ]·dt) = [·, Φ⁻¹Qd; 0, Φᵀ].

void expect_van_loan(const allan::StateBlock& b, double dt, const std::string& name) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(b.continuous.has_value());
    const Eigen::MatrixXd& F = b.continuous->F;
    const Eigen::Index n = F.rows();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    M.topLeftCorner(n, n) = -F * dt;
    M.topRightCorner(n, n) = b.continuous->L * b.continuous->Qc * b.continuous->L.transpose() * dt;
    M.bottomRightCorner(n, n) = F.transpose() * dt;
    const Eigen::MatrixXd E = M.exp();
    const Eigen::MatrixXd Phi = E.bottomRightCorner(n, n).transpose();
    const Eigen::MatrixXd Qd = Phi * E.topRightCorner(n, n);
    EXPECT_LE((Phi - b.Phi).cwiseAbs().maxCoeff(), kVanLoanTolerance * std::max(1.0, Phi.cwiseAbs().maxCoeff())) << Phi;
    EXPECT_LE((Qd - b.Qd).cwiseAbs().maxCoeff(), kVanLoanTolerance * std::max(1e-300, Qd.cwiseAbs().maxCoeff())) << Qd;
}

TEST(KalmanDiscretisation, ClosedFormsMatchVanLoan) {
    for (double dt : {0.02, 1.0, 30.0}) {
        expect_van_loan(allan::state_block(GaussMarkov::from_sigma(175.4, 9.1e-3), dt), dt, "gm");
        expect_van_loan(allan::state_block(GaussMarkov::from_sigma(0.5, 1.0), dt), dt, "gm, Tc < dt");
        expect_van_loan(allan::state_block(RandomWalk::from_density(2e-5), dt), dt, "rw");
        expect_van_loan(allan::state_block(RateRamp::from_slope(1e-6), dt), dt, "ramp");
        expect_van_loan(allan::state_block(Sinusoid::from_amplitude(2e-3, 0.013), dt), dt, "sine");
    }
}

TEST(KalmanDiscretisation, SecondOrderGaussMarkovMatchesVanLoanAndQuadrature) {
    using boost::math::quadrature::gauss_kronrod;
    for (const SecondOrderGaussMarkov& g : gm2_cases())
        for (double dt : {1e-4, 0.02, 1.0, 30.0}) {
            const std::string name = "gm2 w0 = " + std::to_string(g.w0) + ", zeta = " + std::to_string(g.zeta) + ", dt = " + std::to_string(dt);
            const allan::StateBlock b = allan::state_block(g, dt);
            expect_van_loan(b, dt, name);
            SCOPED_TRACE(name);
            // Each entry on its own scale (Van Loan's small entries are only good to ε·‖M‖): Qd = q∫₀^dt h hᵀ ds,
            // h(s) = (g(s), g'(s)), g = e^{−ζω₀s}sin(ω_d s)/ω_d, by Gauss–Kronrod; Φ from F's eigenvalues.
            const double c = std::sqrt(1 - g.zeta * g.zeta), wd = g.w0 * c, a = g.zeta * g.w0, q = 4 * a * g.w0 * g.w0 * g.sigma * g.sigma;
            const auto h1 = [&](double s) { return std::exp(-a * s) * std::sin(wd * s) / wd; };
            const auto h2 = [&](double s) { return std::exp(-a * s) * (std::cos(wd * s) - a / wd * std::sin(wd * s)); };
            const auto integral = [&](auto f) {
                double sum = 0;
                const int pieces = 1 + static_cast<int>(4 * g.w0 * dt);
                for (int k = 0; k < pieces; ++k)
                    sum += gauss_kronrod<double, 61>::integrate(f, dt * k / pieces, dt * (k + 1) / pieces, 10, 1e-15);
                return q * sum;
            };
            EXPECT_REL_NEAR(b.Qd(0, 0), integral([&](double s) { return h1(s) * h1(s); }), 1e-12);
            // g·g' changes sign once ω₀dt > π: its integral may be far below the integrand's scale q∫|g g'|, the
            // quadrature's accuracy.
            const double scale = integral([&](double s) { return std::abs(h1(s) * h2(s)); });
            EXPECT_NEAR(b.Qd(0, 1), integral([&](double s) { return h1(s) * h2(s); }), 1e-12 * scale);
            EXPECT_EQ(b.Qd(1, 0), b.Qd(0, 1));
            EXPECT_REL_NEAR(b.Qd(1, 1), integral([&](double s) { return h2(s) * h2(s); }), 1e-12);
            EXPECT_REL_NEAR(b.Phi(0, 1), h1(dt), 1e-13);
            EXPECT_REL_NEAR(b.Phi(1, 1), h2(dt), 1e-13);
            // Stationary: P0 = Φ·P0·Φᵀ + Qd.
            EXPECT_LE((b.Phi * b.P0 * b.Phi.transpose() + b.Qd - b.P0).cwiseAbs().maxCoeff(), 1e-12 * b.P0.cwiseAbs().maxCoeff());
            EXPECT_EQ(b.P0(0, 0), g.sigma * g.sigma);
            EXPECT_EQ(b.P0(1, 1), g.w0 * g.w0 * g.sigma * g.sigma);
            EXPECT_EQ(b.H(0), 1.0);
            EXPECT_EQ(b.H(1), 0.0);
            ASSERT_EQ(b.states.size(), 2u);
            EXPECT_EQ(b.states[0].type, "gm2");
            EXPECT_EQ(b.states[1].role, "rate");
            ASSERT_EQ(b.states[0].params.size(), 3u);
            EXPECT_EQ(b.states[0].params[1].name, "w0");
            EXPECT_EQ(b.states[0].params[2].value, g.zeta);
        }
}

TEST(KalmanDiscretisation, QuantizationHasNoContinuousFormAndIsADelayLine) {
    const allan::StateBlock b = allan::state_block(Quantization::from_coefficient(1e-3), 0.5);
    EXPECT_FALSE(b.continuous.has_value());
    // y_k = x1_k − x2_k with x2_{k+1} = x1_k: the output is a difference of consecutive white samples θ/dt.
    EXPECT_EQ(b.H(0), 1.0);
    EXPECT_EQ(b.H(1), -1.0);
    EXPECT_EQ(b.Phi(1, 0), 1.0);
    EXPECT_EQ(b.Phi(0, 0), 0.0);
    EXPECT_REL_NEAR(b.Qd(0, 0), 1e-6 / 0.25, 1e-15);
    EXPECT_EQ(b.Qd(1, 1), 0.0);
}

// ---------------------------------------------------------------------------------------------------------
// 3. The assembled matrices of the paper's model, from the formulas of Brown & Hwang written here.

TEST(KalmanExport, PaperTable3UpAxisMatrices) {
    const double dt = 1.0;
    const Model up = allan::example::paper_table3_up();
    const StateSpaceModel s = allan::to_state_space(up, dt);
    ASSERT_EQ(s.size(), 2);
    ASSERT_EQ(s.states.size(), 2u);
    EXPECT_EQ(s.states[0].type, "gm");
    EXPECT_EQ(s.states[0].term, 1u);
    EXPECT_EQ(s.states[1].params[0].name, "tc");
    EXPECT_EQ(s.states[1].params[0].value, 1240.0);
    EXPECT_REL_NEAR(s.R, 3.9e-3 * 3.9e-3 / dt, 1e-15);
    EXPECT_REL_NEAR(s.Phi(0, 0), std::exp(-dt / 175.4), 1e-15);
    EXPECT_REL_NEAR(s.Phi(1, 1), std::exp(-dt / 1240.0), 1e-15);
    EXPECT_EQ(s.Phi(0, 1), 0.0);
    EXPECT_REL_NEAR(s.Qd(0, 0), 9.1e-3 * 9.1e-3 * (1 - std::exp(-2 * dt / 175.4)), 1e-12);
    EXPECT_REL_NEAR(s.Qd(1, 1), 9.3e-3 * 9.3e-3 * (1 - std::exp(-2 * dt / 1240.0)), 1e-12);
    EXPECT_REL_NEAR(s.P0(0, 0), 9.1e-3 * 9.1e-3, 1e-15);  // stationary
    EXPECT_EQ(s.H(0), 1.0);
    EXPECT_EQ(s.H(1), 1.0);
    EXPECT_FALSE(s.band.has_value());
}

// Each state's dynamics and role as enums, with the same words as the strings the JSON writes.
TEST(KalmanExport, StatesSayTheirDynamicsAndRoleAsEnumsAndWords) {
    using allan::StateDynamics;
    using allan::StateRole;
    const StateSpaceModel s = allan::to_state_space(
        allan::parse_model("gm(tc=100, sigma=1) + rw(K=1e-3) + ramp(R=1e-6) + quant(Q=0.01) + sine(A=0.1, f=0.001) + "
                           "gm2(sigma=1, w0=0.1)"),
        1.0);
    const std::vector<std::pair<StateDynamics, StateRole>> expected = {
        {StateDynamics::gm, StateRole::only},      {StateDynamics::rw, StateRole::only},
        {StateDynamics::ramp, StateRole::offset},  {StateDynamics::ramp, StateRole::rate},
        {StateDynamics::quant, StateRole::next},   {StateDynamics::quant, StateRole::current},
        {StateDynamics::sine, StateRole::in_phase}, {StateDynamics::sine, StateRole::quadrature},
        {StateDynamics::gm2, StateRole::value},    {StateDynamics::gm2, StateRole::rate}};
    const std::vector<std::pair<std::string, std::string>> words = {
        {"gm", ""}, {"rw", ""}, {"ramp", "offset"}, {"ramp", "rate"}, {"quant", "next"}, {"quant", "current"},
        {"sine", "in_phase"}, {"sine", "quadrature"}, {"gm2", "value"}, {"gm2", "rate"}};
    ASSERT_EQ(s.states.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(s.states[i].dynamics, expected[i].first) << i;
        EXPECT_EQ(s.states[i].state_role, expected[i].second) << i;
        EXPECT_EQ(s.states[i].type, words[i].first) << i;
        EXPECT_EQ(s.states[i].role, words[i].second) << i;
    }
}

TEST(KalmanExport, RampRateStateIsNotMeasuredAndRandomWalkStartsAtZero) {
    const StateSpaceModel s = allan::to_state_space(Model{{RateRamp::from_slope(2e-6), RandomWalk::from_density(1e-4)}}, 2.0);
    ASSERT_EQ(s.size(), 3);
    EXPECT_EQ(s.states[0].role, "offset");
    EXPECT_EQ(s.states[1].role, "rate");
    EXPECT_EQ(s.H(0), 1.0);
    EXPECT_EQ(s.H(1), 0.0);
    EXPECT_EQ(s.Phi(0, 1), 2.0);
    EXPECT_REL_NEAR(s.P0(1, 1), 4e-12, 1e-15);
    EXPECT_EQ(s.P0(2, 2), 0.0);
    EXPECT_REL_NEAR(s.Qd(2, 2), 1e-8 * 2.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------------------
// 4. Flicker: the bank's Allan deviation against the plateau B·√(2 ln2/π) at every m of the band.

double plateau_dev(double B) { return B * std::sqrt(2 * std::log(2.0) / 3.141592653589793); }

// The bank's ADEV from the closed forms of its GM states (read back from the state descriptions).
double bank_dev(const StateSpaceModel& s, std::int64_t m) {
    double a = 0;
    for (const allan::StateDescription& d : s.states)
        a += allan::avar_discrete(GaussMarkov::from_sigma(d.params[0].value, d.params[1].value), m, s.dt);
    return std::sqrt(a);
}

void expect_flicker_band(double B, double dt, double lo, double hi) {
    SCOPED_TRACE("dt = " + std::to_string(dt) + " s, band [" + std::to_string(lo) + ", " + std::to_string(hi) + "] s");
    const Model model{{FlickerNoise::from_coefficient(B)}};
    const StateSpaceModel s = allan::to_state_space(model, dt, KalmanOptions::with_band(lo, hi));
    ASSERT_TRUE(s.band.has_value());
    EXPECT_EQ(s.band->lo, lo);
    EXPECT_EQ(s.band->hi, hi);
    for (const allan::StateDescription& d : s.states) {
        ASSERT_EQ(d.type, "gm");
        ASSERT_EQ(d.source, "flicker");
        ASSERT_EQ(d.params[0].name, "tc");
        ASSERT_EQ(d.params[1].name, "sigma");
    }
    const auto m_lo = static_cast<std::int64_t>(std::ceil(lo / dt - 1e-9)), m_hi = static_cast<std::int64_t>(std::floor(hi / dt + 1e-9));
    double worst = 0;
    for (std::int64_t m = m_lo; m <= m_hi; ++m) worst = std::max(worst, std::abs(bank_dev(s, m) / plateau_dev(B) - 1));
    EXPECT_LE(worst, 0.10);
    EXPECT_LE(worst, s.band->worst_error * (1 + 1e-3) + 1e-12) << "the reported worst error understates the bank's";
    EXPECT_GE(worst, s.band->worst_error * (1 - 1e-12)) << "the reported worst error is not attained in the band";
    // The same from Φ, Qd, P0 themselves (not from the closed forms), at octave m.
    for (std::int64_t m = m_lo; m <= std::min<std::int64_t>(m_hi, 4096); m *= 2)
        EXPECT_LE(std::abs(std::sqrt(allan::avar_of_state_space(s, m)) / plateau_dev(B) - 1), s.band->worst_error + 1e-12)
            << "m = " << m;
    std::printf("flicker bank: dt %g s, band [%g, %g] s, %lld states, worst ADEV error %.4f (every m: %.4f)\n", dt, lo, hi,
                static_cast<long long>(s.size()), s.band->worst_error, worst);
}

TEST(KalmanFlickerBank, WithinTenPercentOfThePlateauOverTheBand) {
    expect_flicker_band(7e-3, 1.0, 1.0, 100.0);
    expect_flicker_band(7e-3, 1.0, 1.0, 1e4);
    expect_flicker_band(1.0, 1.0, 10.0, 1e5);
    expect_flicker_band(2e-3, 0.02, 0.02, 200.0);
    expect_flicker_band(2e-3, 0.02, 1.0, 1e3);
}

TEST(KalmanFlickerBank, ATighterToleranceGivesADenserBank) {
    KalmanOptions o = KalmanOptions::with_band(1.0, 1e3);
    const StateSpaceModel loose = allan::to_state_space(Model{{FlickerNoise::from_coefficient(1.0)}}, 1.0, o);
    o.flicker_tolerance = 0.01;
    const StateSpaceModel tight = allan::to_state_space(Model{{FlickerNoise::from_coefficient(1.0)}}, 1.0, o);
    EXPECT_LE(tight.band->worst_error, 0.01);
    EXPECT_GT(tight.band->states_per_decade, loose.band->states_per_decade);
}

// ---------------------------------------------------------------------------------------------------------
// 5. Bad arguments.

TEST(KalmanErrors, BadArgumentsThrowInvalidArgument) {
    const Model up = allan::example::paper_table3_up();
    const Model flicker{{FlickerNoise::from_coefficient(1e-3)}};
    EXPECT_THROW(allan::to_state_space(up, 0.0), allan::invalid_argument);
    EXPECT_THROW(allan::to_state_space(up, -1.0), allan::invalid_argument);
    EXPECT_THROW(allan::to_state_space(up, std::nan("")), allan::invalid_argument);
    EXPECT_THROW(allan::to_state_space(Model{}, 1.0), allan::invalid_argument);
    EXPECT_THROW(allan::to_state_space(Model{{GaussMarkov{-1.0, 1.0}}}, 1.0), allan::invalid_argument);
    EXPECT_THROW(allan::to_state_space(flicker, 1.0), allan::invalid_argument);                                    // no band
    EXPECT_THROW(allan::to_state_space(flicker, 1.0, KalmanOptions::with_band(1.0, 99.0)), allan::invalid_argument);  // < 2 decades
    EXPECT_THROW(allan::to_state_space(flicker, 1.0, KalmanOptions::with_band(0.5, 500.0)), allan::invalid_argument); // below dt
    EXPECT_THROW(allan::to_state_space(flicker, 1.0, KalmanOptions::with_band(100.0, 1.0)), allan::invalid_argument);
    EXPECT_THROW(allan::avar_of_state_space(allan::to_state_space(up, 1.0), 0), allan::invalid_argument);
    try {
        allan::to_state_space(flicker, 1.0, KalmanOptions::with_band(1.0, 50.0));
        FAIL() << "no exception";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("two decades"), std::string::npos) << e.what();
    }
}

// ---------------------------------------------------------------------------------------------------------
// 5b. Refusals: a term the export cannot represent is named, not exported.

std::string refusal(const Model& model, double dt, const KalmanOptions& o = {}) {
    try {
        (void)allan::to_state_space(model, dt, o);
    } catch (const allan::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(KalmanErrors, RefusesAnInitialVarianceTheDataNeverSee) {
    // A runaway fit: gm(tc = 1.2e63 s, σ = 2.5e27) at 100 Hz. Over the default span 1e6·dt
    // its Allan variance is σ²·(2/3)·span/Tc, 1e-59 of its P0.
    const Model runaway{{WhiteNoise::from_density(0.01), GaussMarkov::from_sigma(1.2e63, 2.5e27), RandomWalk::from_density(2e-4)}};
    const std::string what = refusal(runaway, 0.01);
    EXPECT_NE(what.find("to_state_space: term 1 (gm(tc=1.2e+63, sigma=2.5e+27)): P0 = "), std::string::npos) << what;
    EXPECT_NE(what.find("exceeds 1e6 x the model's largest Allan variance up to the span"), std::string::npos) << what;
    EXPECT_NE(what.find("random walk"), std::string::npos) << what;
    // A gm2 whose 1/ω₀ is 1e6 times the span: AVAR ≈ σ²(ω₀τ)²/2 ≪ σ² over the span.
    EXPECT_NE(refusal(Model{{SecondOrderGaussMarkov::from_sigma(1.0, 1e-12)}}, 1.0).find("term 0 (gm2("), std::string::npos);
    // The span decides: Tc = 1e9 s is 1.5e3 times the variance at the default span 1e6 s, 1.5e7 at 100 s.
    const Model slow{{GaussMarkov::from_sigma(1e9, 1.0)}};
    EXPECT_EQ(refusal(slow, 1.0), "");
    KalmanOptions short_span;
    short_span.span = 100.0;
    EXPECT_NE(refusal(slow, 1.0, short_span).find("term 0 (gm(tc=1e+09, sigma=1)): P0 = 1 u^2"), std::string::npos)
        << refusal(slow, 1.0, short_span);
    short_span.span = -1.0;
    EXPECT_NE(refusal(slow, 1.0, short_span).find("span"), std::string::npos);
}

TEST(KalmanErrors, RefusesAFailedRoundTrip) {
    // σ² overflows double: the states cannot hold the term (their Allan variance is NaN).
    const std::string what = refusal(Model{{WhiteNoise::from_density(1.0), GaussMarkov::from_sigma(10.0, 1e160)}}, 1.0);
    EXPECT_NE(what.find("to_state_space: term 1 (gm(tc=10, sigma=1e+160)): its states' Allan variance at m = 1"), std::string::npos) << what;
    EXPECT_NE(what.find("the model cannot be represented"), std::string::npos) << what;
}

// ---------------------------------------------------------------------------------------------------------
// 6. A direct simulation of the state-space model against its exact Allan variance.

// A factor S with S·Sᵀ = C for a positive semi-definite C (eigen-decomposition: P0, Qd may be singular).
Eigen::MatrixXd covariance_factor(const Eigen::MatrixXd& C) {
    if (C.rows() == 0) return C;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
    return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

Eigen::VectorXd simulate_state_space(const StateSpaceModel& s, std::int64_t count, std::uint64_t seed) {
    allan::NormalGenerator normal(seed);
    const Eigen::Index n = s.size();
    const Eigen::MatrixXd start = covariance_factor(s.P0), drive = covariance_factor(s.Qd);
    auto draw = [&](const Eigen::MatrixXd& S) {
        Eigen::VectorXd z(n);
        for (Eigen::Index i = 0; i < n; ++i) z(i) = normal();
        return Eigen::VectorXd(S * z);
    };
    Eigen::VectorXd x = draw(start), y(count);
    const double measurement_sd = std::sqrt(s.R);
    for (Eigen::Index k = 0; k < count; ++k) {
        if (k > 0) x = s.Phi * x + draw(drive);
        y(k) = s.H.dot(x) + measurement_sd * normal();
    }
    return y;
}

// The simulated overlapping ADEV must hold the exact one within its 99% chi-square interval; the EDF is the
// smallest of white PM, white FM and random-walk FM (Greenhall & Riley 2003), which bound these processes.
void expect_simulation_within_bounds(const Model& model, double dt, std::int64_t count, std::uint64_t seed) {
    const StateSpaceModel s = allan::to_state_space(model, dt);
    const Eigen::VectorXd y = simulate_state_space(s, count, seed);
    const std::vector<std::int64_t> ms = {1, 4, 16, 64, 256};
    const allan::Curve c = allan::overlapping_avar(y, dt, allan::TauGrid::explicit_list(ms), allan::DataKind::rate,
                                                   allan::IntervalOptions::none());
    ASSERT_EQ(c.size(), ms.size());
    for (const allan::CurvePoint& p : c) {
        double edf = std::numeric_limits<double>::infinity();
        for (int alpha : {2, 0, -2}) edf = std::min(edf, allan::edf_greenhall(alpha, 2, p.m, count + 1, true, false));
        const allan::ConfidenceInterval ci = allan::chi_square_interval(p.dev(), edf, 0.99);
        const double exact = std::sqrt(allan::avar_of_state_space(s, p.m));
        EXPECT_GE(exact, ci.lo) << "m = " << p.m << ", simulated " << p.dev() << ", edf " << edf;
        EXPECT_LE(exact, ci.hi) << "m = " << p.m << ", simulated " << p.dev() << ", edf " << edf;
    }
}

TEST(KalmanSimulation, PaperTable3UpAxis) {
    expect_simulation_within_bounds(allan::example::paper_table3_up(), 1.0, 1 << 16, 11);
}

TEST(KalmanSimulation, SecondOrderGaussMarkovAndWhite) {
    expect_simulation_within_bounds(Model{{SecondOrderGaussMarkov::from_sigma(30.0, 0.05), WhiteNoise::from_density(0.3)}}, 1.0, 1 << 16, 13);
}

TEST(KalmanSimulation, RandomWalkQuantizationAndFastGaussMarkov) {
    expect_simulation_within_bounds(
        Model{{RandomWalk::from_density(1e-3), Quantization::from_coefficient(2e-3), GaussMarkov::from_sigma(3.0, 5e-3)}}, 0.1,
        1 << 16, 12);
}

// ---------------------------------------------------------------------------------------------------------
// 7. Niu et al. (2013): white-noise filter too optimistic, augmented filter consistent.

TEST(KalmanConsistency, AugmentedFilterIsConsistentAndWhiteFilterIsNot) {
    allan::example::ConsistencyOptions o;
    o.runs = 100;
    o.report_epochs = {10, 300, 3600};
    const allan::example::ConsistencyReport r = allan::example::nees_monte_carlo(allan::example::paper_table3_up(), o);
    const auto band = allan::example::nees_band(o.runs);
    EXPECT_EQ(r.band_lo, band.first);
    EXPECT_LT(band.first, 1.0);
    EXPECT_GT(band.second, 1.0);
    for (const auto& p : r.points) {
        SCOPED_TRACE("epoch " + std::to_string(p.epoch));
        EXPECT_GE(p.augmented, r.band_lo);
        EXPECT_LE(p.augmented, r.band_hi);
        EXPECT_GT(p.white, 5 * r.band_hi);  // far above: too optimistic
        std::printf("epoch %5lld: NEES white %9.2f, augmented %.3f, band [%.3f, %.3f]\n", static_cast<long long>(p.epoch), p.white,
                    p.augmented, r.band_lo, r.band_hi);
    }
}

}  // namespace
