#pragma once
/// @file
/// From the Allan model to the Kalman filter (Niu et al. 2013, introduction and conclusions): each noise term of a
/// Model (models.hpp) as a block of filter states — a continuous-time form dx/dt = F·x + L·w,
/// E[w(t)w(s)ᵀ] = Qc·δ(t − s), and its exact discretisation for a step dt, x_{k+1} = Φ·x_k + w_k,
/// E[w_k w_kᵀ] = Qd — and the whole model as block-diagonal Φ, Qd, P0, a measurement row H and a
/// measurement-noise variance R, for a caller to append to its own filter's state:
///     y_k = H·x_k + v_k,  E[v_k²] = R,  x_0 ~ N(0, P0).
/// avar_of_state_space() gives the exact Allan variance of that y (no simulation); to_state_space() checks
/// the round trip against models.hpp's avar_discrete, and the initial variances against the data's span
/// (KalmanOptions::span), and refuses, naming the term, a model it cannot represent.
///
/// Units (docs/design.md §2): u is the data unit, dt in s. Every state is in u except a ramp's and a gm2's
/// rate state [u/s]; Φ is dimensionless (the ramp's offset-from-rate entry is dt [s]); Qd and P0 in the squared units of
/// their states; R in u².
///
/// The blocks, term by term (y is the term's contribution to the output):
///   white   N [u/√Hz]     no state; R = N²/dt, the variance of one sample (docs/design.md §2).
///   gm      Tc [s], σ [u]  1 state; F = −1/Tc, L = 1, Qc = 2σ²/Tc; Φ = e^{−dt/Tc}, Qd = σ²(1 − e^{−2dt/Tc});
///                         P0 = σ² (stationary).
///   rw      K [u·√Hz]      1 state; F = 0, L = 1, Qc = K²; Φ = 1, Qd = K²·dt; P0 = 0 (the walk starts at 0;
///                         an Allan variance does not see the start).
///   ramp    R [u/s]        2 states (offset [u], rate [u/s]); F = [0 1; 0 0], L = [0; 1], Qc = 0 (a rate
///                         random walk of intensity 0: add your own); Φ = [1 dt; 0 1], Qd = 0;
///                         H = [1 0]; P0 = diag(0, R²): a random constant rate of rms R, which gives the
///                         Allan variance R²τ²/2 exactly (the sign of R is not identifiable from it).
///   quant   Q [u·s]        2 states (θ_{k+1}/dt, θ_k/dt [u]); no continuous form; Φ = [0 0; 1 0],
///                         Qd = diag(Q²/dt², 0), H = [1 −1], P0 = (Q²/dt²)·I. Quantization noise is
///                         differenced white noise, y_k = (θ_{k+1} − θ_k)/dt (simulate.hpp, IEEE 952
///                         Annex C), not white: as measurement noise it would give AVAR 2Q²/(dt²m) (slope
///                         −1/2) instead of 3Q²/τ² (slope −1). This two-state delay line is exact.
///   sine    A [u], f0 [Hz] 2 states (in-phase, the output; quadrature [u]); F = [0 ω; −ω 0], ω = 2πf0,
///                         L = I, Qc = 0; Φ = [cos θ  sin θ; −sin θ  cos θ], θ = ω·dt, Qd = 0; H = [1 0];
///                         P0 = (A²/2)·I: a random-phase sinusoid with the same autocovariance
///                         (A²/2)cos(ω·lag), hence the same Allan variance (second-order statistics only:
///                         the amplitude is Rayleigh, not fixed).
///   gm2     σ [u], ω₀ [rad/s], ζ  2 states (x [u], x' [u/s]); F = [0 1; −ω₀² −2ζω₀], L = [0; 1],
///                         Qc = 4ζω₀³σ²; Φ = e^{F·dt}, Qd exact (= Van Loan's); H = [1 0];
///                         P0 = diag(σ², ω₀²σ²) (stationary).
///   flicker B [u]          a bank of GM states (flicker_bank()); fitted so that the bank's Allan deviation
///                         stays within KalmanOptions::flicker_tolerance of the plateau B·√(2 ln2/π) over a
///                         band [lo, hi] s of at least two decades given by the caller; the band and the
///                         achieved worst error are reported (StateSpaceModel::band). Outside the band the
///                         bank is white-like below and random-walk-like above, not flicker.
///
/// Sources: Brown & Hwang, Introduction to Random Signals and Applied Kalman Filtering, 4th ed. (2012),
/// chs. 2–3 (GM, Wiener process, random ramp, harmonic oscillator; the discrete model and Van Loan's method);
/// C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans. Autom. Control 23
/// (1978) for Φ, Qd; Maybeck, Stochastic Models, Estimation and Control, vol. 1 (1979), ch. 4 (shaping
/// filters, state augmentation). tests/kalman_test.cpp checks every closed form against Van Loan's.

