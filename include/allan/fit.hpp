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
#include <allan/detail/non_negative_least_squares.hpp>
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
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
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

struct FitResult {
    Model model;                             ///< the fitted model
    std::vector<FittedParameter> parameters; ///< in the order of the model's terms, each term's in SPEC order
    double cost = 0;                         ///< −2 ln L at the optimum: Σ r² (≈ points − parameters for a good fit) + Σ ln(1 + ε²/s²)
    double model_error = 0;                  ///< ε: the extra sd of ln â the model needed to follow the curve (0: within the points' scatter)
    int points_used = 0;
    std::string uncertainty;                 ///< "gauss-newton (points treated as independent: understated)" or "bootstrap K"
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
inline std::vector<FreeParameter> free_parameters(Term& term) {
    if (std::holds_alternative<Sinusoid>(term))
        throw_invalid_argument("fit: sine terms are not fitted (their curve has zeros a fit cannot follow)");
    std::vector<FreeParameter> out;
    for (const ParameterRef& p : parameters(term))
        if (p.fitted) out.push_back({p.name, p.value, p.role});
    std::stable_partition(out.begin(), out.end(), [](const FreeParameter& p) { return p.role != Role::amplitude; });
    return out;
}

/// The range [lo, hi] of a correlation time the curve can identify: τ0/2 … 2·span [s]; for an angular
/// frequency ω₀ [rad/s] the reciprocal range 1/(2·span) … 2/τ0.
struct Identifiable {
    double tau0 = 0, span = 0;
    double lo(Role r) const { return r == Role::correlation_time ? tau0 / 2 : 1 / (2 * span); }
    double hi(Role r) const { return r == Role::correlation_time ? 2 * span : 2 / tau0; }
};

inline double logistic(double u) { return 1 / (1 + std::exp(-u)); }

/// τ_peak·ω₀ of a gm2 term's Allan deviation for a damping ζ other than read_off.hpp's 1/√2: a
/// golden-section search of the continuous curve (models.hpp) in ln τ.
inline double gm2_peak_tau_times_w0_for(double zeta) {
    auto dev = [zeta](double x) { return std::sqrt(avar(SecondOrderGaussMarkov::from_sigma(1.0, 1.0, zeta), std::exp(x))); };
    double a = std::log(0.05), b = std::log(50.0);
    const double g = 0.6180339887498949;
    for (int it = 0; it < 80; ++it) {
        const double c = b - g * (b - a), d = a + g * (b - a);
        (dev(c) > dev(d) ? b : a) = (dev(c) > dev(d) ? d : c);
    }
    return std::exp(0.5 * (a + b));
}

/// The τ [s] at which a gm2 term's Allan deviation peaks.
inline double gm2_peak_tau(const SecondOrderGaussMarkov& t) {
    if (t.zeta == SecondOrderGaussMarkov::default_zeta) return gm2_peak_tau_times_w0 / t.w0;
    thread_local double zeta = -1, peak = 0;
    if (t.zeta != zeta) zeta = t.zeta, peak = gm2_peak_tau_times_w0_for(t.zeta);
    return peak / t.w0;
}

/// The fitted coordinates: ln(amplitude), and for a bounded parameter p the logit of its position in
/// [ln lo, ln hi]; a start outside the range is moved just inside it.
inline Eigen::VectorXd pack(Model& model, const Identifiable& range) {
    std::vector<double> theta;
    for (Term& t : model.terms)
        for (const FreeParameter& p : free_parameters(t)) {
            const double v = std::abs(*p.value);
            if (!(v > 0) || !std::isfinite(v))
                throw_invalid_argument(std::string("fit: the starting value of ") + term_name(t) + " " + p.name +
                                       " must be finite and non-zero");
            if (p.role == Role::amplitude) {
                theta.push_back(std::log(v));
                continue;
            }
            const double lo = std::log(range.lo(p.role)), hi = std::log(range.hi(p.role));
            const double f = std::clamp((std::log(v) - lo) / (hi - lo), 1e-4, 1 - 1e-4);
            theta.push_back(std::log(f / (1 - f)));
        }
    return Eigen::Map<Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(theta.size()));
}

inline void unpack(Model& model, const Eigen::VectorXd& theta, const Identifiable& range) {
    Eigen::Index i = 0;
    for (Term& t : model.terms)
        for (const FreeParameter& p : free_parameters(t)) {
            const double u = theta(i++);
            if (p.role == Role::amplitude) {
                *p.value = std::exp(u);
                continue;
            }
            const double lo = std::log(range.lo(p.role)), hi = std::log(range.hi(p.role));
            *p.value = std::exp(lo + (hi - lo) * logistic(u));
        }
}

/// d ln p / dθ of each coordinate at θ (1 for amplitudes), to carry an sd from θ to ln p.
inline Eigen::VectorXd log_derivative(Model model, const Eigen::VectorXd& theta, const Identifiable& range) {
    Eigen::VectorXd d(theta.size());
    Eigen::Index i = 0;
    for (Term& t : model.terms)
        for (const FreeParameter& p : free_parameters(t)) {
            const double s = logistic(theta(i));
            d(i) = p.role == Role::amplitude ? 1.0 : (std::log(range.hi(p.role)) - std::log(range.lo(p.role))) * s * (1 - s);
            ++i;
        }
    return d;
}

/// Throws invalid_argument unless the fit has model curves for the curve's statistic.
inline void check_statistic(const Curve& curve, double tau0) {
    if (curve.stat == Statistic::adev || curve.stat == Statistic::oadev) return;
    if (!has_expected_statistic(curve.stat))
        throw_invalid_argument(std::string("fit: no model curve for ") + to_string(curve.stat) +
                               " (its expectation depends on the reflected record); fit oadev, adev, mdev, tdev, hdev or ohdev");
    if (!(tau0 > 0))
        throw_invalid_argument(std::string("fit: ") + to_string(curve.stat) +
                               " is fitted with the exact curves of the sampled series: give tau0 (rate data), or fit oadev");
}

