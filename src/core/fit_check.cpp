// Definitions of <allan/fit_check.hpp>.

#include <allan/fit_check.hpp>
#include <allan/models.hpp>

#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

namespace allan {

LogChiSquareMoments log_chi_square_moments(double edf) {
    const double half = 0.5 * edf;
    return {boost::math::digamma(half) - std::log(half), std::sqrt(boost::math::trigamma(half))};
}

double log_residual(double data_avar, double model_avar, double edf) {
    const LogChiSquareMoments b = log_chi_square_moments(edf);
    return (std::log(data_avar) - std::log(model_avar) - b.mean) / b.sd;
}

namespace detail::fit_check {

std::string short_number(double x, int digits) {
    std::ostringstream os;
    os.precision(digits);
    os << x;
    return os.str();
}

bool has_edf(const CurvePoint& p) { return std::isfinite(p.edf) && p.edf > 0; }

}  // namespace detail::fit_check

FitVerdict judge_fit(const Curve& curve, const std::vector<double>& model_avar, std::size_t parameters, double min_edf) {
    namespace fc = detail::fit_check;
    if (model_avar.size() != curve.points.size())
        detail::throw_invalid_argument("judge_fit: " + std::to_string(model_avar.size()) + " model variances for " +
                                       std::to_string(curve.points.size()) + " curve points");
    FitVerdict v;
    v.points.reserve(curve.points.size());
    int with_edf = 0;
    double worst_log = -1;
    double outside_tau_min = std::numeric_limits<double>::infinity(), outside_tau_max = 0;
    double outside_worst = 1;  // the ratio of the outside point farthest from 1 in log
    for (std::size_t k = 0; k < curve.points.size(); ++k) {
        const CurvePoint& p = curve.points[k];
        const double a = model_avar[k];
        if (!(std::isfinite(a) && a >= 0))
            detail::throw_invalid_argument("judge_fit: the model variance at tau = " + fc::short_number(p.tau, 6) +
                                           " s is " + fc::short_number(a, 6) + " (must be finite and >= 0)");
        PointVerdict pv;
        pv.m = p.m;
        pv.tau = p.tau;
        pv.data_dev = std::sqrt(std::max(p.avar, 0.0));
        pv.model_dev = std::sqrt(a);
        const bool positive = std::isfinite(p.avar) && p.avar > 0;
        const bool judged = positive && (min_edf <= 0 || (fc::has_edf(p) && p.edf >= min_edf));
        pv.ratio = positive ? pv.model_dev / pv.data_dev : std::numeric_limits<double>::quiet_NaN();
        if (judged && fc::has_edf(p)) {
            ++with_edf;
            const ConfidenceInterval ci = chi_square_interval(pv.data_dev, p.edf, 0.95);
            pv.lo95 = ci.lo;
            pv.hi95 = ci.hi;
            pv.inside = ci.lo <= pv.model_dev && pv.model_dev <= ci.hi;
            const double r = a > 0 ? log_residual(p.avar, a, p.edf) : std::numeric_limits<double>::infinity();
            v.chi2 += r * r;
            if (!pv.inside) {
                if (std::abs(std::log(pv.ratio)) > std::abs(std::log(outside_worst))) outside_worst = pv.ratio;
                outside_tau_min = std::min(outside_tau_min, p.tau);
                outside_tau_max = std::max(outside_tau_max, p.tau);
                ++v.outside;
            }
        }
        if (judged) {
            const double l = std::abs(std::log(pv.ratio));
            if (l > worst_log) worst_log = l, v.worst_ratio = pv.ratio, v.worst_tau = p.tau;
        }
        v.points.push_back(pv);
    }
    v.dof = with_edf - static_cast<int>(parameters);
    if (v.dof > 0) v.chi2_per_dof = v.chi2 / v.dof;

    const double worst_factor = outside_worst >= 1 ? outside_worst : 1 / outside_worst;
    const bool too_many = v.outside > fc::max_outside_fraction * with_edf;
    const bool too_far = v.outside > 0 && worst_factor > fc::max_factor;
    v.acceptable = !too_many && !too_far;
    if (!v.acceptable) {
        std::string where = format_tau(outside_tau_min);
        if (outside_tau_max > outside_tau_min) where += "..." + format_tau(outside_tau_max);
        v.warning = "model outside the data's 95 % interval at tau = " + where + " s (" + std::to_string(v.outside) +
                    " of " + std::to_string(with_edf) + " points), up to " + fc::short_number(worst_factor, 3) + "x " +
                    (outside_worst >= 1 ? "above" : "below");
    }
    return v;
}

namespace detail::fit_check {

double quantile_type6(const std::vector<double>& sorted, double p) {
    const double K = static_cast<double>(sorted.size());
    const double h = p * (K + 1);  // 1-based rank
    if (h <= 1) return sorted.front();
    if (h >= K) return sorted.back();
    const std::size_t j = static_cast<std::size_t>(std::floor(h));  // 1 <= j < K
    const double g = h - static_cast<double>(j);
    return sorted[j - 1] + g * (sorted[j] - sorted[j - 1]);
}

}  // namespace detail::fit_check

void require_predictive_replicas(int replicas) {
    if (replicas < min_predictive_replicas)
        detail::throw_invalid_argument("predictive check: " + std::to_string(replicas) +
                                       " replicas are too few (at least 20: with K replicas the 95 % envelope is at "
                                       "best their range, which covers the model's own curves with probability "
                                       "(K-1)/(K+1), at most 90 % for K < 20)");
}

PredictiveCheck predictive_check(const Curve& curve, const Model& model, int replicas, std::uint64_t seed,
                                        const std::function<void(int, int)>& progress) {
    namespace fc = detail::fit_check;
    require_predictive_replicas(replicas);
    if (curve.points.empty()) detail::throw_invalid_argument("predictive check: the curve has no points");
    if (!(std::isfinite(curve.tau0) && curve.tau0 > 0))
        detail::throw_invalid_argument("predictive check: the curve's tau0 must be finite and > 0, got " +
                                       fc::short_number(curve.tau0, 6) + " s");
    const std::int64_t count = curve.kind == DataKind::phase ? curve.samples - 1 : curve.samples;
    if (count < 2)
        detail::throw_invalid_argument("predictive check: the curve's length (" + std::to_string(curve.samples) +
                                       " samples) is unknown or too short");
    std::vector<std::int64_t> ms;
    for (const CurvePoint& p : curve.points) ms.push_back(p.m);
    const TauGrid grid = TauGrid::explicit_list(ms);

    const std::size_t n = curve.points.size();
    // Replica b keeps seed + b and fills column b, whatever thread runs it: the envelope is the same for any count.
    std::vector<std::vector<double>> dev(n, std::vector<double>(static_cast<std::size_t>(replicas)));
    std::mutex progress_mutex;
    int done = 0;
    SimulationCache cache;  // the flicker's transfer function and FFT plans, made once for all replicas
    parallel_for(replicas, [&](std::int64_t b) {
        const Eigen::VectorXd y = simulate(model, curve.tau0, count, seed + static_cast<std::uint64_t>(b), cache);
        Curve c;
        try {
            c = statistic_curve(curve.stat, y, curve.tau0, grid, DataKind::rate, IntervalOptions::none());
        } catch (const invalid_argument& e) {
            detail::throw_invalid_argument(std::string("predictive check: the curve's cluster sizes do not fit its ") +
                                           std::to_string(curve.samples) + " samples: " + e.what());
        }
        // explicit_list sorted and deduplicated the m; match each data point to its simulated one by m.
        for (std::size_t k = 0; k < n; ++k) {
            const auto it = std::lower_bound(c.points.begin(), c.points.end(), curve.points[k].m,
                                             [](const CurvePoint& q, std::int64_t m) { return q.m < m; });
            if (it == c.points.end() || it->m != curve.points[k].m)
                detail::throw_invalid_argument("predictive check: the simulated curve has no point at m = " +
                                               std::to_string(curve.points[k].m));
            dev[k][static_cast<std::size_t>(b)] = it->dev();
        }
        if (progress) {
            const std::lock_guard<std::mutex> lock(progress_mutex);
            progress(++done, replicas);
        }
    });

    PredictiveCheck out;
    out.replicas = replicas;
    out.seed = seed;
    out.lo.resize(n);
    out.hi.resize(n);
    out.inside.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        std::sort(dev[k].begin(), dev[k].end());
        out.lo[k] = fc::quantile_type6(dev[k], 0.025);
        out.hi[k] = fc::quantile_type6(dev[k], 0.975);
        const double d = curve.points[k].dev();
        out.inside[k] = out.lo[k] <= d && d <= out.hi[k];
        out.outside += !out.inside[k];
    }
    return out;
}

}  // namespace allan
