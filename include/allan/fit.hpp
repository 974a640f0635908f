#pragma once
/// @file
/// Fitting a noise model to an Allan curve (Niu et al. 2013, Tables 3–10), by weighted least squares on
/// the logarithms of the Allan variances with weights fixed from the data:
///     min_θ Σ_k r_k²,   r_k = (ln â_k − ln a_k(θ) − b(ν_k)) / s(ν_k),
///     b(ν) = ψ(ν/2) − ln(ν/2),  s(ν) = √ψ′(ν/2),
/// where ν_k is the point's EDF, so that ν·â/a ~ χ²_ν gives E[ln â] = ln a + b(ν), Var[ln â] = s(ν)²
/// (ψ digamma, ψ′ trigamma). Why this objective: the GMWM-style weights V = 2a(θ)²/ν move with the model,
/// so a model r times too high costs at most ν/2 per point however large r is, while being too low costs
/// without bound — the optimizer was rewarded for overshooting where the curve turns over, exactly where
/// the correlation times are read. In the log domain 2× too high and 2× too low cost the same, and the
/// weights do not depend on θ, so no reweighting loop is needed.
///
/// A model that cannot follow the curve within the points' scatter (real receivers) gets a model error ε,
/// estimated by maximum likelihood and added to every point's sd of ln â (model_error()): otherwise the
/// thousands of EDF at small τ would decide the fit alone and leave the long-τ part, where the correlation
/// times are read, to fend for itself.
///
/// a_k(θ) is the exact expectation of the curve's statistic for the sampled series (models.hpp's
/// avar_discrete for adev/oadev, expected_statistic.hpp for mdev, tdev, hdev, ohdev) when τ0 is known, the
/// continuous Allan variance otherwise (adev/oadev only; totdev has no model curve and is refused). Amplitudes are
/// fitted on a log scale; correlation times (GM tc, gm2 1/ω₀) inside [τ0/2, 2·span], the range in which the
/// curve can identify them (a logistic map in log space); the data are scaled to unit variance first, so the
/// fit does not depend on the data's unit. Eigen's Levenberg–Marquardt runs from several starts (the given
/// one, scaled ones, amplitudes from non-negative least squares with the correlation times held, and
/// correlation times spread over the curve). Points with EDF < 3 are left out.
///
/// Uncertainties: by default the Gauss–Newton covariance, which treats the Allan points as independent and
/// so understates the scatter; with `bootstrap` > 0, a parametric bootstrap (that many series simulated from
/// the fitted model, each one's variances computed at the fitted points' m and fitted the same way, with the
/// data's weights; the replicas run on allan::threads() threads, and the sd is the same for any count). A parameter whose sd is unknown (at a bound of
/// the identifiable range, or not determined by the curve) has sd = +∞ and a note; a parameter whose sd
/// exceeds its value is flagged `identifiable = false`.

#include <allan/curve.hpp>
#include <allan/deviation.hpp>
#include <allan/error.hpp>
#include <allan/expected_statistic.hpp>
#include <allan/fit_check.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/parallel.hpp>
#include <allan/read_off.hpp>
#include <allan/simulate.hpp>
#include <allan/tau_grid.hpp>
#include <allan/term_traits.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace allan {

struct FitOptions {
    double tau0 = 0;          ///< sample interval [s] of the series; > 0 selects the exact discrete curves
    int bootstrap = 0;        ///< parametric bootstrap replicas for the sd (0: Gauss–Newton, understated)
    std::uint64_t seed = 1;   ///< seed of the bootstrap series
    double min_edf = 3;       ///< points with fewer equivalent degrees of freedom are left out
    int max_gm = 3;           ///< most 1st-order Gauss–Markov terms fit_auto tries
    /// Called after each bootstrap replica with (replicas done, replicas in all), e.g. to show progress.
    std::function<void(int, int)> on_bootstrap_replica;
    /// The data are quantised in steps of this [data unit] (resolution.hpp); > 0: fit_auto tries `quant`
    /// whatever the curve's slopes. 0: not quantised, or unknown.
    double quantum = 0;
};