inline std::size_t parameter_count(const Model& shape) {
    std::size_t n = 0;
    Model copy = shape;
    for (Term& t : copy.terms) n += free_parameters(t).size();
    return n;
}

/// The model's Allan variance at a point: when τ0 is known, each term's exact sampled curve (models.hpp's
/// avar_discrete; flicker: that of the Kasdin–Walter process simulate() makes); the continuous curves otherwise.
inline double model_avar(const Model& model, std::int64_t m, double tau, double tau0) {
    return tau0 > 0 ? avar_discrete(model, m, tau0) : avar(model, tau);
}

/// A usable Allan point, with the constants of its log-domain residual.
struct Point {
    Statistic stat;
    std::int64_t m;
    double tau, avar, edf;
    double log_bias;  ///< b(ν) = ψ(ν/2) − ln(ν/2): E[ln â] − ln a for ν·â/a ~ χ²_ν
    double data_sd;   ///< s(ν) = √ψ′(ν/2): the sd of ln â from the point's EDF
    double log_sd;    ///< √(s² + ε²): with the model error ε of the fit (model_error())
};

inline Point make_point(std::int64_t m, double tau, double avar, double edf, Statistic stat = Statistic::oadev) {
    const LogChiSquareMoments b = log_chi_square_moments(edf);  // fit_check.hpp: the same residual as the verdict's
    return {stat, m, tau, avar, edf, b.mean, b.sd, b.sd};
}

/// The model's expectation of a point's statistic: the Allan variance as model_avar() gives it for adev and
/// oadev; expected_statistic.hpp's exact curve of the sampled series for mdev, tdev, hdev and ohdev.
inline double model_value(const Model& model, const Point& p, double tau0) {
    if (p.stat == Statistic::adev || p.stat == Statistic::oadev) return model_avar(model, p.m, p.tau, tau0);
    return expected_statistic(model, p.stat, p.m, tau0);
}

/// The residual of a point for model value a: (ln â − ln a − b)/s; a non-positive or non-finite a gives a
/// huge residual (LM backs off).
inline double residual(const Point& p, double a) {
    const double r = (std::log(p.avar) - std::log(a) - p.log_bias) / p.log_sd;
    return std::isfinite(r) ? r : 1e100;
}

/// The residuals of a structure at coordinates θ.
struct Residuals : Eigen::DenseFunctor<double> {
    Residuals(const Model& shape, const std::vector<Point>& points, double tau0, const Identifiable& range)
        : Eigen::DenseFunctor<double>(static_cast<int>(parameter_count(shape)), static_cast<int>(points.size())),
          shape_(shape), points_(points), tau0_(tau0), range_(range) {}

    int operator()(const InputType& theta, ValueType& r) const {
        // A step to absurd coordinates (overflowing the model) is answered with huge residuals: LM backs off.
        if (!((theta.array().abs() < 300).all())) {
            r.setConstant(1e100);
            return 0;
        }
        Model model = shape_;
        unpack(model, theta, range_);
        for (std::size_t k = 0; k < points_.size(); ++k)
            r(static_cast<Eigen::Index>(k)) = residual(points_[k], model_value(model, points_[k], tau0_));
        return 0;
    }

    int df(const InputType& theta, JacobianType& jac) const {  // central differences in the coordinates
        ValueType plus(values()), minus(values());
        InputType t = theta;
        for (Eigen::Index j = 0; j < theta.size(); ++j) {
            const double h = 1e-6;
            t(j) = theta(j) + h;
            (*this)(t, plus);
            t(j) = theta(j) - h;
            (*this)(t, minus);
            t(j) = theta(j);
            jac.col(j) = (plus - minus) / (2 * h);
        }
        return 0;
    }

    const Model& shape_;
    const std::vector<Point>& points_;
    double tau0_;
    Identifiable range_;
};

/// The cost of a model as it is: −2 ln L up to a constant, Σ r² + Σ ln(1 + ε²/s²) (the second sum is 0
/// without a model error).
inline double cost_at(const Model& model, const std::vector<Point>& points, double tau0) {
    double cost = 0;
    for (const Point& p : points) {
        const double r = residual(p, model_value(model, p, tau0));
        cost += r * r + 2 * std::log(p.log_sd / p.data_sd);
    }
    return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

/// The points with a model error ε: each ln â gets the sd √(s² + ε²).
inline std::vector<Point> with_model_error(std::vector<Point> points, double epsilon) {
    for (Point& p : points) p.log_sd = std::sqrt(p.data_sd * p.data_sd + epsilon * epsilon);
    return points;
}

/// The maximum-likelihood model error ε for a model: the extra sd of ln â, common to all points, that a
/// model which does not follow the curve within the points' own scatter needs (0 when it does). With
/// d_k = ln â_k − ln a_k − b_k and v_k = s_k², ε² solves Σ d²/(v+ε²)² = Σ 1/(v+ε²) (bisection; the
/// Gaussian likelihood of the log-variances with an extra variance term, as for intrinsic scatter).
inline double model_error(const Model& model, const std::vector<Point>& points, double tau0) {
    std::vector<double> d2, v;
    double largest = 0;
    for (const Point& p : points) {
        const double d = std::log(p.avar) - std::log(model_value(model, p, tau0)) - p.log_bias;
        if (!std::isfinite(d)) return 0;
        d2.push_back(d * d);
        v.push_back(p.data_sd * p.data_sd);
        largest = std::max(largest, d * d);
    }
    auto slope = [&](double x) {  // d(ln L)/d(ε²), up to a factor ½
        double sum = 0;
        for (std::size_t k = 0; k < d2.size(); ++k) sum += d2[k] / ((v[k] + x) * (v[k] + x)) - 1 / (v[k] + x);
        return sum;
    };
    if (!(slope(0) > 0) || !(largest > 0)) return 0;
    double lo = 0, hi = largest;
    for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (slope(mid) > 0 ? lo : hi) = mid;
    }
    return std::sqrt(0.5 * (lo + hi));
}

