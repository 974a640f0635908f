#pragma once
/// @file
/// Fitting a noise model to an Allan curve (Niu et al. 2013, Tables 3–10), as GMWM does it (Guerrier et
/// al. 2013): weighted least squares on the Allan variances,
///     min_θ Σ_k (â_k − a_k(θ))² / V_k,   V_k = 2·a_k(θ)²/EDF_k,
/// with V_k from the model values of the previous iteration (iterated to convergence), a_k the exact
/// sampled-series curves (models.hpp) where a term has one and τ0 is known, positive parameters on a log
/// scale, Eigen's Levenberg–Marquardt from several starts (the given one, scaled ones, and amplitudes
/// from non-negative least squares with the correlation times held). Points with EDF < 3 (the last few τ, whose
/// Allan estimate is barely better than a guess) are left out.
///
/// Uncertainties: by default the Gauss–Newton covariance of the weighted fit, which treats the Allan
/// points as independent and so understates the scatter (neighbouring overlapping estimates are strongly
/// correlated); with `bootstrap` > 0, a parametric bootstrap: that many series simulated from the fitted
/// model, each analysed and fitted the same way, the sd of their estimates (honest by construction).
/// FitResult::uncertainty says which.

#include <allan/curve.hpp>
#include <allan/detail/non_negative_least_squares.hpp>
#include <allan/deviation.hpp>
#include <allan/error.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/simulate.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace allan {

struct FitOptions {
    double tau0 = 0;          ///< sample interval [s] of the series; > 0 selects the exact discrete curves
    int bootstrap = 0;        ///< parametric bootstrap replicas for the sd (0: Gauss–Newton, understated)
    std::uint64_t seed = 1;   ///< seed of the bootstrap series
    double min_edf = 3;       ///< points with fewer equivalent degrees of freedom are left out
    int max_reweightings = 20;
    /// Called after each bootstrap replica with (replicas done, replicas in all), e.g. to show progress.
    std::function<void(int, int)> on_bootstrap_replica;
};

/// One fitted parameter.
struct FittedParameter {
    std::string term;   ///< SPEC name of its term: "white", "gm", …
    std::string name;   ///< SPEC name of the parameter: "N", "tc", "sigma", …
    double value = 0;   ///< in the units of models.hpp
    double sd = 0;      ///< standard deviation, same unit
};

struct FitResult {
    Model model;                             ///< the fitted model
    std::vector<FittedParameter> parameters; ///< in the order of the model's terms
    double cost = 0;                         ///< Σ (â − a)²/V at the optimum (≈ points − parameters for a good fit)
    int points_used = 0;
    std::string uncertainty;                 ///< "gauss-newton (points treated as independent: understated)" or "bootstrap K"
    double criterion = 0;                    ///< auto: cost + ln(points)·parameters of the chosen structure
    std::vector<std::string> selection;      ///< auto: each structure tried and its criterion, in order
};

namespace detail::fitting {

/// The fitted parameters of one term, as pointers into the term (all positive: fitted on a log scale).
inline std::vector<std::pair<const char*, double*>> free_parameters(Term& term) {
    return std::visit(
        [](auto& t) -> std::vector<std::pair<const char*, double*>> {
            using T = std::decay_t<decltype(t)>;
            if constexpr (std::is_same_v<T, WhiteNoise>) return {{"N", &t.N}};
            else if constexpr (std::is_same_v<T, FlickerNoise>) return {{"B", &t.B}};
            else if constexpr (std::is_same_v<T, RandomWalk>) return {{"K", &t.K}};
            else if constexpr (std::is_same_v<T, Quantization>) return {{"Q", &t.Q}};
            else if constexpr (std::is_same_v<T, RateRamp>) return {{"R", &t.R}};
            else if constexpr (std::is_same_v<T, GaussMarkov>) return {{"tc", &t.tc}, {"sigma", &t.sigma}};
            else {
                throw_invalid_argument("fit: sine terms are not fitted (their curve has zeros a fit cannot follow)");
                return {};
            }
        },
        term);
}

inline Eigen::VectorXd pack(Model& model) {
    std::vector<double> logs;
    for (Term& t : model.terms)
        for (auto& [name, value] : free_parameters(t)) {
            if (!(std::abs(*value) > 0) || !std::isfinite(*value))
                throw_invalid_argument(std::string("fit: the starting value of ") + term_name(t) + " " + name +
                                       " must be finite and non-zero");
            logs.push_back(std::log(std::abs(*value)));
        }
    return Eigen::Map<Eigen::VectorXd>(logs.data(), static_cast<Eigen::Index>(logs.size()));
}

inline void unpack(Model& model, const Eigen::VectorXd& theta) {
    Eigen::Index i = 0;
    for (Term& t : model.terms)
        for (auto& entry : free_parameters(t)) *entry.second = std::exp(theta(i++));
}

/// The model's Allan variance at a point: when τ0 is known, each term's exact sampled curve (models.hpp's
/// avar_discrete; flicker: that of the Kasdin–Walter process simulate() makes); the continuous curves otherwise.
inline double model_avar(const Model& model, std::int64_t m, double tau, double tau0) {
    return tau0 > 0 ? avar_discrete(model, m, tau0) : avar(model, tau);
}

struct Point {
    std::int64_t m;
    double tau, avar, edf;
};

/// Residuals (â_k − a_k(θ))/√V_k with V_k fixed from the previous iteration.
struct Residuals : Eigen::DenseFunctor<double> {
    Residuals(const Model& shape, const std::vector<Point>& points, const Eigen::VectorXd& variance, double tau0)
        : Eigen::DenseFunctor<double>(static_cast<int>(count(shape)), static_cast<int>(points.size())),
          shape_(shape), points_(points), variance_(variance), tau0_(tau0) {}