/// One fitted parameter.
struct FittedParameter {
    std::string term;   ///< SPEC name of its term: "white", "gm", …
    std::string name;   ///< SPEC name of the parameter: "N", "tc", "sigma", …
    double value = 0;   ///< in the units of models.hpp
    double sd = 0;      ///< standard deviation, same unit; +∞ when unknown (see note)
    ParameterRole role = ParameterRole::amplitude;  ///< amplitudes scale with the data unit, times and frequencies do not
    bool identifiable = true;  ///< false when the sd is unknown or exceeds the value
    std::string note;          ///< why the sd is unknown or the parameter not identifiable; "" otherwise
    std::size_t term_index = 0;  ///< the position of its term in FitResult::model.terms
};

/// How a fit's parameter sd were found (FitResult::uncertainty_method).
enum class UncertaintyMethod {
    gauss_newton,  ///< from the information matrix, the points treated as independent: understated
    bootstrap,     ///< from FitOptions::bootstrap simulated series of the fitted model, each fitted again
};

struct FitResult {
    Model model;                             ///< the fitted model
    std::vector<FittedParameter> parameters; ///< in the order of the model's terms, each term's in SPEC order
    double cost = 0;                         ///< −2 ln L at the optimum: Σ r² (≈ points − parameters for a good fit) + Σ ln(1 + ε²/s²)
    double model_error = 0;                  ///< ε: the extra sd of ln â the model needed to follow the curve (0: within the points' scatter)
    int points_used = 0;
    UncertaintyMethod uncertainty_method = UncertaintyMethod::gauss_newton;
    int bootstrap_fitted = 0;                ///< bootstrap: the replicas fitted (those that failed give no sd)
    std::string uncertainty;                 ///< the same in words: "gauss-newton (points treated as independent: understated)" or "bootstrap K"
    double criterion = 0;                    ///< auto: cost + ln(points)·parameters of the chosen structure
    std::vector<std::string> selection;      ///< auto: each structure tried and its criterion, in order
    std::vector<std::string> notes;          ///< auto: terms replaced or dropped, and why
    FitVerdict verdict;                      ///< the model against every point of the curve (fit_check.hpp)
};