/// LM from one start; returns the cost Σ r² and leaves the optimum in `model`.
inline double fit_from(Model& model, const std::vector<Point>& points, double tau0, const Identifiable& range) {
    Eigen::VectorXd theta = pack(model, range);
    Residuals f(model, points, tau0, range);
    Eigen::LevenbergMarquardt<Residuals> lm(f);
    lm.setMaxfev(600);
    lm.minimize(theta);
    if (!((theta.array().abs() < 300).all())) return std::numeric_limits<double>::infinity();
    unpack(model, theta, range);
    return cost_at(model, points, tau0);
}

/// The points a fit uses: finite EDF >= min_edf and a positive variance.
inline std::vector<Point> usable_points(const Curve& curve, double min_edf) {
    std::vector<Point> points;
    for (const CurvePoint& p : curve)
        if (std::isfinite(p.edf) && p.edf >= min_edf && p.avar > 0 && std::isfinite(p.avar))
            points.push_back(make_point(p.m, p.tau, p.avar, p.edf, curve.stat));
    return points;
}

/// A start with every amplitude from one linear solve: with the correlation times held, each term's
/// Allan variance is its squared amplitude times a fixed curve, so the squares follow from non-negative
/// least squares on the relative misfit Σ ((â_k − Σ_j c_j u_jk)/â_k)². Terms it sets to zero keep a tiny value.
inline Model linear_start(const Model& start, const std::vector<Point>& points, double tau0) {
    Model unit = start;
    Eigen::MatrixXd A(static_cast<Eigen::Index>(points.size()), static_cast<Eigen::Index>(start.terms.size()));
    for (std::size_t j = 0; j < unit.terms.size(); ++j) {
        *free_parameters(unit.terms[j]).back().value = 1.0;
        const Model one{{unit.terms[j]}};
        for (std::size_t k = 0; k < points.size(); ++k)
            A(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = model_value(one, points[k], tau0) / points[k].avar;
    }
    const Eigen::VectorXd c = non_negative_least_squares(A, Eigen::VectorXd::Ones(A.rows()));
    Model out = start;
    for (std::size_t j = 0; j < out.terms.size(); ++j) {
        double* amplitude = free_parameters(out.terms[j]).back().value;
        const double cj = c(static_cast<Eigen::Index>(j));
        *amplitude = cj > 0 ? std::sqrt(cj) : 1e-3 * std::abs(*amplitude);
    }
    return out;
}

/// The same model with its correlation times spread log-uniformly over the curve's τ range (k bounded
/// parameters at the quantiles (j + ½)/k), amplitudes kept: a start independent of the given times.
inline Model spread_times(const Model& start, const std::vector<Point>& points) {
    Model out = start;
    std::vector<double*> times;
    std::vector<Role> roles;
    for (Term& t : out.terms)
        for (const FreeParameter& p : free_parameters(t))
            if (p.role != Role::amplitude) times.push_back(p.value), roles.push_back(p.role);
    const double lo = std::log(points.front().tau), hi = std::log(points.back().tau);
    for (std::size_t j = 0; j < times.size(); ++j) {
        const double tau = std::exp(lo + (hi - lo) * (static_cast<double>(j) + 0.5) / static_cast<double>(times.size()));
        // GM: the ADEV peak at 1.89·Tc; gm2: at τ_peak·ω₀ (ζ = 1/√2)
        *times[j] = roles[j] == Role::correlation_time ? tau / gauss_markov_peak_tau_over_tc : gm2_peak_tau_times_w0 / tau;
    }
    return out;
}

/// Gauss–Markov terms in ascending correlation time, so that the k-th GM of two fits is the same term
/// (otherwise two GMs may swap places between bootstrap replicas).
inline void order_gauss_markov(Model& model) {
    std::vector<std::size_t> slots;
    std::vector<GaussMarkov> gms;
    for (std::size_t i = 0; i < model.terms.size(); ++i)
        if (const auto* g = std::get_if<GaussMarkov>(&model.terms[i])) {
            slots.push_back(i);
            gms.push_back(*g);
        }
    std::sort(gms.begin(), gms.end(), [](const GaussMarkov& a, const GaussMarkov& b) { return a.tc < b.tc; });
    for (std::size_t k = 0; k < slots.size(); ++k) model.terms[slots[k]] = gms[k];
}

/// The data's scale: the first usable variance. Fits run on points divided by it (and models scaled by
/// 1/√scale), so that the result does not depend on the data's unit. One point, not a mean of logs: the
/// quotient of two variances keeps the data's relative precision at any unit (a mean of logs near ±460 for
/// data in 1e±100 would not), so a series in another unit gives the same normalised points to ~1e-16.
inline double variance_scale(const std::vector<Point>& points) { return points.front().avar; }

/// v rounded to 32 significant bits (a relative step of 2.3e-10). The objective is flat to ~1e-8 in ln p along
/// correlated parameters (tc against rw K), so where LM stops there depends on the data's last bits; the
/// normalised points and starts are rounded so that data in another unit (×k: quotients that differ by a few
/// 1e-16) give the same fit, and amplitudes exactly k times as large. A quotient lands on the other
/// side of a rounding step with a chance of ~1e-6; 2.3e-10 is far below any point's scatter.
inline double to_32_bits(double v) {
    if (!(std::isfinite(v) && v != 0)) return v;
    int e = 0;
    const double f = std::frexp(v, &e);
    return std::ldexp(std::round(std::ldexp(f, 32)), e - 32);
}

inline std::vector<Point> normalised(std::vector<Point> points, double scale) {
    for (Point& p : points) p.avar = to_32_bits(p.avar / scale);
    return points;
}

/// `model` scaled by 1/√scale into the normalised unit, its fitted parameters rounded as the points are.
inline Model normalised(const Model& model, double scale) {
    Model out = scaled(model, 1 / std::sqrt(scale));
    for (Term& t : out.terms)
        for (const FreeParameter& p : free_parameters(t)) *p.value = to_32_bits(*p.value);
    return out;
}

/// The best of the fits from the given start, from starts scaled by 1/3 and 3 (times kept), from the linear
/// (NNLS) start, and from times spread over the curve with linear amplitudes.
inline FitResult fit_points(const Model& start, const std::vector<Point>& points, double tau0, const Identifiable& range,
                            double min_edf) {
    const std::size_t parameters = parameter_count(start);
    if (points.size() <= parameters)
        throw_invalid_argument("fit: " + std::to_string(points.size()) + " usable Allan points (EDF >= " +
                               models::number(min_edf) + ") for " + std::to_string(parameters) + " parameters");
    const double scale = variance_scale(points);
    const std::vector<Point> unit_points = normalised(points, scale);
    const Model unit_start = normalised(start, scale);
    std::vector<Model> starts = {linear_start(unit_start, unit_points, tau0), unit_start};
    for (double k : {1.0 / 3.0, 3.0}) {
        Model m = unit_start;
        for (Term& t : m.terms) *free_parameters(t).back().value *= k;
        starts.push_back(m);
    }
    if (parameters > start.terms.size()) starts.push_back(linear_start(spread_times(unit_start, unit_points), unit_points, tau0));
    FitResult best;
    best.cost = std::numeric_limits<double>::infinity();
    for (Model& model : starts) {
        const double cost = fit_from(model, unit_points, tau0, range);
        if (cost < best.cost) {
            best.cost = cost;
            best.model = model;
        }
    }
    if (!std::isfinite(best.cost))
        throw_invalid_argument("fit: no start of " + to_string(start) + " converged (the model overflows on this curve)");
    // A model that cannot follow the curve within its scatter: estimate the model error ε and refit with it,
    // so that the many precise points at small τ do not decide the fit alone (alternating, a few rounds).
    for (int round = 0; round < 8; ++round) {
        const double epsilon = model_error(best.model, unit_points, tau0);
        if (std::abs(epsilon - best.model_error) <= 0.02 * best.model_error + 1e-6) break;
        const std::vector<Point> weighted = with_model_error(unit_points, epsilon);
        best.model_error = epsilon;
        best.cost = cost_at(best.model, weighted, tau0);
        for (Model model : {best.model, linear_start(best.model, weighted, tau0)}) {
            const double cost = fit_from(model, weighted, tau0, range);
            if (cost < best.cost) best.cost = cost, best.model = model;
        }
    }
    best.model = scaled(best.model, std::sqrt(scale));
    order_gauss_markov(best.model);
    best.points_used = static_cast<int>(points.size());
    return best;
}

/// Throws invalid_argument when every variance of the curve is 0: the series was constant (its unit aside,
/// nothing a model could follow; require_fittable_series() says so with the value).
inline void require_varying_curve(const Curve& curve) {
    if (curve.empty()) return;
    for (const CurvePoint& p : curve)
        if (!(p.avar == 0)) return;
    throw_invalid_argument("fit: the series is constant (every Allan variance is 0): there is no noise to model");
}

/// The range of identifiable correlation times for a curve: τ0 from the options or the curve, the span
/// from the curve's length (at least its largest τ).
inline Identifiable identifiable_range(const Curve& curve, const FitOptions& o) {
    double tau0 = o.tau0 > 0 ? o.tau0 : curve.tau0;
    if (!(tau0 > 0) && !curve.empty()) tau0 = curve[0].tau / static_cast<double>(curve[0].m);
    double span = static_cast<double>(curve.samples) * tau0;
    if (!curve.empty()) span = std::max(span, curve.points.back().tau);
    if (!(tau0 > 0) || !(span > 0)) throw_invalid_argument("fit: the curve has no sample interval or no points");
    return {tau0, span};
}

/// Whether a bounded parameter sits at (within 2 % in log of) an end of its identifiable range.
inline bool at_bound(double value, Role role, const Identifiable& range) {
    const double lo = std::log(range.lo(role)), hi = std::log(range.hi(role)), x = std::log(value);
    return x - lo < 0.02 * (hi - lo) || hi - x < 0.02 * (hi - lo);
}

/// sd of ln p for every parameter, from the Gauss–Newton information matrix at θ; +∞ for a parameter
/// along a direction the curve does not determine (eigenvalue below 1e-10 of the largest).
inline Eigen::VectorXd gauss_newton_log_sd(const Model& model, const std::vector<Point>& points, double tau0, const Identifiable& range) {
    Model shape = model;
    const Eigen::VectorXd theta = pack(shape, range);
    Residuals f(shape, points, tau0, range);
    Eigen::MatrixXd jac(static_cast<Eigen::Index>(points.size()), theta.size());
    f.df(theta, jac);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jac.transpose() * jac);
    const Eigen::VectorXd& lambda = eig.eigenvalues();
    const Eigen::MatrixXd& V = eig.eigenvectors();
    const double largest = lambda.maxCoeff();
    Eigen::VectorXd var = Eigen::VectorXd::Zero(theta.size());
    for (Eigen::Index j = 0; j < theta.size(); ++j) {
        if (lambda(j) > 1e-10 * largest && lambda(j) > 0) {
            var += V.col(j).cwiseAbs2() / lambda(j);
        } else {
            for (Eigen::Index i = 0; i < theta.size(); ++i)
                if (std::abs(V(i, j)) > 1e-3) var(i) = std::numeric_limits<double>::infinity();
        }
    }
    return log_derivative(model, theta, range).cwiseAbs().cwiseProduct(var.cwiseSqrt());
}

