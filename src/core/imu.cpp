// Definitions of <allan/imu.hpp>.

#include <allan/imu.hpp>

#include <allan/error.hpp>
#include <allan/read_off.hpp>
#include <allan/resolution.hpp>
#include <allan/variance.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <variant>

namespace allan {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The fitted value and sd of parameter `name` of the first term named `term`, or NaN.
ValueWithSd fitted(const FitResult& fit, const char* term, const char* name) {
    for (const FittedParameter& p : fit.parameters)
        if (p.term == term && p.name == name) return {p.value, p.sd};
    return {nan, nan};
}

// A read-off rule's value, or NaN where the curve has no region of its slope.
template <class Rule>
double read_or_nan(Rule rule, const Curve& curve) {
    try {
        return rule(curve);
    } catch (const invalid_argument&) {
        return nan;
    }
}

}  // namespace

bool ValueWithSd::present() const { return std::isfinite(value); }

ImuAxisNoise analyze_imu_axis(const Eigen::Ref<const Eigen::VectorXd>& y, double tau0, ImuSensor sensor, const std::string& axis,
                              const ImuAnalysisOptions& options) {
    ImuAxisNoise out;
    out.axis = axis;
    out.sensor = sensor;
    out.curve = overlapping_avar(y, tau0, TauGrid::per_decade(10), DataKind::rate, IntervalOptions::at(0.683));
    require_fittable_series(y);
    FitOptions fit_options;
    fit_options.tau0 = tau0;
    fit_options.bootstrap = options.bootstrap;
    fit_options.seed = options.seed;
    fit_options.max_gm = options.max_gm;
    fit_options.quantum = detect_resolution(y).quantum;
    out.fit = fit_auto(out.curve, fit_options);
    out.N = fitted(out.fit, "white", "N");
    out.K = fitted(out.fit, "rw", "K");
    out.B = fitted(out.fit, "flicker", "B");
    // A GM term whose hump lies beyond a tenth of the log, where the curve's points have a few degrees of
    // freedom left and cannot show it fall again, is over the log a random walk of the driving density q = σ√(2/Tc) (AVAR q²τ/3 for
    // τ ≪ Tc): the fit cannot tell the two apart, and a filter needs it as the walk. Its K joins the walk's
    // in quadrature (independent terms' variances add).
    const double tau_max = static_cast<double>(y.size()) * tau0 / 10;
    // W = K² + Σ q²; var(x²) ≈ (2x·sd_x)² for each part; sd(√W) = sd(W)/(2√W).
    const auto square_var = [](double x, double sd) { return (2 * x * sd) * (2 * x * sd); };
    double walk2 = out.K.present() ? out.K.value * out.K.value : 0, walk_var = out.K.present() ? square_var(out.K.value, out.K.sd) : 0;
    bool walk_from_gm = false;
    for (std::size_t i = 0; i < out.fit.model.terms.size(); ++i) {
        const auto* gm = std::get_if<GaussMarkov>(&out.fit.model.terms[i]);
        if (!gm) continue;
        if (gauss_markov_peak_tau_over_tc * gm->tc <= tau_max) {
            out.gauss_markov.push_back(*gm);
            continue;
        }
        const double q = gm->sigma * std::sqrt(2.0 / gm->tc);
        double sd_sigma = nan, sd_tc = nan;
        for (const FittedParameter& p : out.fit.parameters)
            if (p.term_index == i) (p.name == "sigma" ? sd_sigma : sd_tc) = p.sd;
        // Relative sd of q from those of σ and Tc, their correlation left out (they trade off along q = const,
        // so this overstates it).
        const double relative = std::hypot(sd_sigma / gm->sigma, 0.5 * sd_tc / gm->tc);
        walk_var += square_var(q, q * relative);
        walk2 += q * q;
        walk_from_gm = true;
        out.notes.push_back("gm(tc=" + format_tau(gm->tc) + " s) peaks beyond a tenth of the log (" + format_tau(tau_max) +
                            " s): over the log it is a random walk of K = sigma*sqrt(2/tc) = " + format_number(q) + ", counted in K");
    }
    if (walk_from_gm) {
        const double k = std::sqrt(walk2);
        out.K = {k, std::sqrt(walk_var) / (2 * k)};
    }

    const auto lowest = std::min_element(out.curve.points.begin(), out.curve.points.end(),
                                         [](const CurvePoint& a, const CurvePoint& b) { return a.avar < b.avar; });
    out.tau_min = lowest->tau;
    out.sigma_min = lowest->dev();
    // A walk of K adds K²τ/3 to the variance at every τ: at the last point it cannot exceed the upper bound.
    const CurvePoint& last = out.curve.points.back();
    const double hi = std::isfinite(last.ci_hi) ? last.ci_hi : last.dev();
    out.K_upper = hi * std::sqrt(3.0 / last.tau);

    out.N_read = read_or_nan([](const Curve& c) { return read_white_N(c); }, out.curve);
    out.K_read = read_or_nan([](const Curve& c) { return read_random_walk_K(c); }, out.curve);
    out.B_read = read_or_nan([](const Curve& c) { return read_flicker_B(c); }, out.curve);

    if (!out.N.present()) out.notes.push_back("no white-noise term in the fitted model: the samples are not white at the log's rate");
    if (!out.K.present())
        out.notes.push_back("no random walk in the fitted model (the log is too short to show it, or a GM term takes it): K <= " +
                            format_number(out.K_upper) + " from the last point");
    if (!out.fit.verdict.acceptable) out.notes.push_back(out.fit.verdict.warning);
    return out;
}

