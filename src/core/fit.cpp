// Definitions of <allan/fit.hpp>.

#include <allan/fit.hpp>

#include <allan/detail/non_negative_least_squares.hpp>

#include <unsupported/Eigen/LevenbergMarquardt>

#include <Eigen/Eigenvalues>
#include <iterator>
#include <mutex>
#include <variant>

namespace allan {

namespace detail::fitting {

std::vector<FreeParameter> free_parameters(Term& term) {
    if (std::holds_alternative<Sinusoid>(term))
        throw_invalid_argument("fit: sine terms are not fitted (their curve has zeros a fit cannot follow)");
    std::vector<FreeParameter> out;
    for (const ParameterRef& p : parameters(term))
        if (p.fitted) out.push_back({p.name, p.value, p.role});
    std::stable_partition(out.begin(), out.end(), [](const FreeParameter& p) { return p.role != Role::amplitude; });
    return out;
}

double logistic(double u) { return 1 / (1 + std::exp(-u)); }

double gm2_peak_tau_times_w0_for(double zeta) {
    auto dev = [zeta](double x) { return std::sqrt(avar(SecondOrderGaussMarkov::from_sigma(1.0, 1.0, zeta), std::exp(x))); };
    double a = std::log(0.05), b = std::log(50.0);
    const double g = 0.6180339887498949;
    for (int it = 0; it < 80; ++it) {
        const double c = b - g * (b - a), d = a + g * (b - a);
        (dev(c) > dev(d) ? b : a) = (dev(c) > dev(d) ? d : c);
    }
    return std::exp(0.5 * (a + b));
}

double gm2_peak_tau(const SecondOrderGaussMarkov& t) {
    if (t.zeta == SecondOrderGaussMarkov::default_zeta) return gm2_peak_tau_times_w0 / t.w0;
    thread_local double zeta = -1, peak = 0;
    if (t.zeta != zeta) zeta = t.zeta, peak = gm2_peak_tau_times_w0_for(t.zeta);
    return peak / t.w0;
}

Eigen::VectorXd pack(Model& model, const Identifiable& range) {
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

void unpack(Model& model, const Eigen::VectorXd& theta, const Identifiable& range) {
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

Eigen::VectorXd log_derivative(Model model, const Eigen::VectorXd& theta, const Identifiable& range) {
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

void check_statistic(const Curve& curve, double tau0) {
    if (curve.stat == Statistic::adev || curve.stat == Statistic::oadev) return;
    if (!has_expected_statistic(curve.stat))
        throw_invalid_argument(std::string("fit: no model curve for ") + to_string(curve.stat) +
                               " (its expectation depends on the reflected record); fit oadev, adev, mdev, tdev, hdev or ohdev");
    if (!(tau0 > 0))
        throw_invalid_argument(std::string("fit: ") + to_string(curve.stat) +
                               " is fitted with the exact curves of the sampled series: give tau0 (rate data), or fit oadev");
}

std::size_t parameter_count(const Model& shape) {
    std::size_t n = 0;
    Model copy = shape;
    for (Term& t : copy.terms) n += free_parameters(t).size();
    return n;
}

double model_avar(const Model& model, std::int64_t m, double tau, double tau0) {
    return tau0 > 0 ? avar_discrete(model, m, tau0) : avar(model, tau);
}

Point make_point(std::int64_t m, double tau, double avar, double edf, Statistic stat) {
    const LogChiSquareMoments b = log_chi_square_moments(edf);  // fit_check.hpp: the same residual as the verdict's
    return {stat, m, tau, avar, edf, b.mean, b.sd, b.sd};
}

double model_value(const Model& model, const Point& p, double tau0) {
    if (p.stat == Statistic::adev || p.stat == Statistic::oadev) return model_avar(model, p.m, p.tau, tau0);
    return expected_statistic(model, p.stat, p.m, tau0);
}

double residual(const Point& p, double a) {
    const double r = (std::log(p.avar) - std::log(a) - p.log_bias) / p.log_sd;
    return std::isfinite(r) ? r : 1e100;
}

double cost_at(const Model& model, const std::vector<Point>& points, double tau0) {
    double cost = 0;
    for (const Point& p : points) {
        const double r = residual(p, model_value(model, p, tau0));
        cost += r * r + 2 * std::log(p.log_sd / p.data_sd);
    }
    return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

std::vector<Point> with_model_error(std::vector<Point> points, double epsilon) {
    for (Point& p : points) p.log_sd = std::sqrt(p.data_sd * p.data_sd + epsilon * epsilon);
    return points;
}

double model_error(const Model& model, const std::vector<Point>& points, double tau0) {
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

double fit_from(Model& model, const std::vector<Point>& points, double tau0, const Identifiable& range) {
    Eigen::VectorXd theta = pack(model, range);
    Residuals f(model, points, tau0, range);
    Eigen::LevenbergMarquardt<Residuals> lm(f);
    lm.setMaxfev(600);
    lm.minimize(theta);
    if (!((theta.array().abs() < 300).all())) return std::numeric_limits<double>::infinity();
    unpack(model, theta, range);
    return cost_at(model, points, tau0);
}

std::vector<Point> usable_points(const Curve& curve, double min_edf) {
    std::vector<Point> points;
    for (const CurvePoint& p : curve)
        if (std::isfinite(p.edf) && p.edf >= min_edf && p.avar > 0 && std::isfinite(p.avar))
            points.push_back(make_point(p.m, p.tau, p.avar, p.edf, curve.stat));
    return points;
}

Model linear_start(const Model& start, const std::vector<Point>& points, double tau0) {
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

Model spread_times(const Model& start, const std::vector<Point>& points) {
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

void order_gauss_markov(Model& model) {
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

double variance_scale(const std::vector<Point>& points) { return points.front().avar; }

double to_32_bits(double v) {
    if (!(std::isfinite(v) && v != 0)) return v;
    int e = 0;
    const double f = std::frexp(v, &e);
    return std::ldexp(std::round(std::ldexp(f, 32)), e - 32);
}

std::vector<Point> normalised(std::vector<Point> points, double scale) {
    for (Point& p : points) p.avar = to_32_bits(p.avar / scale);
    return points;
}

Model normalised(const Model& model, double scale) {
    Model out = scaled(model, 1 / std::sqrt(scale));
    for (Term& t : out.terms)
        for (const FreeParameter& p : free_parameters(t)) *p.value = to_32_bits(*p.value);
    return out;
}


FitResult fit_points(const Model& start, const std::vector<Point>& points, double tau0, const Identifiable& range,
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

void require_varying_curve(const Curve& curve) {
    if (curve.empty()) return;
    for (const CurvePoint& p : curve)
        if (!(p.avar == 0)) return;
    throw_invalid_argument("fit: the series is constant (every Allan variance is 0): there is no noise to model");
}

Identifiable identifiable_range(const Curve& curve, const FitOptions& o) {
    double tau0 = o.tau0 > 0 ? o.tau0 : curve.tau0;
    if (!(tau0 > 0) && !curve.empty()) tau0 = curve[0].tau / static_cast<double>(curve[0].m);
    double span = static_cast<double>(curve.samples) * tau0;
    if (!curve.empty()) span = std::max(span, curve.points.back().tau);
    if (!(tau0 > 0) || !(span > 0)) throw_invalid_argument("fit: the curve has no sample interval or no points");
    return {tau0, span};
}

bool at_bound(double value, Role role, const Identifiable& range) {
    const double lo = std::log(range.lo(role)), hi = std::log(range.hi(role)), x = std::log(value);
    return x - lo < 0.02 * (hi - lo) || hi - x < 0.02 * (hi - lo);
}

Eigen::VectorXd gauss_newton_log_sd(const Model& model, const std::vector<Point>& points, double tau0, const Identifiable& range) {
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

TauGrid fitted_grid(const std::vector<Point>& points) {
    std::vector<std::int64_t> ms;
    ms.reserve(points.size());
    for (const Point& p : points) ms.push_back(p.m);
    return TauGrid::explicit_list(ms);
}

Eigen::VectorXd bootstrap_replica(const Model& fitted, Statistic stat, const std::vector<Point>& points, const TauGrid& grid,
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

std::vector<std::optional<Eigen::VectorXd>> bootstrap_replicas(const Model& fitted, Statistic stat, const std::vector<Point>& points,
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

std::vector<double> model_curve(const Model& model, const Curve& curve, double tau0) {
    detail::fitting::check_statistic(curve, tau0);
    std::vector<double> a;
    a.reserve(curve.size());
    for (const CurvePoint& p : curve) a.push_back(detail::fitting::model_value(model, detail::fitting::Point{curve.stat, p.m, p.tau, p.avar, 0, 0, 0, 0}, tau0));
    return a;
}

FitResult fit(const Curve& curve, const Model& start, const FitOptions& options) {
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
        result.uncertainty_method = UncertaintyMethod::bootstrap;
        result.bootstrap_fitted = static_cast<int>(replicas.size());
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

double criterion(double cost, std::size_t parameters, std::size_t points) {
    return cost + std::log(static_cast<double>(points)) * static_cast<double>(parameters);
}

namespace {

// The share of each point's Allan variance the current model leaves unexplained (1 everywhere for no model).
std::vector<double> unexplained(const Model& current, const std::vector<Point>& points, double tau0) {
    std::vector<double> excess(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
        const double explained = current.terms.empty() ? 0 : model_value(current, points[k], tau0);
        excess[k] = (points[k].avar - explained) / points[k].avar;
    }
    return excess;
}

// A hump term (flicker, gm, gm2) read at point k, with the unexplained share there.
Term hump_term(const std::string& type, const Point& at, double excess) {
    const double level = std::sqrt(at.avar * std::max(excess, 0.1));  // relative: no floor in the data's unit
    if (type == "flicker") return FlickerNoise::from_coefficient(level / flicker_dev_over_B);  // read_off.hpp's constants
    if (type == "gm2") return read_gm2_from_peak(at.tau, level);
    return GaussMarkov::from_sigma(at.tau / gauss_markov_peak_tau_over_tc, level / gauss_markov_peak_dev_over_sigma);
}

}  // namespace

Term starting_term(const std::string& type, const Model& current, const std::vector<Point>& points, double tau0) {
    const Point& first = points.front();
    const Point& last = points.back();
    if (type == "white") return WhiteNoise::from_density(std::sqrt(first.avar * first.tau));
    if (type == "quant") return Quantization::from_coefficient(std::sqrt(first.avar / 3) * first.tau);
    if (type == "rw") return RandomWalk::from_density(std::sqrt(3 * last.avar / last.tau));
    if (type == "ramp") return RateRamp::from_slope(std::sqrt(2 * last.avar) / last.tau);
    const std::vector<double> excess = unexplained(current, points, tau0);  // flicker and gm: the point explained least
    const auto at = static_cast<std::size_t>(std::max_element(excess.begin(), excess.end()) - excess.begin());
    return hump_term(type, points[at], excess[at]);
}

std::vector<Term> starting_terms(const std::string& type, const Model& current, const std::vector<Point>& points, double tau0) {
    if (type != "gm" && type != "gm2") return {starting_term(type, current, points, tau0)};
    const std::vector<double> excess = unexplained(current, points, tau0);
    const auto worst = static_cast<std::size_t>(std::max_element(excess.begin(), excess.end()) - excess.begin());
    std::vector<Term> starts{hump_term(type, points[worst], excess[worst])};  // starting_term's
    // The score whose local maxima are the humps: the unexplained share, or with no model the curve itself.
    std::vector<double> score = excess;
    if (current.terms.empty())
        for (std::size_t k = 0; k < points.size(); ++k) score[k] = std::log(points[k].avar);
    const std::size_t n = points.size();
    std::vector<std::size_t> peaks;
    for (std::size_t k = 0; k < n; ++k)
        if ((k == 0 || score[k] > score[k - 1]) && (k + 1 == n || score[k] >= score[k + 1])) peaks.push_back(k);
    std::stable_sort(peaks.begin(), peaks.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
    // After starting_term's (the global maximum of the unexplained share), the highest other peaks a decade or
    // more from every start taken, so that noise on one slope does not count twice.
    std::vector<double> taken{points[worst].tau};
    for (std::size_t k : peaks) {
        if (starts.size() == starts_per_hump) break;
        const bool apart = std::all_of(taken.begin(), taken.end(), [&](double t) {
            return std::abs(std::log10(points[k].tau / t)) >= 1.0;
        });
        if (!apart) continue;
        taken.push_back(points[k].tau);
        starts.push_back(hump_term(type, points[k], excess[k]));
    }
    return starts;
}

bool steeper_than(const std::vector<Point>& points, double limit, bool rising) {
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

bool resolve_degenerate(Model& model, const Identifiable& range, std::vector<std::string>& notes) {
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

FitResult fit_structure(Model candidate, const std::vector<Point>& points, double tau0, const Identifiable& range, double min_edf,
                               std::vector<std::string>& notes) {
    FitResult r = fit_points(candidate, points, tau0, range, min_edf);
    for (int round = 0; round < 4 && resolve_degenerate(r.model, range, notes); ++round) {
        if (r.model.terms.empty() || points.size() <= parameter_count(r.model)) break;
        r = fit_points(r.model, points, tau0, range, min_edf);
    }
    return r;
}

}  // namespace detail::fitting

FitResult fit_auto(const Curve& curve, const FitOptions& options) {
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
    // Each step adds the one term that lowers the criterion most. When none does, the GMs started at the other
    // humps of what the model leaves unexplained (starting_terms) are tried, and then, where the structure is
    // plainly wrong, pairs of terms: white + GM on white + flicker + GM data, where from a flicker floor alone
    // neither term helps by itself (the short τ's many degrees of freedom hold the flicker up until white noise
    // takes them over) and the GM started at the worst-explained point, τ0, collapses into white noise. The
    // dearer stages run only where the plain step is stuck on a plainly wrong structure, so every other search
    // costs what it did.
    enum class Stage { plain, other_humps, pairs };
    double current_cost = std::numeric_limits<double>::infinity();
    for (Stage stage = Stage::plain;;) {
        Model best_model;
        double best_criterion = std::numeric_limits<double>::infinity(), best_cost = best_criterion;
        std::vector<std::string> best_notes;
        // The candidates are fitted on up to threads() threads, each into its own slot, and judged in the
        // order of `types` (a failure too): the choice is the same for any thread count.
        struct Tried {
            bool fitted = false;
            FitResult result;
            std::vector<std::string> notes;
            std::exception_ptr failure;
        };
        std::vector<std::pair<const char*, Term>> singles;  // each type's starts, in the order of `types`
        for (const char* name : types) {
            if (!may_add(current, name)) continue;
            std::vector<Term> starts = df::starting_terms(name, current, points, options.tau0);
            const std::size_t from = stage == Stage::other_humps ? 1 : 0, to = stage == Stage::plain ? 1 : starts.size();
            for (std::size_t k = from; k < to; ++k) singles.emplace_back(name, std::move(starts[k]));
        }
        std::vector<std::vector<Term>> additions;
        for (std::size_t a = 0; a < singles.size(); ++a) {
            if (stage != Stage::pairs) {
                additions.push_back({singles[a].second});
                continue;
            }
            Model with_a = current;
            with_a.terms.push_back(singles[a].second);
            for (std::size_t b = a + 1; b < singles.size(); ++b)
                if (may_add(with_a, singles[b].first)) additions.push_back({singles[a].second, singles[b].second});
        }
        std::vector<Tried> tried(additions.size());
        parallel_for(static_cast<std::int64_t>(tried.size()), [&](std::int64_t j) {
            Tried& t = tried[static_cast<std::size_t>(j)];
            try {
                Model candidate = current;
                for (const Term& term : additions[static_cast<std::size_t>(j)]) candidate.terms.push_back(term);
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
            selection.push_back(to_string(t.result.model) + "  criterion " + std::to_string(c) +
                                (stage == Stage::pairs ? " (a pair added)" : stage == Stage::other_humps ? " (a GM at another hump)" : ""));
            if (c < best_criterion) best_criterion = c, best_cost = t.result.cost, best_model = t.result.model, best_notes = t.notes;
        }
        if (!(best_criterion < current_criterion)) {
            // The dearer stages only where the structure is plainly wrong, a cost over three per point (one that
            // follows the curve costs about one per point, the model error included): the pairs are the search's
            // dearest step (~50 fits of 4–5 terms), and a fitting model needs neither.
            const bool wrong = current_cost > 3.0 * static_cast<double>(points.size());
            if (!wrong || stage == Stage::pairs || current.terms.empty()) break;
            stage = stage == Stage::plain ? Stage::other_humps : Stage::pairs;
            continue;
        }
        current = best_model;
        current_criterion = best_criterion;
        current_cost = best_cost;
        notes.insert(notes.end(), best_notes.begin(), best_notes.end());
        stage = Stage::plain;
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
    // (One start per type here: the exchange pass is tried for every term, and the forward steps' GM starts
    // at each hump would make it the search's dearest part.)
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
                // Lower by more than rounding: a GM started at τ0 that collapses back into the white noise it
                // replaced is the same model, whose criterion differs in the last digits.
                if (!(t.criterion < current_criterion - 1e-3)) return false;
                notes.push_back(to_string(current.terms[i]) + ": exchanged for " + types[k % type_count] + " (a lower criterion)");
                notes.insert(notes.end(), t.notes.begin(), t.notes.end());
                current = t.result.model;
                current_criterion = t.criterion;
                exchanged = true;
                return true;
            });
        if (!exchanged) break;
    }
    // One order whatever the search's path: the types' (then GM by tc, as fit() returns them), so that the
    // printed model and the bootstrap's draws (simulated term by term) depend on the structure only.
    const auto rank = [&types](const Term& t) {
        return std::find_if(std::begin(types), std::end(types), [&t](const char* name) { return term_name(t) == name; }) - std::begin(types);
    };
    std::stable_sort(current.terms.begin(), current.terms.end(), [&rank](const Term& a, const Term& b) { return rank(a) < rank(b); });
    FitResult result = fit(curve, current, options);
    result.criterion = current_criterion;
    result.selection = std::move(selection);
    result.notes = std::move(notes);
    return result;
}

FitResult fit_auto(const Curve& curve, const FitOptions& options, int max_gm) {
    FitOptions with_limit = options;
    with_limit.max_gm = max_gm;
    return fit_auto(curve, with_limit);
}

}  // namespace allan