#include <allan/detail/math_constants.hpp>
#include <allan/detail/non_negative_least_squares.hpp>
#include <allan/error.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/term_traits.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace allan {

/// Options of to_state_space(); only a model with a flicker term needs any.
struct KalmanOptions {
    double band_lo = 0;                ///< [s] low end of the flicker band, >= dt
    double band_hi = 0;                ///< [s] high end, >= 100·band_lo (two decades)
    double flicker_tolerance = 0.10;   ///< largest |ADEV_bank/ADEV_plateau − 1| allowed over the band
    int max_states_per_decade = 6;     ///< the bank's density is raised up to this until it meets the tolerance
    /// [s] the longest time the filter is meant to run over, i.e. the span of the data the model describes;
    /// 0 means 1e6·dt. A term whose initial variance exceeds 1e6× the model's largest Allan variance up to
    /// the span is refused (to_state_space()): over the span it is a random walk or a constant, not what its
    /// states claim.
    double span = 0;

    /// Options for a flicker band [lo, hi] in s.
    static KalmanOptions with_band(double lo, double hi) {
        KalmanOptions o;
        o.band_lo = lo;
        o.band_hi = hi;
        return o;
    }
};

/// A named parameter of a state, in the units of models.hpp ("tc" [s], "sigma" [u], "K" [u·√Hz], ...).
struct StateParameter {
    std::string name;
    double value = 0;
};

/// What one state of a StateSpaceModel is, for a reader and for the JSON of `allan kalman`.
struct StateDescription {
    std::string type;     ///< its dynamics: "gm", "rw", "ramp", "quant", "sine" or "gm2"
    std::string role;     ///< within a two-state term: "offset"/"rate" (ramp), "next"/"current" (quant),
                          ///< "in_phase"/"quadrature" (sine), "value"/"rate" (gm2); "" for one-state terms
    std::string source;   ///< SPEC name of the model term it represents ("flicker" for a bank's GM states)
    std::size_t term = 0; ///< index of that term in Model::terms
    std::vector<StateParameter> params;  ///< the term's parameters in SPEC order (term_traits.hpp): gm: tc, sigma;
                                         ///< rw: K; ramp: R; quant: Q; sine: A, f; gm2: sigma, w0, zeta
};

/// dx/dt = F·x + L·w(t), E[w(t)w(s)ᵀ] = Qc·δ(t − s); units: F [1/s], Qc [state-unit²/s] per noise input.
struct ContinuousForm {
    Eigen::MatrixXd F, L, Qc;
};

/// The states one term contributes, and its share of the measurement noise.
struct StateBlock {
    std::size_t term = 0;                       ///< index of the term in Model::terms
    std::optional<ContinuousForm> continuous;   ///< none for quantization (a discrete-time delay line)
    Eigen::MatrixXd Phi, Qd, P0;                ///< n×n, n = the block's states (0 for white noise)
    Eigen::RowVectorXd H;                       ///< 1×n: how the states add to the output
    double R = 0;                               ///< measurement-noise variance the term adds [u²]
    std::vector<StateDescription> states;       ///< n entries
};

/// The band over which a flicker bank imitates flicker noise, and how well.
struct FlickerBand {
    double lo = 0, hi = 0;      ///< [s]
    double worst_error = 0;     ///< max over the band of |ADEV_bank/ADEV_plateau − 1| (dimensionless)
    int states_per_decade = 0;  ///< density of the correlation-time grid the bank was fitted on
};

/// A whole model as filter states: block-diagonal Φ, Qd, P0 over the terms' blocks in model order.
struct StateSpaceModel {
    double dt = 0;                          ///< step [s]
    std::vector<StateBlock> blocks;         ///< one per term (white noise: a block of 0 states)
    Eigen::MatrixXd Phi, Qd, P0;            ///< n×n
    Eigen::RowVectorXd H;                   ///< 1×n
    double R = 0;                           ///< measurement-noise variance [u²] (Σ of the white terms' N²/dt)
    std::vector<StateDescription> states;   ///< n entries, in state order
    std::optional<FlickerBand> band;        ///< present when the model has flicker (worst over its banks)