/// The cluster sizes of the fitted points: all a bootstrap replica needs to compute.
inline TauGrid fitted_grid(const std::vector<Point>& points) {
    std::vector<std::int64_t> ms;
    ms.reserve(points.size());
    for (const Point& p : points) ms.push_back(p.m);
    return TauGrid::explicit_list(ms);
}

/// One bootstrap replica: `samples` rate samples of `fitted` simulated from `seed`, its statistic at the
/// fitted points' m only and without intervals, fitted from `fitted`; ln|p| of each fitted parameter, in
/// the fit's order. The replica's points keep the data's EDF (so their weights and log bias): the fit's
/// weights are fixed from the data, and a replica repeats that fit on new variances. `cache` is shared by
/// the replicas (one length). Throws invalid_argument when the replica cannot be fitted.
inline Eigen::VectorXd bootstrap_replica(const Model& fitted, Statistic stat, const std::vector<Point>& points, const TauGrid& grid,
                                         std::int64_t samples, double tau0, const Identifiable& range, double min_edf,
                                         std::uint64_t seed, SimulationCache& cache) {
    const Eigen::VectorXd y = simulate(fitted, tau0, samples, seed, cache);
    const Curve c = statistic_curve(stat, y, tau0, grid, DataKind::rate, IntervalOptions::none());
    std::vector<Point> replica;
    replica.reserve(points.size());
    for (const Point& p : points) {
        const auto it = std::lower_bound(c.points.begin(), c.points.end(), p.m, [](const CurvePoint& q, std::int64_t m) { return q.m < m; });
        if (it == c.points.end() || it->m != p.m || !(it->avar > 0 && std::isfinite(it->avar))) continue;
        Point q = p;
        q.avar = it->avar;
        replica.push_back(q);
    }
    Model r = fit_points(fitted, replica, tau0, range, min_edf).model;
    std::vector<double> logs;
    for (Term& t : r.terms)
        for (const FreeParameter& p : free_parameters(t)) logs.push_back(std::log(std::abs(*p.value)));
    return Eigen::Map<Eigen::VectorXd>(logs.data(), static_cast<Eigen::Index>(logs.size()));
}