    static std::size_t count(const Model& shape) {
        Model copy = shape;
        return static_cast<std::size_t>(pack(copy).size());
    }

    int operator()(const InputType& theta, ValueType& r) const {
        // A step to absurd parameters (overflowing the model) is answered with huge residuals: LM backs off.
        if (!((theta.array().abs() < 300).all())) {
            r.setConstant(1e100);
            return 0;
        }
        Model model = shape_;
        unpack(model, theta);
        for (std::size_t k = 0; k < points_.size(); ++k) {
            const auto i = static_cast<Eigen::Index>(k);
            r(i) = (points_[k].avar - model_avar(model, points_[k].m, points_[k].tau, tau0_)) / std::sqrt(variance_(i));
            if (!std::isfinite(r(i))) r(i) = 1e100;
        }
        return 0;
    }

    int df(const InputType& theta, JacobianType& jac) const {  // central differences in log-parameters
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
    const Eigen::VectorXd& variance_;
    double tau0_;
};

/// Iteratively reweighted LM from one start; returns the cost Σ r².
inline double fit_from(Model& model, const std::vector<Point>& points, double tau0, int reweightings) {
    Eigen::VectorXd theta = pack(model);
    Eigen::VectorXd variance(static_cast<Eigen::Index>(points.size()));
    double cost = std::numeric_limits<double>::infinity();
    for (int it = 0; it < reweightings; ++it) {
        if (!((theta.array().abs() < 300).all())) return std::numeric_limits<double>::infinity();
        unpack(model, theta);
        for (std::size_t k = 0; k < points.size(); ++k) {
            const double a = model_avar(model, points[k].m, points[k].tau, tau0);
            variance(static_cast<Eigen::Index>(k)) = 2 * a * a / points[k].edf;
        }
        Residuals f(model, points, variance, tau0);
        Eigen::LevenbergMarquardt<Residuals> lm(f);
        lm.setMaxfev(400);
        const Eigen::VectorXd before = theta;
        lm.minimize(theta);
        Eigen::VectorXd r(static_cast<Eigen::Index>(points.size()));
        f(theta, r);
        cost = r.squaredNorm();
        if ((theta - before).cwiseAbs().maxCoeff() < 1e-7) break;
    }
    unpack(model, theta);
    return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

/// The cost Σ (â − a)²/V with V = 2a²/EDF at the model's own values, without fitting.
inline double cost_at(const Model& model, const std::vector<Point>& points, double tau0) {
    double cost = 0;
    for (const Point& p : points) {
        const double a = model_avar(model, p.m, p.tau, tau0), r = (p.avar - a) / a;
        cost += r * r * p.edf / 2;
    }
    return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

inline std::vector<Point> usable_points(const Curve& curve, double min_edf) {
    std::vector<Point> points;
    for (const CurvePoint& p : curve)
        if (std::isfinite(p.edf) && p.edf >= min_edf && p.avar > 0) points.push_back({p.m, p.tau, p.avar, p.edf});
    return points;
}

/// A start with every amplitude from one linear solve: with the correlation times held, each term's
/// Allan variance is its squared amplitude times a fixed curve, so the squares follow from non-negative
/// least squares on the relative misfit Σ ((â_k − Σ_j c_j u_jk)/â_k)². Terms it sets to zero keep a tiny value.
inline Model linear_start(const Model& start, const std::vector<Point>& points, double tau0) {
    Model unit = start;
    Eigen::MatrixXd A(static_cast<Eigen::Index>(points.size()), static_cast<Eigen::Index>(start.terms.size()));
    for (std::size_t j = 0; j < unit.terms.size(); ++j) {
        auto params = free_parameters(unit.terms[j]);
        double* amplitude = params.back().second;  // N, B, K, Q, R or σ: the last parameter of every term
        *amplitude = 1.0;
        const Model one{{unit.terms[j]}};
        for (std::size_t k = 0; k < points.size(); ++k)
            A(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = model_avar(one, points[k].m, points[k].tau, tau0) / points[k].avar;
    }
    const Eigen::VectorXd c = non_negative_least_squares(A, Eigen::VectorXd::Ones(A.rows()));
    Model out = start;
    for (std::size_t j = 0; j < out.terms.size(); ++j) {
        auto params = free_parameters(out.terms[j]);
        const double original = std::abs(*params.back().second);
        const double cj = c(static_cast<Eigen::Index>(j));
        *params.back().second = cj > 0 ? std::sqrt(cj) : 1e-3 * original;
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

/// The fit from the given start, from starts scaled by 1/3 and 3 (GM correlation times kept) and from
/// the linear (NNLS) start; the best.
inline FitResult fit_points(const Model& start, const std::vector<Point>& points, const FitOptions& o) {
    const std::size_t parameters = Residuals::count(start);
    if (points.size() <= parameters)
        throw_invalid_argument("fit: " + std::to_string(points.size()) + " usable Allan points (EDF >= " +
                               std::to_string(o.min_edf) + ") for " + std::to_string(parameters) + " parameters");
    FitResult best;
    best.cost = std::numeric_limits<double>::infinity();
    const Model linear = linear_start(start, points, o.tau0);
    for (double scale : {0.0, 1.0, 1.0 / 3.0, 3.0}) {  // 0: the linear start; others: the given one scaled
        Model model = scale == 0.0 ? linear : start;
        if (scale != 0.0)
            for (Term& t : model.terms)
                for (auto& [name, value] : free_parameters(t))
                    if (std::string(name) != "tc") *value *= scale;
        const double cost = fit_from(model, points, o.tau0, o.max_reweightings);
        if (cost < best.cost) {
            best.cost = cost;
            best.model = model;
        }
    }
    order_gauss_markov(best.model);
    best.points_used = static_cast<int>(points.size());
    return best;
}

}  // namespace detail::fitting

/// Fits the structure of `start` (its values are the starting guesses) to an Allan curve with intervals
/// (its points' EDF give the weights). GM terms come back in ascending Tc; a ramp's sign is not
/// determined by an Allan curve (R²τ²/2) and comes back positive. `curve.stat` and the curve's m values are what the bootstrap
/// repeats. Throws invalid_argument for a sine term, a zero starting value, or too few usable points.
inline FitResult fit(const Curve& curve, const Model& start, const FitOptions& options = {}) {
    namespace df = detail::fitting;
    if (start.terms.empty()) detail::throw_invalid_argument("fit: the model has no terms");
    const std::vector<df::Point> points = df::usable_points(curve, options.min_edf);
    FitResult result = df::fit_points(start, points, options);

    // Gauss–Newton covariance of the log-parameters, from the weighted Jacobian at the optimum.
    Model shape = result.model;
    const Eigen::VectorXd theta = df::pack(shape);
    Eigen::VectorXd variance(static_cast<Eigen::Index>(points.size()));
    for (std::size_t k = 0; k < points.size(); ++k) {
        const double a = df::model_avar(result.model, points[k].m, points[k].tau, options.tau0);
        variance(static_cast<Eigen::Index>(k)) = 2 * a * a / points[k].edf;
    }
    df::Residuals f(shape, points, variance, options.tau0);
    Eigen::MatrixXd jac(static_cast<Eigen::Index>(points.size()), theta.size());
    f.df(theta, jac);
    Eigen::VectorXd log_sd = (jac.transpose() * jac).ldlt().solve(Eigen::MatrixXd::Identity(theta.size(), theta.size())).diagonal().cwiseSqrt();
    result.uncertainty = "gauss-newton (points treated as independent: understated)";

    if (options.bootstrap > 0) {
        if (!(options.tau0 > 0) || curve.samples < 2)
            detail::throw_invalid_argument("fit: the bootstrap needs tau0 and the series length of the curve");
        std::vector<std::int64_t> ms;
        for (const CurvePoint& p : curve) ms.push_back(p.m);
        Eigen::MatrixXd replicas(options.bootstrap, theta.size());
        for (int b = 0; b < options.bootstrap; ++b) {
            const Eigen::VectorXd y = simulate(result.model, options.tau0, curve.samples, options.seed + static_cast<std::uint64_t>(b));
            const Curve c = statistic_curve(curve.stat, y, options.tau0, TauGrid::explicit_list(ms));
            FitOptions inner = options;
            inner.bootstrap = 0;
            FitResult r = df::fit_points(result.model, df::usable_points(c, options.min_edf), inner);
            replicas.row(b) = df::pack(r.model).transpose();
            if (options.on_bootstrap_replica) options.on_bootstrap_replica(b + 1, options.bootstrap);
        }
        const Eigen::RowVectorXd mean = replicas.colwise().mean();
        log_sd = ((replicas.rowwise() - mean).colwise().squaredNorm() / std::max(1, options.bootstrap - 1)).cwiseSqrt().transpose();
        result.uncertainty = "bootstrap " + std::to_string(options.bootstrap);
    }

    Eigen::Index i = 0;
    for (Term& t : result.model.terms)
        for (auto& [name, value] : df::free_parameters(t)) {
            // sd of p = e^θ from the sd of θ (delta method; the bootstrap sd of θ is already honest).
            result.parameters.push_back({term_name(t), name, *value, *value * log_sd(i)});
            ++i;
        }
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
        const double explained = current.terms.empty() ? 0 : model_avar(current, points[k].m, points[k].tau, tau0);
        const double excess = (points[k].avar - explained) / points[k].avar;
        if (excess > worst) worst = excess, at = k;
    }
    const double level = std::sqrt(std::max(points[at].avar * std::max(worst, 0.1), 1e-300));
    if (type == "flicker") return FlickerNoise::from_coefficient(level / 0.6643);
    return GaussMarkov::from_sigma(points[at].tau / 1.8926, level / 0.6174);
}

}  // namespace detail::fitting

/// Chooses the structure as well (`allan fit --model auto`): forward selection from the best single term,
/// adding at each step the term (white, flicker, rw, quant, ramp, or one more GM, at most `max_gm`) that
/// lowers the criterion cost + ln(points)·parameters (BIC-like; the cost is a χ² of correlated points, so
/// the penalty is deliberately strong), until no addition lowers it; then a backward pass drops any term
/// whose removal lowers the criterion. The result is fitted as fit() does.
inline FitResult fit_auto(const Curve& curve, const FitOptions& options = {}, int max_gm = 3) {
    namespace df = detail::fitting;
    const std::vector<df::Point> points = df::usable_points(curve, options.min_edf);
    if (points.size() < 4) detail::throw_invalid_argument("fit: too few usable Allan points for an automatic fit");
    const char* types[] = {"white", "flicker", "rw", "quant", "ramp", "gm"};
    Model current;
    double current_criterion = std::numeric_limits<double>::infinity();
    std::vector<std::string> selection;
    for (;;) {
        Model best_model;
        double best_criterion = std::numeric_limits<double>::infinity();
        int gms = 0;
        for (const Term& t : current.terms) gms += std::holds_alternative<GaussMarkov>(t);
        for (const char* type : types) {
            const std::string name = type;
            const bool present = std::any_of(current.terms.begin(), current.terms.end(), [&](const Term& t) { return term_name(t) == name; });
            if ((name != "gm" && present) || (name == "gm" && gms >= max_gm)) continue;
            Model candidate = current;
            candidate.terms.push_back(df::starting_term(name, current, points, options.tau0));
            const std::size_t parameters = df::Residuals::count(candidate);
            if (points.size() <= parameters) continue;
            FitResult r = df::fit_points(candidate, points, options);
            const double c = df::criterion(r.cost, parameters, points.size());
            selection.push_back(to_string(r.model) + "  criterion " + std::to_string(c));
            if (c < best_criterion) best_criterion = c, best_model = r.model;
        }
        if (!(best_criterion < current_criterion)) break;
        current = best_model;
        current_criterion = best_criterion;
    }
    // Backward pass: a term taken early, while the model was poor, may be dead weight once the others are in.
    for (bool removed = true; removed && current.terms.size() > 1;) {
        removed = false;
        for (std::size_t i = 0; i < current.terms.size(); ++i) {
            Model candidate = current;
            candidate.terms.erase(candidate.terms.begin() + static_cast<std::ptrdiff_t>(i));
            FitResult r = df::fit_points(candidate, points, options);
            // A negligible term leaves the others where they are: the refit can wander to a worse optimum.
            if (const double kept = df::cost_at(candidate, points, options.tau0); kept < r.cost) r.cost = kept, r.model = candidate;
            const double c = df::criterion(r.cost, df::Residuals::count(candidate), points.size());
            selection.push_back(to_string(r.model) + "  criterion " + std::to_string(c) + " (without a term)");
            if (c < current_criterion) {
                current = r.model;
                current_criterion = c;
                removed = true;
                break;
            }
        }
    }
    FitResult result = fit(curve, current, options);
    result.criterion = current_criterion;
    result.selection = std::move(selection);
    return result;
}

}  // namespace allan