    Eigen::Index size() const { return Phi.rows(); }
};

namespace detail::kalman {

constexpr double two_decades = 100.0;
/// Relative slack on "hi >= 100·lo" and "lo >= dt", so that a band typed as 1,100 passes.
constexpr double band_slack = 1e-12;
/// The bank's correlation times run from lo/tc_below_band to hi·tc_above_band: a GM with Tc ≪ τ still adds
/// its white-like tail 2σ²Tc/τ to the band's low end, one with Tc ≫ τ its random-walk-like σ²τ/(3Tc).
constexpr double tc_below_band = 100.0;
constexpr double tc_above_band = 10.0;
/// Cluster sizes per decade the bank's weights are fitted on; the worst error is measured at every m of the
/// first every_m_up_to above the band's start, then at check_points_per_decade per decade.
constexpr int fit_points_per_decade = 20;
constexpr std::int64_t every_m_up_to = 2000;
constexpr int check_points_per_decade = 200;

inline void check_step(double dt) { models::require_positive(dt, "to_state_space", "dt", " s"); }

inline StateBlock empty_block(std::size_t term, Eigen::Index n) {
    StateBlock b;
    b.term = term;
    b.Phi = Eigen::MatrixXd::Zero(n, n);
    b.Qd = Eigen::MatrixXd::Zero(n, n);
    b.P0 = Eigen::MatrixXd::Zero(n, n);
    b.H = Eigen::RowVectorXd::Zero(n);
    return b;
}

inline ContinuousForm continuous_form(Eigen::MatrixXd F, Eigen::MatrixXd L, Eigen::MatrixXd Qc) {
    return {std::move(F), std::move(L), std::move(Qc)};
}

inline StateDescription describe(const char* type, const char* role, const char* source, std::size_t term,
                                 std::vector<StateParameter> params) {
    return {type, role, source, term, std::move(params)};
}

/// A term's parameters, named and in SPEC order, for its StateDescription.
template <class T>
std::vector<StateParameter> state_parameters(const T& t) {
    std::vector<StateParameter> out;
    for (const ConstParameterRef& p : parameters(t)) out.push_back({p.name, *p.value});
    return out;
}

}  // namespace detail::kalman

// ---------------------------------------------------------------------------------------------------------
// One term's block at step dt [s] (> 0); `term` is its index in the model (for StateDescription).
// Each throws invalid_argument for a bad dt or a bad parameter (models.hpp's checks).

/// White noise as measurement noise: no state, R = N²/dt [u²]: the variance of one sample
/// (docs/design.md §2, s = N/√dt).
inline StateBlock state_block(const WhiteNoise& t, double dt, std::size_t term = 0) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 0);
    b.R = t.N * t.N / dt;
    return b;
}

/// 1st-order GM: Φ = e^{−dt/Tc}, Qd = σ²(1 − e^{−2dt/Tc}), P0 = σ². Brown & Hwang (2012) chs. 2–3; Van Loan (1978).
inline StateBlock state_block(const GaussMarkov& t, double dt, std::size_t term = 0, const char* source = "gm") {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 1);
    const double variance = t.sigma * t.sigma;
    b.continuous = detail::kalman::continuous_form(Eigen::MatrixXd::Constant(1, 1, -1.0 / t.tc), Eigen::MatrixXd::Ones(1, 1),
                                                   Eigen::MatrixXd::Constant(1, 1, 2.0 * variance / t.tc));
    b.Phi(0, 0) = std::exp(-dt / t.tc);
    b.Qd(0, 0) = -variance * std::expm1(-2.0 * dt / t.tc);  // exact for dt ≪ Tc too
    b.P0(0, 0) = variance;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe("gm", "", source, term, detail::kalman::state_parameters(t)));
    return b;
}

/// Random walk: Φ = 1, Qd = K²·dt, P0 = 0. Brown & Hwang (2012) chs. 2–3 (Wiener process).
inline StateBlock state_block(const RandomWalk& t, double dt, std::size_t term = 0) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 1);
    b.continuous = detail::kalman::continuous_form(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                                   Eigen::MatrixXd::Constant(1, 1, t.K * t.K));
    b.Phi(0, 0) = 1;
    b.Qd(0, 0) = t.K * t.K * dt;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe("rw", "", "rw", term, detail::kalman::state_parameters(t)));
    return b;
}