/// Every bootstrap replica b = 0 … count−1 of bootstrap_replica() from seed + b, on up to threads()
/// threads (parallel.hpp); slot b holds replica b, or nothing when it could not be fitted, whatever the
/// thread count. `progress` (if set) is called under a lock with (replicas done, count), the counts rising.
inline std::vector<std::optional<Eigen::VectorXd>> bootstrap_replicas(const Model& fitted, Statistic stat, const std::vector<Point>& points,
                                                                      std::int64_t samples, double tau0, const Identifiable& range,
                                                                      double min_edf, std::uint64_t seed, int count,
                                                                      const std::function<void(int, int)>& progress) {
    const TauGrid grid = fitted_grid(points);
    SimulationCache cache;  // the flicker's transfer function and FFT plans, made once for all replicas
    std::vector<std::optional<Eigen::VectorXd>> slots(static_cast<std::size_t>(std::max(count, 0)));
    std::mutex progress_mutex;
    int done = 0;
    parallel_for(count, [&](std::int64_t b) {
        try {
            slots[static_cast<std::size_t>(b)] =
                bootstrap_replica(fitted, stat, points, grid, samples, tau0, range, min_edf, seed + static_cast<std::uint64_t>(b), cache);
        } catch (const invalid_argument&) {
            // a replica too short for the structure: counted by the caller
        }
        if (progress) {
            const std::lock_guard<std::mutex> lock(progress_mutex);
            progress(++done, count);
        }
    });
    return slots;
}

}  // namespace detail::fitting