double combine_axes(const std::vector<double>& values, AxisPolicy policy) {
    if (values.empty()) detail::throw_invalid_argument("combine_axes: no values");
    if (policy == AxisPolicy::worst) return *std::max_element(values.begin(), values.end());
    return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

KalibrNoise kalibr_noise(const std::vector<ImuAxisNoise>& axes, double tau0, AxisPolicy policy, double inflate) {
    if (!(inflate > 0) || !std::isfinite(inflate)) detail::throw_invalid_argument("kalibr_noise: inflate must be > 0, got " + format_number(inflate));
    if (!(tau0 > 0)) detail::throw_invalid_argument("kalibr_noise: tau0 must be > 0");
    KalibrNoise k;
    k.update_rate = 1.0 / tau0;
    k.inflate = inflate;
    k.policy = policy;
    for (ImuSensor sensor : {ImuSensor::gyroscope, ImuSensor::accelerometer}) {
        std::vector<double> density, walk;
        std::vector<bool> walk_bounded;
        for (const ImuAxisNoise& a : axes) {
            if (a.sensor != sensor) continue;
            if (!a.N.present())
                detail::throw_invalid_argument("axis " + a.axis + ": the fitted model has no white-noise density for Kalibr's noise_density");
            density.push_back(a.N.value);
            walk.push_back(a.K.present() ? a.K.value : a.K_upper);
            walk_bounded.push_back(!a.K.present());
        }
        if (density.empty()) detail::throw_invalid_argument(std::string("kalibr_noise: no ") + to_string(sensor) + " axis");
        const double n = inflate * combine_axes(density, policy), w = inflate * combine_axes(walk, policy);
        // The combined walk rests on a bound when the worst axis's is one, or (mean) when any is.
        const auto worst = static_cast<std::size_t>(std::max_element(walk.begin(), walk.end()) - walk.begin());
        const bool bounded = policy == AxisPolicy::worst ? walk_bounded[worst]
                                                         : std::find(walk_bounded.begin(), walk_bounded.end(), true) != walk_bounded.end();
        if (sensor == ImuSensor::gyroscope) {
            k.gyroscope_noise_density = n, k.gyroscope_random_walk = w, k.gyroscope_walk_bounded = bounded;
        } else {
            k.accelerometer_noise_density = n, k.accelerometer_random_walk = w, k.accelerometer_walk_bounded = bounded;
        }
    }
    return k;
}

}  // namespace allan