/// Rate ramp as offset and rate: Φ = [1 dt; 0 1], Qd = 0, H = [1 0], P0 = diag(0, R²). Brown & Hwang (2012)
/// chs. 2–3 (random ramp).
inline StateBlock state_block(const RateRamp& t, double dt, std::size_t term = 0) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2, 2);
    F(0, 1) = 1;
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2, 1);
    L(1, 0) = 1;
    b.continuous = detail::kalman::continuous_form(F, L, Eigen::MatrixXd::Zero(1, 1));
    b.Phi << 1, dt, 0, 1;
    b.P0(1, 1) = t.R * t.R;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe("ramp", "offset", "ramp", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe("ramp", "rate", "ramp", term, detail::kalman::state_parameters(t)));
    return b;
}

/// Quantization as a two-state delay line of white θ/dt: Φ = [0 0; 1 0], Qd = diag(Q²/dt², 0), H = [1 −1],
/// P0 = (Q²/dt²)·I; exact (see the file comment). IEEE Std 952-1997 Annex C (y = Δθ/dt); Maybeck (1979) ch. 4.
inline StateBlock state_block(const Quantization& t, double dt, std::size_t term = 0) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    const double variance = (t.Q / dt) * (t.Q / dt);
    b.Phi(1, 0) = 1;
    b.Qd(0, 0) = variance;
    b.P0 = variance * Eigen::MatrixXd::Identity(2, 2);
    b.H << 1, -1;
    b.states.push_back(detail::kalman::describe("quant", "next", "quant", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe("quant", "current", "quant", term, detail::kalman::state_parameters(t)));
    return b;
}

/// Sinusoid as a harmonic oscillator: Φ = rotation by θ = 2πf0·dt, Qd = 0, H = [1 0], P0 = (A²/2)·I.
/// Brown & Hwang (2012) chs. 2–3 (harmonic oscillator); exact in autocovariance for a uniform random phase.
inline StateBlock state_block(const Sinusoid& t, double dt, std::size_t term = 0) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    const double omega = 2.0 * detail::pi * t.f0;
    Eigen::MatrixXd F(2, 2);
    F << 0, omega, -omega, 0;
    b.continuous = detail::kalman::continuous_form(F, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
    // θ reduced by whole cycles first, so that it keeps its accuracy when f0·dt is large.
    const double cycles = t.f0 * dt - std::nearbyint(t.f0 * dt);
    const double theta = 2.0 * detail::pi * cycles;
    b.Phi << std::cos(theta), std::sin(theta), -std::sin(theta), std::cos(theta);
    b.P0 = 0.5 * t.A * t.A * Eigen::MatrixXd::Identity(2, 2);
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe("sine", "in_phase", "sine", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe("sine", "quadrature", "sine", term, detail::kalman::state_parameters(t)));
    return b;
}

/// 2nd-order Gauss–Markov as (x [u], x' [u/s]): F = [0 1; −ω₀² −2ζω₀], L = [0; 1], Qc = q = 4ζω₀³σ²;
/// Φ = e^{F·dt} and Qd = ∫₀^dt e^{Fs}LQcLᵀe^{Fᵀs} ds exact (closed form and series, models.hpp's gm2_step;
/// equal to Van Loan's); P0 = diag(σ², ω₀²σ²) (stationary); H = [1 0]. Brown & Hwang (2012) chs. 2–3.
inline StateBlock state_block(const SecondOrderGaussMarkov& t, double dt, std::size_t term = 0) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    Eigen::MatrixXd F(2, 2);
    F << 0, 1, -t.w0 * t.w0, -2.0 * t.zeta * t.w0;
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2, 1);
    L(1, 0) = 1;
    b.continuous = detail::kalman::continuous_form(F, L, Eigen::MatrixXd::Constant(1, 1, t.q()));
    const detail::models::Gm2Step step = detail::models::gm2_step(t, dt);
    b.Phi << step.phi[0][0], step.phi[0][1], step.phi[1][0], step.phi[1][1];
    b.Qd << step.qd11, step.qd12, step.qd12, step.qd22;
    b.P0(0, 0) = t.sigma * t.sigma;
    b.P0(1, 1) = t.w0 * t.w0 * t.sigma * t.sigma;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe("gm2", "value", "gm2", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe("gm2", "rate", "gm2", term, detail::kalman::state_parameters(t)));
    return b;
}

// ---------------------------------------------------------------------------------------------------------
// Flicker noise as a bank of Gauss–Markov states.