/// The model's expectation of every point of `curve` (its statistic; the exact curves of the sampled series
/// when tau0 [s] > 0, the continuous Allan variance otherwise), in the unit of the curve's avar: what the fit
/// compares the curve with, for plots, tables and judge_fit().
inline std::vector<double> model_curve(const Model& model, const Curve& curve, double tau0) {
    detail::fitting::check_statistic(curve, tau0);
    std::vector<double> a;
    a.reserve(curve.size());
    for (const CurvePoint& p : curve) a.push_back(detail::fitting::model_value(model, detail::fitting::Point{curve.stat, p.m, p.tau, p.avar, 0, 0, 0, 0}, tau0));
    return a;
}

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
inline FitResult fit(const Curve& curve, const Model& start, const FitOptions& options = {}) {
    namespace df = detail::fitting;
    if (start.terms.empty()) detail::throw_invalid_argument("fit: the model has no terms");
    df::check_statistic(curve, options.tau0);
    df::require_varying_curve(curve);
    const std::vector<df::Point> points = df::usable_points(curve, options.min_edf);
    const df::Identifiable range = df::identifiable_range(curve, options);
    FitResult result = df::fit_points(start, points, options.tau0, range, options.min_edf);

    // On the normalised points, as in the fit: ln(amplitude) of data in a unit 1e-140 of theirs would exceed Residuals' |θ| < 300.
    const double scale = df::variance_scale(points);
    Eigen::VectorXd log_sd = df::gauss_newton_log_sd(df::normalised(result.model, scale),
                                                     df::with_model_error(df::normalised(points, scale), result.model_error),
                                                     options.tau0, range);
    result.uncertainty = "gauss-newton (points treated as independent: understated)";
    std::string unknown_why = "not determined by the Allan curve (its information matrix is singular along it)";

    if (options.bootstrap > 0) {
        if (!(options.tau0 > 0) || curve.samples < 2)
            detail::throw_invalid_argument("fit: the bootstrap needs tau0 and the series length of the curve");
        // Replica b keeps seed + b and slot b, and the sd sums the slots in order: the same for any thread count.
        std::vector<Eigen::VectorXd> replicas;
        for (std::optional<Eigen::VectorXd>& r :
             df::bootstrap_replicas(result.model, curve.stat, points, curve.samples, options.tau0, range, options.min_edf, options.seed,
                                    options.bootstrap, options.on_bootstrap_replica))
            if (r) replicas.push_back(std::move(*r));
        result.uncertainty = "bootstrap " + std::to_string(options.bootstrap);
        if (2 * replicas.size() >= static_cast<std::size_t>(options.bootstrap) && replicas.size() >= 2) {
            Eigen::VectorXd mean = Eigen::VectorXd::Zero(log_sd.size()), sq = mean;
            for (const Eigen::VectorXd& r : replicas) mean += r;
            mean /= static_cast<double>(replicas.size());
            for (const Eigen::VectorXd& r : replicas) sq += (r - mean).cwiseAbs2();
            log_sd = (sq / static_cast<double>(replicas.size() - 1)).cwiseSqrt();
            if (replicas.size() < static_cast<std::size_t>(options.bootstrap))
                result.uncertainty += " (" + std::to_string(replicas.size()) + " fitted)";
        } else {
            log_sd.setConstant(std::numeric_limits<double>::infinity());
            unknown_why = "the bootstrap failed: " + std::to_string(options.bootstrap - static_cast<int>(replicas.size())) + " of " +
                          std::to_string(options.bootstrap) + " replicas could not be fitted";
        }
    }

    Eigen::Index i = 0;
    for (std::size_t term_index = 0; term_index < result.model.terms.size(); ++term_index) {
        Term& t = result.model.terms[term_index];
        const std::size_t first = result.parameters.size();
        for (const df::FreeParameter& p : df::free_parameters(t)) {
            FittedParameter fp{term_name(t), p.name, *p.value, std::abs(*p.value) * log_sd(i), p.role, true, ""};  // delta method on ln p
            if (p.role != df::Role::amplitude && df::at_bound(*p.value, p.role, range)) {
                fp.sd = std::numeric_limits<double>::infinity();
                fp.note = std::string("at the end of the identifiable range ") + detail::models::number(range.lo(p.role)) + " ... " +
                          detail::models::number(range.hi(p.role)) + (p.role == df::Role::correlation_time ? " s" : " rad/s") +
                          " (tau0/2 ... 2 x span): the term acts as " +
                          ((p.role == df::Role::correlation_time) == (*p.value > std::sqrt(range.lo(p.role) * range.hi(p.role)))
                               ? "a random walk (or ramp)" : "white noise");
            } else if (!std::isfinite(fp.sd)) {
                fp.sd = std::numeric_limits<double>::infinity();
                fp.note = unknown_why;
            } else if (fp.sd > std::abs(fp.value)) {
                fp.note = "sd exceeds the value";
            }
            fp.identifiable = fp.note.empty();
            fp.term_index = term_index;
            result.parameters.push_back(fp);
            ++i;
        }
        // Reported in the SPEC's positional order (the fit keeps the amplitude last).
        const std::vector<ParameterRef> spec = parameters(t);
        auto position = [&](const FittedParameter& q) {
            std::size_t k = 0;
            while (k < spec.size() && q.name != spec[k].name) ++k;
            return k;
        };
        std::stable_sort(result.parameters.begin() + static_cast<std::ptrdiff_t>(first), result.parameters.end(),
                         [&](const FittedParameter& a, const FittedParameter& b) { return position(a) < position(b); });
    }
    result.verdict = judge_fit(curve, model_curve(result.model, curve, options.tau0), result.parameters.size(), options.min_edf);
    return result;
}

namespace detail::fitting {

inline double criterion(double cost, std::size_t parameters, std::size_t points) {
    return cost + std::log(static_cast<double>(points)) * static_cast<double>(parameters);
}

/// A starting guess for a term added to `current`, read from where the curve most exceeds the current fit.
inline Term starting_term(const std::string& type, const Model& current, const std::vector<Point>& points, double tau0) {
    const Point& first = points.front();
    const Point& last = points.back();
    if (type == "white") return WhiteNoise::from_density(std::sqrt(first.avar * first.tau));
    if (type == "quant") return Quantization::from_coefficient(std::sqrt(first.avar / 3) * first.tau);
    if (type == "rw") return RandomWalk::from_density(std::sqrt(3 * last.avar / last.tau));
    if (type == "ramp") return RateRamp::from_slope(std::sqrt(2 * last.avar) / last.tau);
    std::size_t at = 0;  // flicker and gm: the point the current model explains least
    double worst = -1;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const double explained = current.terms.empty() ? 0 : model_value(current, points[k], tau0);
        const double excess = (points[k].avar - explained) / points[k].avar;
        if (excess > worst) worst = excess, at = k;
    }
    const double level = std::sqrt(points[at].avar * std::max(worst, 0.1));  // relative: no floor in the data's unit
    if (type == "flicker") return FlickerNoise::from_coefficient(level / flicker_dev_over_B);  // read_off.hpp's constants
    if (type == "gm2") return read_gm2_from_peak(points[at].tau, level);
    return GaussMarkov::from_sigma(points[at].tau / gauss_markov_peak_tau_over_tc, level / gauss_markov_peak_dev_over_sigma);
}