namespace detail::fitting {

using Role = ParameterRole;

/// A fitted parameter of a term (term_traits.hpp's `fitted` ones), pointing into the term.
struct FreeParameter {
    const char* name;
    double* value;
    Role role;
};

/// The fitted parameters of one term, amplitude last (linear_start() solves for it); a sine has none a fit
/// can use (its curve has zeros) and is refused.
std::vector<FreeParameter> free_parameters(Term& term);

/// The range [lo, hi] of a correlation time the curve can identify: τ0/2 … 2·span [s]; for an angular
/// frequency ω₀ [rad/s] the reciprocal range 1/(2·span) … 2/τ0.
struct Identifiable {
    double tau0 = 0, span = 0;
    double lo(Role r) const { return r == Role::correlation_time ? tau0 / 2 : 1 / (2 * span); }
    double hi(Role r) const { return r == Role::correlation_time ? 2 * span : 2 / tau0; }
};

double logistic(double u);

/// τ_peak·ω₀ of a gm2 term's Allan deviation for a damping ζ other than read_off.hpp's 1/√2: a
/// golden-section search of the continuous curve (models.hpp) in ln τ.
double gm2_peak_tau_times_w0_for(double zeta);

/// The τ [s] at which a gm2 term's Allan deviation peaks.
double gm2_peak_tau(const SecondOrderGaussMarkov& t);

/// The fitted coordinates: ln(amplitude), and for a bounded parameter p the logit of its position in
/// [ln lo, ln hi]; a start outside the range is moved just inside it.
Eigen::VectorXd pack(Model& model, const Identifiable& range);

void unpack(Model& model, const Eigen::VectorXd& theta, const Identifiable& range);

/// d ln p / dθ of each coordinate at θ (1 for amplitudes), to carry an sd from θ to ln p.
Eigen::VectorXd log_derivative(Model model, const Eigen::VectorXd& theta, const Identifiable& range);

/// Throws invalid_argument unless the fit has model curves for the curve's statistic.
void check_statistic(const Curve& curve, double tau0);

std::size_t parameter_count(const Model& shape);

/// The model's Allan variance at a point: when τ0 is known, each term's exact sampled curve (models.hpp's
/// avar_discrete; flicker: that of the Kasdin–Walter process simulate() makes); the continuous curves otherwise.
double model_avar(const Model& model, std::int64_t m, double tau, double tau0);

/// A usable Allan point, with the constants of its log-domain residual.
struct Point {
    Statistic stat;
    std::int64_t m;
    double tau, avar, edf;
    double log_bias;  ///< b(ν) = ψ(ν/2) − ln(ν/2): E[ln â] − ln a for ν·â/a ~ χ²_ν
    double data_sd;   ///< s(ν) = √ψ′(ν/2): the sd of ln â from the point's EDF
    double log_sd;    ///< √(s² + ε²): with the model error ε of the fit (model_error())
};

Point make_point(std::int64_t m, double tau, double avar, double edf, Statistic stat = Statistic::oadev);

/// The model's expectation of a point's statistic: the Allan variance as model_avar() gives it for adev and
/// oadev; expected_statistic.hpp's exact curve of the sampled series for mdev, tdev, hdev and ohdev.
double model_value(const Model& model, const Point& p, double tau0);

/// The residual of a point for model value a: (ln â − ln a − b)/s; a non-positive or non-finite a gives a
/// huge residual (LM backs off).
double residual(const Point& p, double a);

/// The cost of a model as it is: −2 ln L up to a constant, Σ r² + Σ ln(1 + ε²/s²) (the second sum is 0
/// without a model error).
double cost_at(const Model& model, const std::vector<Point>& points, double tau0);

/// The points with a model error ε: each ln â gets the sd √(s² + ε²).
std::vector<Point> with_model_error(std::vector<Point> points, double epsilon);

/// The maximum-likelihood model error ε for a model: the extra sd of ln â, common to all points, that a
/// model which does not follow the curve within the points' own scatter needs (0 when it does). With
/// d_k = ln â_k − ln a_k − b_k and v_k = s_k², ε² solves Σ d²/(v+ε²)² = Σ 1/(v+ε²) (bisection; the
/// Gaussian likelihood of the log-variances with an extra variance term, as for intrinsic scatter).
double model_error(const Model& model, const std::vector<Point>& points, double tau0);

/// LM from one start; returns the cost Σ r² and leaves the optimum in `model`.
double fit_from(Model& model, const std::vector<Point>& points, double tau0, const Identifiable& range);

/// The points a fit uses: finite EDF >= min_edf and a positive variance.
std::vector<Point> usable_points(const Curve& curve, double min_edf);

/// A start with every amplitude from one linear solve: with the correlation times held, each term's
/// Allan variance is its squared amplitude times a fixed curve, so the squares follow from non-negative
/// least squares on the relative misfit Σ ((â_k − Σ_j c_j u_jk)/â_k)². Terms it sets to zero keep a tiny value.
Model linear_start(const Model& start, const std::vector<Point>& points, double tau0);

/// The same model with its correlation times spread log-uniformly over the curve's τ range (k bounded
/// parameters at the quantiles (j + ½)/k), amplitudes kept: a start independent of the given times.
Model spread_times(const Model& start, const std::vector<Point>& points);

/// Gauss–Markov terms in ascending correlation time, so that the k-th GM of two fits is the same term
/// (otherwise two GMs may swap places between bootstrap replicas).
void order_gauss_markov(Model& model);

/// The data's scale: the first usable variance. Fits run on points divided by it (and models scaled by
/// 1/√scale), so that the result does not depend on the data's unit. One point, not a mean of logs: the
/// quotient of two variances keeps the data's relative precision at any unit (a mean of logs near ±460 for
/// data in 1e±100 would not), so a series in another unit gives the same normalised points to ~1e-16.
double variance_scale(const std::vector<Point>& points);

/// v rounded to 32 significant bits (a relative step of 2.3e-10). The objective is flat to ~1e-8 in ln p along
/// correlated parameters (tc against rw K), so where LM stops there depends on the data's last bits; the
/// normalised points and starts are rounded so that data in another unit (×k: quotients that differ by a few
/// 1e-16) give the same fit, and amplitudes exactly k times as large. A quotient lands on the other
/// side of a rounding step with a chance of ~1e-6; 2.3e-10 is far below any point's scatter.
double to_32_bits(double v);

std::vector<Point> normalised(std::vector<Point> points, double scale);

/// `model` scaled by 1/√scale into the normalised unit, its fitted parameters rounded as the points are.
Model normalised(const Model& model, double scale);

/// The best of the fits from the given start, from starts scaled by 1/3 and 3 (times kept), from the linear
/// (NNLS) start, and from times spread over the curve with linear amplitudes.
FitResult fit_points(const Model& start, const std::vector<Point>& points, double tau0, const Identifiable& range,
                            double min_edf);

/// Throws invalid_argument when every variance of the curve is 0: the series was constant (its unit aside,
/// nothing a model could follow; require_fittable_series() says so with the value).
void require_varying_curve(const Curve& curve);

/// The range of identifiable correlation times for a curve: τ0 from the options or the curve, the span
/// from the curve's length (at least its largest τ).
Identifiable identifiable_range(const Curve& curve, const FitOptions& o);

/// Whether a bounded parameter sits at (within 2 % in log of) an end of its identifiable range.
bool at_bound(double value, Role role, const Identifiable& range);

/// sd of ln p for every parameter, from the Gauss–Newton information matrix at θ; +∞ for a parameter
/// along a direction the curve does not determine (eigenvalue below 1e-10 of the largest).
Eigen::VectorXd gauss_newton_log_sd(const Model& model, const std::vector<Point>& points, double tau0, const Identifiable& range);

/// The cluster sizes of the fitted points: all a bootstrap replica needs to compute.
TauGrid fitted_grid(const std::vector<Point>& points);

/// One bootstrap replica: `samples` rate samples of `fitted` simulated from `seed`, its statistic at the
/// fitted points' m only and without intervals, fitted from `fitted`; ln|p| of each fitted parameter, in
/// the fit's order. The replica's points keep the data's EDF (so their weights and log bias): the fit's
/// weights are fixed from the data, and a replica repeats that fit on new variances. `cache` is shared by
/// the replicas (one length). Throws invalid_argument when the replica cannot be fitted.
Eigen::VectorXd bootstrap_replica(const Model& fitted, Statistic stat, const std::vector<Point>& points, const TauGrid& grid,
                                         std::int64_t samples, double tau0, const Identifiable& range, double min_edf,
                                         std::uint64_t seed, SimulationCache& cache);

/// Every bootstrap replica b = 0 … count−1 of bootstrap_replica() from seed + b, on up to threads()
/// threads (parallel.hpp); slot b holds replica b, or nothing when it could not be fitted, whatever the
/// thread count. `progress` (if set) is called under a lock with (replicas done, count), the counts rising.
std::vector<std::optional<Eigen::VectorXd>> bootstrap_replicas(const Model& fitted, Statistic stat, const std::vector<Point>& points,
                                                                      std::int64_t samples, double tau0, const Identifiable& range,
                                                                      double min_edf, std::uint64_t seed, int count,
                                                                      const std::function<void(int, int)>& progress);

}  // namespace detail::fitting