/// A flicker term's bank and how well it imitates the plateau.
struct FlickerBank {
    std::vector<GaussMarkov> terms;  ///< the bank, ascending Tc
    StateBlock block;                ///< their states (type "gm", source "flicker")
    FlickerBand band;
};

namespace detail::kalman {

/// Throws invalid_argument unless lo, hi are finite, dt <= lo and hi >= 100·lo.
inline void check_band(double lo, double hi, double dt) {
    if (lo == 0 && hi == 0)
        throw_invalid_argument("flicker bank: a flicker term needs a band [lo, hi] s of at least two decades over which "
                               "its Gauss-Markov bank matches the plateau (KalmanOptions::with_band; allan kalman --band LO,HI)");
    const std::string band = "[" + models::number(lo) + ", " + models::number(hi) + "] s";
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && hi > 0))
        throw_invalid_argument("flicker bank: the band " + band + " must be finite and positive (a flicker term needs "
                               "a band [lo, hi] s over which its Gauss-Markov bank matches the plateau)");
    if (lo < dt * (1 - band_slack))
        throw_invalid_argument("flicker bank: the band " + band + " starts below the step dt = " + models::number(dt) +
                               " s (an Allan curve of samples at dt starts at tau = dt)");
    if (hi < two_decades * lo * (1 - band_slack))
        throw_invalid_argument("flicker bank: the band " + band + " must span at least two decades (hi >= 100 lo)");
}

/// Cluster sizes m with τ = m·dt in [lo, hi]: log-spaced, `per_decade` per decade, deduplicated, with
/// every m up to `every_up_to`, and both ends.
inline std::vector<std::int64_t> band_cluster_sizes(double lo, double hi, double dt, int per_decade, std::int64_t every_up_to) {
    const auto m_lo = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(lo / dt * (1 - band_slack))));
    const auto m_hi = std::max(m_lo, static_cast<std::int64_t>(std::floor(hi / dt * (1 + band_slack))));
    std::vector<std::int64_t> m;
    for (std::int64_t k = m_lo; k <= std::min(m_hi, m_lo + every_up_to); ++k) m.push_back(k);
    const double decades = std::log10(static_cast<double>(m_hi) / static_cast<double>(m_lo));
    const int steps = static_cast<int>(std::ceil(decades * per_decade));
    for (int i = 0; i <= steps; ++i) {
        const double x = static_cast<double>(m_lo) * std::pow(10.0, decades * i / std::max(steps, 1));
        m.push_back(std::clamp(static_cast<std::int64_t>(std::llround(x)), m_lo, m_hi));
    }
    m.push_back(m_hi);
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    return m;
}

/// Correlation times from lo/tc_below_band to hi·tc_above_band, `per_decade` per decade [s].
inline std::vector<double> bank_correlation_times(double lo, double hi, int per_decade) {
    const double first = lo / tc_below_band, last = hi * tc_above_band;
    const int count = static_cast<int>(std::ceil(std::log10(last / first) * per_decade)) + 1;
    std::vector<double> tc;
    for (int j = 0; j < count; ++j) tc.push_back(first * std::pow(10.0, static_cast<double>(j) / per_decade));
    return tc;
}

/// The flicker plateau 2B²ln2/π over B² (models.hpp's avar(FlickerNoise)).
inline double unit_plateau() { return avar(FlickerNoise::from_coefficient(1.0), 1.0); }

/// max over m of |√(Σ_j AVAR_j(m)/plateau) − 1| for a bank of unit B.
inline double bank_worst_error(const std::vector<GaussMarkov>& bank, const std::vector<std::int64_t>& m, double dt) {
    double worst = 0;
    for (std::int64_t mk : m) {
        double a = 0;
        for (const GaussMarkov& g : bank) a += avar_discrete(g, mk, dt);
        worst = std::max(worst, std::abs(std::sqrt(a / unit_plateau()) - 1.0));
    }
    return worst;
}

/// The unit-B bank on `tc` whose sampled Allan variance best matches the plateau, in relative least squares
/// over the cluster sizes `m` (variances σ_j² >= 0 by NNLS; zero ones dropped).
inline std::vector<GaussMarkov> fit_unit_bank(const std::vector<double>& tc, const std::vector<std::int64_t>& m, double dt) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(m.size()), static_cast<Eigen::Index>(tc.size()));
    for (std::size_t k = 0; k < m.size(); ++k)
        for (std::size_t j = 0; j < tc.size(); ++j)
            A(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) =
                avar_discrete(GaussMarkov::from_sigma(tc[j], 1.0), m[k], dt) / unit_plateau();
    const Eigen::VectorXd variance = detail::non_negative_least_squares(A, Eigen::VectorXd::Ones(A.rows()));
    std::vector<GaussMarkov> bank;
    for (std::size_t j = 0; j < tc.size(); ++j)
        if (variance(static_cast<Eigen::Index>(j)) > 0)
            bank.push_back(GaussMarkov::from_sigma(tc[j], std::sqrt(variance(static_cast<Eigen::Index>(j)))));
    return bank;
}

}  // namespace detail::kalman