/// Whether the curve's Allan deviation is clearly steeper than `limit` somewhere: some pair of points two
/// octaves or more apart whose slope passes `limit` by more than 0.1 (read_off.hpp's slope tolerance) and by
/// more than 3 sd (the sd from the points' log-variance sd; 3, not 2, because some 40 pairs are tried).
/// `rising`: slope > limit; otherwise slope < limit.
inline bool steeper_than(const std::vector<Point>& points, double limit, bool rising) {
    for (std::size_t k = 0; k < points.size(); ++k)
        for (std::size_t j = k + 1; j < points.size(); ++j) {
            const double span = std::log(points[j].tau / points[k].tau);
            if (span < std::log(4.0)) continue;
            const double slope = (std::log(points[j].avar) - std::log(points[k].avar)) / (2 * span);
            const double sd = std::hypot(points[j].log_sd, points[k].log_sd) / (2 * span);
            const double margin = std::max(0.1, 3 * sd);
            if (rising ? slope - margin > limit : slope + margin < limit) return true;
            break;  // the nearest point two octaves on is the one that says it
        }
    return false;
}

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
inline bool resolve_degenerate(Model& model, const Identifiable& range, std::vector<std::string>& notes) {
    bool changed = false;
    Model out;
    auto has = [&](const char* name) {
        for (const Term& t : out.terms) if (term_name(t) == name) return true;
        for (const Term& t : model.terms) if (term_name(t) == name) return true;
        return false;
    };
    for (const Term& t : model.terms) {
        const auto* g = std::get_if<GaussMarkov>(&t);
        const auto* g2 = std::get_if<SecondOrderGaussMarkov>(&t);
        const double time = g ? g->tc : g2 ? gm2_peak_tau(*g2) : 0;  // gm2: where its deviation peaks
        const bool fast = (g || g2) && time < 2 * range.tau0, slow = (g || g2) && time > range.span;
        if (!fast && !slow) {
            out.terms.push_back(t);
            continue;
        }
        changed = true;
        const char* becomes = fast ? "white" : g ? "rw" : "ramp";
        const bool present = has(becomes);
        notes.push_back(to_string(t) + (fast ? (g ? ": tc below 2 tau0" : ": peak below 2 tau0") : (g ? ": tc beyond the span" : ": peak beyond the span")) +
                        ", " + (present ? std::string("dropped (the model has ") + becomes + " already)" : std::string("replaced by ") + becomes));
        if (present) continue;
        if (g && fast) out.terms.push_back(WhiteNoise::from_density(g->sigma * std::sqrt(2 * g->tc)));  // GM → white: PSD 4σ²Tc = 2N²
        else if (g) out.terms.push_back(RandomWalk::from_density(g->sigma * std::sqrt(2 / g->tc)));   // GM → rw: K = q = σ√(2/Tc)
        else if (fast) out.terms.push_back(WhiteNoise::from_density(2 * g2->sigma * std::sqrt(g2->zeta / g2->w0)));  // G(0) = 8ζσ²/ω₀ = 2N²
        else out.terms.push_back(RateRamp::from_slope(g2->w0 * g2->sigma));  // τ ≪ 1/ω₀: AVAR → Var(x')τ²/2, Var(x') = ω₀²σ²
    }
    if (changed) model = out;
    return changed;
}