/// The model's expectation of every point of `curve` (its statistic; the exact curves of the sampled series
/// when tau0 [s] > 0, the continuous Allan variance otherwise), in the unit of the curve's avar: what the fit
/// compares the curve with, for plots, tables and judge_fit().
std::vector<double> model_curve(const Model& model, const Curve& curve, double tau0);

/// Throws invalid_argument when the valid (non-NaN) samples of a series leave no noise to model: all equal
/// ("the series is constant (every value is X)"), or spread over less than 1e-150 of the data unit, where
/// every variance (of order spread²) falls below 1e-300, among the denormals (rescale such data). For the
/// commands, before the curve is fitted; fit() and fit_auto() check the curve itself.
template <class Derived>
void require_fittable_series(const Eigen::DenseBase<Derived>& y) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        const double v = static_cast<double>(y.derived().coeff(k));
        if (std::isnan(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    if (!(lo <= hi)) detail::throw_invalid_argument("fit: the series has no valid sample");
    if (lo == hi) detail::throw_invalid_argument("the series is constant (every value is " + detail::models::number(lo) + "): there is no noise to model");
    if (hi - lo < 1e-150)
        detail::throw_invalid_argument("the series varies by only " + detail::models::number(hi - lo) +
                                       ": its variances underflow double precision; rescale the data (e.g. to another unit)");
}

/// Fits the structure of `start` (its values are the starting guesses) to an Allan curve with intervals
/// (its points' EDF give the weights). GM terms come back in ascending Tc; a ramp's sign is not
/// determined by an Allan curve (R²τ²/2) and comes back positive. `curve.stat` and the curve's m values are what the bootstrap
/// repeats. Throws invalid_argument for a sine term, a zero starting value, or too few usable points.
FitResult fit(const Curve& curve, const Model& start, const FitOptions& options = {});

namespace detail::fitting {

double criterion(double cost, std::size_t parameters, std::size_t points);

/// A starting guess for a term added to `current`, read from where the curve most exceeds the current fit.
Term starting_term(const std::string& type, const Model& current, const std::vector<Point>& points, double tau0);

/// The most starts starting_terms() gives a Gauss–Markov term.
inline constexpr std::size_t starts_per_hump = 3;

/// The starting guesses fit_auto() tries for a term: starting_term()'s, and for gm and gm2 also one at each
/// other hump of the unexplained share (of the curve itself, with no model yet), the highest first, each a
/// decade or more from the others, up to starts_per_hump. A single start at the worst-explained point fails
/// when an early term (a flicker floor) has absorbed the hump: white + flicker + GM data then ended as
/// flicker alone, the GM's start at τ0 collapsing into white noise.
std::vector<Term> starting_terms(const std::string& type, const Model& current, const std::vector<Point>& points, double tau0);

/// Whether the curve's Allan deviation is clearly steeper than `limit` somewhere: some pair of points two
/// octaves or more apart whose slope passes `limit` by more than 0.1 (read_off.hpp's slope tolerance) and by
/// more than 3 sd (the sd from the points' log-variance sd; 3, not 2, because some 40 pairs are tried).
/// `rising`: slope > limit; otherwise slope < limit.
bool steeper_than(const std::vector<Point>& points, double limit, bool rising);

/// The terms whose characteristic slope the curve shows: the automatic fit tries a term only then. White,
/// flicker, random walk and first-order GM (slopes −½ … +½) always; the second-order GM and the ramp (slope
/// +1) only where the curve rises significantly faster than +½ (smoothed data: receiver filters, SA);
/// quantization (slope −1) only where it falls significantly faster than −½. Otherwise a term of a slope the
/// data never show would win on a chance difference: a ramp for a random walk, quantization for white noise.
/// Quantised data (`quantised`: FitOptions::quantum > 0) admit quantization regardless: the data say it.
struct CandidateGate {
    bool steep_rise = false, steep_fall = false, quantised = false;
    explicit CandidateGate(const std::vector<Point>& points, bool quantised_data = false)
        : steep_rise(steeper_than(points, 0.5, true)), steep_fall(steeper_than(points, -0.5, false)), quantised(quantised_data) {}
    bool allows(const std::string& type) const {
        if (type == "gm2" || type == "ramp") return steep_rise;
        if (type == "quant") return steep_fall || quantised;
        return true;
    }
};

/// A structure with every term that sits at an end of its identifiable range replaced by the term it
/// degenerates to (a GM with tc below 2τ0 is white noise, one beyond the span a random walk), or dropped
/// when the model has that term already. Returns whether anything changed; says what in `notes`.
bool resolve_degenerate(Model& model, const Identifiable& range, std::vector<std::string>& notes);

/// The fit of a candidate structure, with degenerate terms resolved and refitted until none is left.
FitResult fit_structure(Model candidate, const std::vector<Point>& points, double tau0, const Identifiable& range, double min_edf,
                               std::vector<std::string>& notes);

/// One candidate structure of fit_auto()'s passes: whether it was tried, its fit and criterion, or its failure.
struct TriedStructure {
    bool fitted = false;
    FitResult result;
    double criterion = std::numeric_limits<double>::infinity();
    std::vector<std::string> notes;
    std::exception_ptr failure;
};

/// try_one(k, slot) for candidates k = 0 … count−1, a wave of threads() at a time (parallel.hpp), each into
/// its own slot; then judge(k, slot) in order for the tried ones until it returns true, a failure rethrown
/// in its place: what a serial loop that stops at the first accepted candidate does, for any thread count.
template <class Try, class Judge>
void first_accepted(std::size_t count, Try&& try_one, Judge&& judge) {
    const std::size_t wave = inside_parallel_task() ? 1 : std::max<std::size_t>(1, allan::threads());
    for (std::size_t start = 0; start < count; start += wave) {
        std::vector<TriedStructure> tried(std::min(wave, count - start));
        parallel_for(static_cast<std::int64_t>(tried.size()), [&](std::int64_t j) {
            TriedStructure& t = tried[static_cast<std::size_t>(j)];
            try {
                try_one(start + static_cast<std::size_t>(j), t);
            } catch (...) {
                t.fitted = true;
                t.failure = std::current_exception();
            }
        });
        for (std::size_t j = 0; j < tried.size(); ++j) {
            if (!tried[j].fitted) continue;
            if (tried[j].failure) std::rethrow_exception(tried[j].failure);
            if (judge(start + j, tried[j])) return;
        }
    }
}

}  // namespace detail::fitting

/// Chooses the structure as well (`allan fit --model auto`): forward selection from the best single term,
/// adding at each step the term (white, flicker, rw, one more GM up to FitOptions::max_gm; gm2, ramp and quant only where
/// the curve shows their slopes, CandidateGate; quant also for quantised data, FitOptions::quantum) that
/// lowers the criterion cost + ln(points)·parameters (BIC-like; the cost is a χ² of correlated points, so
/// the penalty is deliberately strong), until no addition lowers it; then, where the cost still exceeds three
/// per point, a GM from each of its other starts (starting_terms), and then the pair of additions that lowers
/// it, if any (and single steps again); a term that ends at
/// the edge of its identifiable range is replaced by the term it degenerates to (white below 2τ0; beyond the
/// span a random walk for a GM, a ramp for a gm2 — judged at a gm2's peak τ) and the structure refitted; then a
/// backward pass drops any term whose removal does not raise the criterion, and an exchange pass replaces any
/// term by another candidate (from starting_term) where that lowers the criterion by more than 1e-3. The result's terms are put in the order of the candidate types (white, flicker, rw, quant, ramp, gm,
/// gm2) and fitted as fit() does.
FitResult fit_auto(const Curve& curve, const FitOptions& options = {});

/// The earlier form, with the GM limit beside the options.
[[deprecated("set FitOptions::max_gm")]] FitResult fit_auto(const Curve& curve, const FitOptions& options, int max_gm);

/// fit() and fit_auto() of a float curve: fitted in double (curve_cast), as the fit's arithmetic needs.
inline FitResult fit(const BasicCurve<float>& curve, const Model& start, const FitOptions& options = {}) {
    return fit(curve_cast<double>(curve), start, options);
}

inline FitResult fit_auto(const BasicCurve<float>& curve, const FitOptions& options = {}) {
    return fit_auto(curve_cast<double>(curve), options);
}

}  // namespace allan