/// The Gauss–Markov bank of a flicker term at step dt [s] over the band [options.band_lo, band_hi] s: GM
/// correlation times log-spaced from lo/100 to 10·hi, their variances fitted (non-negative least squares on
/// the relative error of the sampled Allan variance, models.hpp's avar_discrete, against the plateau
/// 2B²ln2/π); the density starts at 1 per decade and rises until the worst ADEV error over the band (every
/// m up to 2000 clusters above the band's start, then 200 per decade) is within options.flicker_tolerance.
/// A superposition of Lorentzians with equal weight per ln Tc has a 1/f PSD (Keshner 1982; van der Ziel 1950),
/// which is why such a bank works. Throws invalid_argument for a bad dt or B, a band not finite and positive,
/// starting below dt or narrower than two decades, or when no density up to max_states_per_decade meets the
/// tolerance.
inline FlickerBank flicker_bank(const FlickerNoise& t, double dt, const KalmanOptions& options, std::size_t term = 0) {
    namespace dk = detail::kalman;
    detail::models::check(t);
    dk::check_step(dt);
    dk::check_band(options.band_lo, options.band_hi, dt);
    if (!(options.flicker_tolerance > 0 && options.flicker_tolerance < 1))
        detail::throw_invalid_argument("flicker bank: the tolerance must lie in (0, 1), got " + detail::models::number(options.flicker_tolerance));
    const auto fit_m = dk::band_cluster_sizes(options.band_lo, options.band_hi, dt, dk::fit_points_per_decade, 0);
    const auto check_m = dk::band_cluster_sizes(options.band_lo, options.band_hi, dt, dk::check_points_per_decade, dk::every_m_up_to);
    for (int per_decade = 1; per_decade <= options.max_states_per_decade; ++per_decade) {
        const std::vector<GaussMarkov> unit = dk::fit_unit_bank(dk::bank_correlation_times(options.band_lo, options.band_hi, per_decade), fit_m, dt);
        const double worst = dk::bank_worst_error(unit, check_m, dt);
        if (worst > options.flicker_tolerance) continue;
        FlickerBank bank;
        bank.band = {options.band_lo, options.band_hi, worst, per_decade};
        const Eigen::Index n = static_cast<Eigen::Index>(unit.size());
        bank.block = dk::empty_block(term, n);
        Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n), Qc = Eigen::MatrixXd::Zero(n, n);
        for (Eigen::Index j = 0; j < n; ++j) {
            const GaussMarkov g = GaussMarkov::from_sigma(unit[static_cast<std::size_t>(j)].tc, t.B * unit[static_cast<std::size_t>(j)].sigma);
            const StateBlock one = state_block(g, dt, term, "flicker");
            bank.terms.push_back(g);
            F(j, j) = one.continuous->F(0, 0);
            Qc(j, j) = one.continuous->Qc(0, 0);
            bank.block.Phi(j, j) = one.Phi(0, 0);
            bank.block.Qd(j, j) = one.Qd(0, 0);
            bank.block.P0(j, j) = one.P0(0, 0);
            bank.block.H(j) = 1;
            bank.block.states.push_back(one.states[0]);
            bank.block.states.back().params.push_back({"B", t.B});
        }
        bank.block.continuous = dk::continuous_form(F, Eigen::MatrixXd::Identity(n, n), Qc);
        return bank;
    }
    detail::throw_invalid_argument("flicker bank: no bank of up to " + std::to_string(options.max_states_per_decade) +
                                   " states per decade keeps the Allan deviation within " +
                                   detail::models::number(options.flicker_tolerance) + " of the plateau over the band");
}

// ---------------------------------------------------------------------------------------------------------
// The whole model.

