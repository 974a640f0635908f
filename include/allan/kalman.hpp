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
#include <allan/error.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/term_traits.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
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

/// The dynamics of a state (StateDescription::dynamics): the model term's state-space form it belongs to.
enum class StateDynamics { gm, rw, ramp, quant, sine, gm2 };

/// A state's place within its term (StateDescription::state_role); `only` for one-state terms (gm, rw).
enum class StateRole { only, offset, rate, next, current, in_phase, quadrature, value };

/// "gm", "rw", "ramp", "quant", "sine" or "gm2", as StateDescription::type and the JSON write it.
const char* to_string(StateDynamics dynamics);

/// "offset", "rate", "next", "current", "in_phase", "quadrature", "value"; "" for StateRole::only.
const char* to_string(StateRole role);

/// What one state of a StateSpaceModel is, for a reader and for the JSON of `allan kalman`.
struct StateDescription {
    StateDynamics dynamics = StateDynamics::gm;  ///< its dynamics (`type` in words)
    StateRole state_role = StateRole::only;      ///< its place within a two-state term (`role` in words)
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

void check_step(double dt);

StateBlock empty_block(std::size_t term, Eigen::Index n);

ContinuousForm continuous_form(Eigen::MatrixXd F, Eigen::MatrixXd L, Eigen::MatrixXd Qc);

StateDescription describe(StateDynamics dynamics, StateRole role, const char* source, std::size_t term,
                                 std::vector<StateParameter> params);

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
StateBlock state_block(const WhiteNoise& t, double dt, std::size_t term = 0);

/// 1st-order GM: Φ = e^{−dt/Tc}, Qd = σ²(1 − e^{−2dt/Tc}), P0 = σ². Brown & Hwang (2012) chs. 2–3; Van Loan (1978).
StateBlock state_block(const GaussMarkov& t, double dt, std::size_t term = 0, const char* source = "gm");

/// Random walk: Φ = 1, Qd = K²·dt, P0 = 0. Brown & Hwang (2012) chs. 2–3 (Wiener process).
StateBlock state_block(const RandomWalk& t, double dt, std::size_t term = 0);

/// Rate ramp as offset and rate: Φ = [1 dt; 0 1], Qd = 0, H = [1 0], P0 = diag(0, R²). Brown & Hwang (2012)
/// chs. 2–3 (random ramp).
StateBlock state_block(const RateRamp& t, double dt, std::size_t term = 0);

/// Quantization as a two-state delay line of white θ/dt: Φ = [0 0; 1 0], Qd = diag(Q²/dt², 0), H = [1 −1],
/// P0 = (Q²/dt²)·I; exact (see the file comment). IEEE Std 952-1997 Annex C (y = Δθ/dt); Maybeck (1979) ch. 4.
StateBlock state_block(const Quantization& t, double dt, std::size_t term = 0);

/// Sinusoid as a harmonic oscillator: Φ = rotation by θ = 2πf0·dt, Qd = 0, H = [1 0], P0 = (A²/2)·I.
/// Brown & Hwang (2012) chs. 2–3 (harmonic oscillator); exact in autocovariance for a uniform random phase.
StateBlock state_block(const Sinusoid& t, double dt, std::size_t term = 0);

/// 2nd-order Gauss–Markov as (x [u], x' [u/s]): F = [0 1; −ω₀² −2ζω₀], L = [0; 1], Qc = q = 4ζω₀³σ²;
/// Φ = e^{F·dt} and Qd = ∫₀^dt e^{Fs}LQcLᵀe^{Fᵀs} ds exact (closed form and series, models.hpp's gm2_step;
/// equal to Van Loan's); P0 = diag(σ², ω₀²σ²) (stationary); H = [1 0]. Brown & Hwang (2012) chs. 2–3.
StateBlock state_block(const SecondOrderGaussMarkov& t, double dt, std::size_t term = 0);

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
void check_band(double lo, double hi, double dt);

/// Cluster sizes m with τ = m·dt in [lo, hi]: log-spaced, `per_decade` per decade, deduplicated, with
/// every m up to `every_up_to`, and both ends.
std::vector<std::int64_t> band_cluster_sizes(double lo, double hi, double dt, int per_decade, std::int64_t every_up_to);

/// Correlation times from lo/tc_below_band to hi·tc_above_band, `per_decade` per decade [s].
std::vector<double> bank_correlation_times(double lo, double hi, int per_decade);

/// The flicker plateau 2B²ln2/π over B² (models.hpp's avar(FlickerNoise)).
double unit_plateau();

/// max over m of |√(Σ_j AVAR_j(m)/plateau) − 1| for a bank of unit B.
double bank_worst_error(const std::vector<GaussMarkov>& bank, const std::vector<std::int64_t>& m, double dt);

/// The unit-B bank on `tc` whose sampled Allan variance best matches the plateau, in relative least squares
/// over the cluster sizes `m` (variances σ_j² >= 0 by NNLS; zero ones dropped).
std::vector<GaussMarkov> fit_unit_bank(const std::vector<double>& tc, const std::vector<std::int64_t>& m, double dt);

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
FlickerBank flicker_bank(const FlickerNoise& t, double dt, const KalmanOptions& options, std::size_t term = 0);

// ---------------------------------------------------------------------------------------------------------
// The whole model.

namespace detail::kalman {

/// Block-diagonal assembly of the blocks' Φ, Qd, P0, H, R and state descriptions.
void assemble(StateSpaceModel& s);

}  // namespace detail::kalman

double avar_of_state_space(const StateSpaceModel& s, std::int64_t m);

namespace detail::kalman {

constexpr double round_trip_tolerance = 1e-6;
constexpr double largest_initial_variance = 1e6;  ///< × the model's largest Allan variance up to the span
constexpr double default_span_steps = 1e6;
constexpr std::int64_t round_trip_largest_m = 4096;

/// The checks of to_state_space (its comment): each block's round trip and its measured states' P0.
void verify(const Model& model, const StateSpaceModel& s, const std::vector<Model>& exact, const KalmanOptions& o);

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
StateSpaceModel to_state_space(const Model& model, double dt, const KalmanOptions& options = {});

/// Exact Allan variance [u²] of the output y_k = H·x_k + v_k of a state-space model, taken as rate data at
/// interval dt averaged over clusters of m samples (docs/design.md §2), with x_0 ~ (0, P0): ȳ₂ − ȳ₁ = Σ_k c_k y_k
/// (c_k = ∓1/m) is a linear function of x_0, of the process noises w_0 … w_{2m−2} and of v_0 … v_{2m−1}, so
///     σ²(m) = ½·(a·P0·aᵀ + Σ_i b_i·Qd·b_iᵀ + 2R/m),
/// a = Σ_k c_k·H·Φ^k, b_i = Σ_{k>i} c_k·H·Φ^{k−1−i}, by the backward recursion b_{i−1} = c_i·H + b_i·Φ;
/// O(m·n²). This is the expectation of the overlapping estimator when the state is stationary (and of the
/// first term of either estimator otherwise; every block here has stationary output increments). Throws invalid_argument for m < 1 or an inconsistent model.
double avar_of_state_space(const StateSpaceModel& s, std::int64_t m);

}  // namespace allan