/// The fit of a candidate structure, with degenerate terms resolved and refitted until none is left.
inline FitResult fit_structure(Model candidate, const std::vector<Point>& points, double tau0, const Identifiable& range, double min_edf,
                               std::vector<std::string>& notes) {
    FitResult r = fit_points(candidate, points, tau0, range, min_edf);
    for (int round = 0; round < 4 && resolve_degenerate(r.model, range, notes); ++round) {
        if (r.model.terms.empty() || points.size() <= parameter_count(r.model)) break;
        r = fit_points(r.model, points, tau0, range, min_edf);
    }
    return r;
}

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
/// the penalty is deliberately strong), until no addition lowers it; a term that ends at the edge of its
/// identifiable range is replaced by the term it degenerates to (white below 2τ0; beyond the span a random
/// walk for a GM, a ramp for a gm2 — judged at a gm2's peak τ) and the structure refitted; then a backward pass drops any term whose removal does not raise the
/// criterion, and an exchange pass replaces any term by another candidate where that lowers the criterion.
/// The result is fitted as fit() does.
inline FitResult fit_auto(const Curve& curve, const FitOptions& options = {}) {
    namespace df = detail::fitting;
    const int max_gm = options.max_gm;
    df::check_statistic(curve, options.tau0);
    df::require_varying_curve(curve);
    const std::vector<df::Point> points = df::usable_points(curve, options.min_edf);
    if (points.size() < 4) detail::throw_invalid_argument("fit: too few usable Allan points for an automatic fit");
    const df::Identifiable range = df::identifiable_range(curve, options);
    const char* types[] = {"white", "flicker", "rw", "quant", "ramp", "gm", "gm2"};
    Model current;
    double current_criterion = std::numeric_limits<double>::infinity();
    std::vector<std::string> selection, notes;
    const df::CandidateGate gate(points, options.quantum > 0);
    auto criterion_of = [&](const FitResult& r) {  // ε, when the model needed one, counts as a parameter
        return df::criterion(r.cost, df::parameter_count(r.model) + (r.model_error > 0), points.size());
    };
    // Whether a term of `name` may join `model`: one of each type but gm (up to max_gm), gated by the curve.
    auto may_add = [&](const Model& model, const std::string& name) {
        int same = 0;
        for (const Term& t : model.terms) same += term_name(t) == name;
        return gate.allows(name) && same < (name == "gm" ? max_gm : 1);
    };
    for (;;) {
        Model best_model;
        double best_criterion = std::numeric_limits<double>::infinity();
        std::vector<std::string> best_notes;
        // The candidates are fitted on up to threads() threads, each into its own slot, and judged in the
        // order of `types` (a failure too): the choice is the same for any thread count.
        struct Tried {
            bool fitted = false;
            FitResult result;
            std::vector<std::string> notes;
            std::exception_ptr failure;
        };
        std::vector<Tried> tried(std::size(types));
        detail::parallel_for(static_cast<std::int64_t>(tried.size()), [&](std::int64_t j) {
            Tried& t = tried[static_cast<std::size_t>(j)];
            try {
                const std::string name = types[static_cast<std::size_t>(j)];
                if (!may_add(current, name)) return;
                Model candidate = current;
                candidate.terms.push_back(df::starting_term(name, current, points, options.tau0));
                if (points.size() <= df::parameter_count(candidate)) return;
                t.fitted = true;
                t.result = df::fit_structure(candidate, points, options.tau0, range, options.min_edf, t.notes);
            } catch (...) {
                t.fitted = true;
                t.failure = std::current_exception();
            }
        });
        for (Tried& t : tried) {
            if (!t.fitted) continue;
            if (t.failure) std::rethrow_exception(t.failure);
            const double c = criterion_of(t.result);
            selection.push_back(to_string(t.result.model) + "  criterion " + std::to_string(c));
            if (c < best_criterion) best_criterion = c, best_model = t.result.model, best_notes = t.notes;
        }
        if (!(best_criterion < current_criterion)) break;
        current = best_model;
        current_criterion = best_criterion;
        notes.insert(notes.end(), best_notes.begin(), best_notes.end());
    }
    // Backward pass: a term taken early, while the model was poor, may be dead weight once the others are in.
    // The structures of a pass are fitted a wave at a time (parallel.hpp) and judged in order; the first
    // accepted ends the pass as in a serial loop, so the choice is the same for any thread count.
    for (bool removed = true; removed && current.terms.size() > 1;) {
        removed = false;
        df::first_accepted(
            current.terms.size(),
            [&](std::size_t i, df::TriedStructure& t) {
                Model candidate = current;
                candidate.terms.erase(candidate.terms.begin() + static_cast<std::ptrdiff_t>(i));
                t.fitted = true;
                t.result = df::fit_structure(candidate, points, options.tau0, range, options.min_edf, t.notes);
                // A negligible term leaves the others where they are: the refit can wander to a worse optimum.
                const double kept_error = df::model_error(candidate, points, options.tau0);
                if (const double kept = df::cost_at(candidate, df::with_model_error(points, kept_error), options.tau0); kept < t.result.cost)
                    t.result.cost = kept, t.result.model = candidate, t.result.model_error = kept_error;
                t.criterion = criterion_of(t.result);
            },
            [&](std::size_t i, df::TriedStructure& t) {
                selection.push_back(to_string(t.result.model) + "  criterion " + std::to_string(t.criterion) + " (without a term)");
                if (!(t.criterion <= current_criterion)) return false;
                notes.push_back(to_string(current.terms[i]) + ": dropped (its removal does not raise the criterion)");
                current = t.result.model;
                current_criterion = t.criterion;
                removed = true;
                return true;
            });
    }
    // Exchange pass: forward selection is greedy, and a term taken early (a flicker floor where a GM and a
    // random walk belong) can block a better structure of the same size. Each term is tried replaced by each
    // other candidate; a lower criterion is kept, and the pass repeats (a few rounds at most).
    const std::size_t type_count = std::size(types);
    for (int round = 0; round < 3; ++round) {
        bool exchanged = false;
        df::first_accepted(
            current.terms.size() * type_count,
            [&](std::size_t k, df::TriedStructure& t) {  // term k / type_count exchanged for types[k % type_count]
                const std::size_t i = k / type_count;
                const char* type = types[k % type_count];
                Model candidate = current;
                candidate.terms.erase(candidate.terms.begin() + static_cast<std::ptrdiff_t>(i));
                if (type == term_name(current.terms[i]) || !may_add(candidate, type)) return;
                t.fitted = true;  // from here a failure is judged in its place, as the serial loop would throw it
                candidate.terms.push_back(df::starting_term(type, candidate, points, options.tau0));
                if (points.size() <= df::parameter_count(candidate)) {
                    t.fitted = false;
                    return;
                }
                t.result = df::fit_structure(candidate, points, options.tau0, range, options.min_edf, t.notes);
                t.criterion = criterion_of(t.result);
            },
            [&](std::size_t k, df::TriedStructure& t) {
                const std::size_t i = k / type_count;
                selection.push_back(to_string(t.result.model) + "  criterion " + std::to_string(t.criterion) + " (a term exchanged)");
                if (!(t.criterion < current_criterion)) return false;
                notes.push_back(to_string(current.terms[i]) + ": exchanged for " + types[k % type_count] + " (a lower criterion)");
                notes.insert(notes.end(), t.notes.begin(), t.notes.end());
                current = t.result.model;
                current_criterion = t.criterion;
                exchanged = true;
                return true;
            });
        if (!exchanged) break;
    }
    FitResult result = fit(curve, current, options);
    result.criterion = current_criterion;
    result.selection = std::move(selection);
    result.notes = std::move(notes);
    return result;
}

/// The earlier form, with the GM limit beside the options.
[[deprecated("set FitOptions::max_gm")]] inline FitResult fit_auto(const Curve& curve, const FitOptions& options, int max_gm) {
    FitOptions with_limit = options;
    with_limit.max_gm = max_gm;
    return fit_auto(curve, with_limit);
}

}  // namespace allan