namespace detail::kalman {

/// Block-diagonal assembly of the blocks' Φ, Qd, P0, H, R and state descriptions.
inline void assemble(StateSpaceModel& s) {
    Eigen::Index n = 0;
    for (const StateBlock& b : s.blocks) n += b.Phi.rows();
    s.Phi = Eigen::MatrixXd::Zero(n, n);
    s.Qd = Eigen::MatrixXd::Zero(n, n);
    s.P0 = Eigen::MatrixXd::Zero(n, n);
    s.H = Eigen::RowVectorXd::Zero(n);
    s.R = 0;
    Eigen::Index at = 0;
    for (const StateBlock& b : s.blocks) {
        const Eigen::Index k = b.Phi.rows();
        s.Phi.block(at, at, k, k) = b.Phi;
        s.Qd.block(at, at, k, k) = b.Qd;
        s.P0.block(at, at, k, k) = b.P0;
        s.H.segment(at, k) = b.H;
        s.R += b.R;
        s.states.insert(s.states.end(), b.states.begin(), b.states.end());
        at += k;
    }
}

}  // namespace detail::kalman

inline double avar_of_state_space(const StateSpaceModel& s, std::int64_t m);

namespace detail::kalman {

constexpr double round_trip_tolerance = 1e-6;
constexpr double largest_initial_variance = 1e6;  ///< × the model's largest Allan variance up to the span
constexpr double default_span_steps = 1e6;
constexpr std::int64_t round_trip_largest_m = 4096;

/// The checks of to_state_space (its comment): each block's round trip and its measured states' P0.
inline void verify(const Model& model, const StateSpaceModel& s, const std::vector<Model>& exact, const KalmanOptions& o) {
    const double dt = s.dt;
    if (!(std::isfinite(o.span) && o.span >= 0))
        throw_invalid_argument("to_state_space: the span must be finite and >= 0 (0: 1e6 dt), got " + models::number(o.span) + " s");
    const double span = o.span > 0 ? o.span : default_span_steps * dt;
    const auto m_span = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(span / dt * (1 + band_slack))));
    double reference = 0;  // the model's largest Allan variance up to the span [u²]
    for (std::int64_t m = 1;; m = std::min(2 * m, m_span)) {
        reference = std::max(reference, avar_discrete(model, m, dt));
        if (m == m_span) break;
    }
    const auto label = [&](std::size_t i) {
        return "to_state_space: term " + std::to_string(i) + " (" + to_string(model.terms[i]) + "): ";
    };
    for (std::size_t b = 0; b < s.blocks.size(); ++b) {
        const StateBlock& block = s.blocks[b];
        for (Eigen::Index j = 0; j < block.P0.rows(); ++j) {
            const double seen = block.P0(j, j) * block.H(j) * block.H(j);
            if (!(seen <= largest_initial_variance * reference)) {
                const std::string type = term_name(model.terms[block.term]);
                const std::string why = type == "gm"    ? "; a correlation time far beyond the span is a random walk, not a GM (use rw)"
                                        : type == "gm2" ? "; a gm2 whose 1/w0 is far beyond the span is a random walk or a ramp over it"
                                                        : "";
                throw_invalid_argument(label(block.term) + "P0 = " + models::number(block.P0(j, j)) + " u^2 exceeds 1e6 x the model's "
                                       "largest Allan variance up to the span (" + models::number(span) + " s), " +
                                       models::number(reference) + " u^2" + why);
            }
        }
        StateSpaceModel one;
        one.dt = dt;
        one.blocks = {block};
        assemble(one);
        std::vector<std::int64_t> ms;
        for (std::int64_t m = 1; m <= std::min(m_span, round_trip_largest_m); m *= 2) ms.push_back(m);
        std::vector<double> want;
        double largest = 0;
        for (std::int64_t m : ms) largest = std::max(largest, std::abs(want.emplace_back(avar_discrete(exact[b], m, dt))));
        for (std::size_t k = 0; k < ms.size(); ++k) {
            const double got = avar_of_state_space(one, ms[k]);
            // The floor at 1e-12 of the largest value lets a curve pass through 0 (a sinusoid at whole periods).
            if (!(std::abs(got - want[k]) <= round_trip_tolerance * std::abs(want[k]) + 1e-12 * largest))
                throw_invalid_argument(label(block.term) + "its states' Allan variance at m = " + std::to_string(ms[k]) + " is " +
                                       models::number(got) + " u^2, the term's is " + models::number(want[k]) +
                                       " u^2 (more than 1e-6 relative apart): the model cannot be represented at dt = " +
                                       models::number(dt) + " s");
        }
    }
}

}  // namespace detail::kalman

/// The model as filter states at step dt [s] (> 0): one block per term, in model order, assembled
/// block-diagonally (see the file comment for each term's block and P0). A flicker term needs
/// options.band_lo/band_hi (flicker_bank()); the band is ignored for a model without flicker.
///
/// The export checks what it hands over, term by term (allan::invalid_argument naming the term otherwise):
/// - the round trip: avar_of_state_space of the term's block equals avar_discrete of the term within 1e-6
///   relative at m = 1, 2, 4, … up to min(span/dt, 4096) (a flicker bank against the sum of its own GM terms:
///   how well the bank imitates flicker is FlickerBand::worst_error, bounded by the flicker tolerance);
/// - the initial variance: no measured state's P0 exceeds 1e6× the model's largest Allan variance over
///   m = 1, 2, 4, … up to the span (options.span, default 1e6·dt). A GM with Tc far beyond the span (or a gm2
///   with 1/ω₀ far beyond it) starts with a variance the data never see: over the span it is a random walk.
/// Throws invalid_argument for an empty model, a bad dt or span, a bad parameter, a bad flicker band, or a
/// term that fails a check.
inline StateSpaceModel to_state_space(const Model& model, double dt, const KalmanOptions& options = {}) {
    detail::kalman::check_step(dt);
    if (model.terms.empty()) detail::throw_invalid_argument("to_state_space: the model has no terms");
    StateSpaceModel s;
    s.dt = dt;
    std::vector<Model> exact;  // per block, the terms whose sampled curve the block reproduces exactly
    for (std::size_t i = 0; i < model.terms.size(); ++i) {
        std::visit(
            [&](const auto& t) {
                using T = std::decay_t<decltype(t)>;
                if constexpr (std::is_same_v<T, FlickerNoise>) {
                    FlickerBank bank = flicker_bank(t, dt, options, i);
                    if (!s.band || bank.band.worst_error > s.band->worst_error) s.band = bank.band;
                    s.blocks.push_back(std::move(bank.block));
                    exact.push_back(Model{std::vector<Term>(bank.terms.begin(), bank.terms.end())});
                } else {
                    s.blocks.push_back(state_block(t, dt, i));
                    exact.push_back(Model{{t}});
                }
            },
            model.terms[i]);
    }
    detail::kalman::assemble(s);
    detail::kalman::verify(model, s, exact, options);
    return s;
}

/// Exact Allan variance [u²] of the output y_k = H·x_k + v_k of a state-space model, taken as rate data at
/// interval dt averaged over clusters of m samples (docs/design.md §2), with x_0 ~ (0, P0): ȳ₂ − ȳ₁ = Σ_k c_k y_k
/// (c_k = ∓1/m) is a linear function of x_0, of the process noises w_0 … w_{2m−2} and of v_0 … v_{2m−1}, so
///     σ²(m) = ½·(a·P0·aᵀ + Σ_i b_i·Qd·b_iᵀ + 2R/m),
/// a = Σ_k c_k·H·Φ^k, b_i = Σ_{k>i} c_k·H·Φ^{k−1−i}, by the backward recursion b_{i−1} = c_i·H + b_i·Φ;
/// O(m·n²). This is the expectation of the overlapping estimator when the state is stationary (and of the
/// first term of either estimator otherwise; every block here has stationary output increments). Throws invalid_argument for m < 1 or an inconsistent model.
inline double avar_of_state_space(const StateSpaceModel& s, std::int64_t m) {
    if (m < 1) detail::throw_invalid_argument("avar_of_state_space: the cluster size m must be >= 1, got " + std::to_string(m));
    const Eigen::Index n = s.Phi.rows();
    if (s.Phi.cols() != n || s.Qd.rows() != n || s.Qd.cols() != n || s.P0.rows() != n || s.P0.cols() != n || s.H.size() != n)
        detail::throw_invalid_argument("avar_of_state_space: Phi, Qd, P0 must be n x n and H 1 x n");
    const double w = 1.0 / static_cast<double>(m);
    auto c = [&](std::int64_t k) { return k < m ? -w : w; };
    Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(n);  // b_{2m−1} = 0
    double process = 0;
    for (std::int64_t i = 2 * m - 2; i >= 0; --i) {
        b = c(i + 1) * s.H + b * s.Phi;
        process += b * s.Qd * b.transpose();
    }
    const Eigen::RowVectorXd a = c(0) * s.H + b * s.Phi;
    const double initial = a * s.P0 * a.transpose();
    return 0.5 * (initial + process + 2.0 * s.R * w);
}

}  // namespace allan
