#pragma once
/// @file
/// Is a fitted noise model consistent with the curve it was fitted to? Two checks:
///
/// - judge_fit(): per point, the model/data ratio of the deviations and whether the model lies inside the
///   data's 95 % chi-square interval; per fit, χ² of the log-domain residuals (the fit's own objective),
///   χ²/dof, the worst ratio and a one-line warning when the model is clearly off.
/// - predictive_check(): the fitted model re-simulated K times at the data's length and sampling, the same
///   statistic at the same m, and whether the data's deviation lies inside the simulated 2.5–97.5 % envelope.

#include <allan/confidence.hpp>
#include <allan/curve.hpp>
#include <allan/deviation.hpp>
#include <allan/error.hpp>
#include <allan/models.hpp>
#include <allan/parallel.hpp>
#include <allan/simulate.hpp>
#include <allan/tau_grid.hpp>

#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace allan {

/// The verdict at one point of the curve. Deviations are square roots of the curve's variances (its unit).
struct PointVerdict {
    std::int64_t m = 0;
    double tau = 0;        ///< [s]
    double data_dev = 0;   ///< √avar of the data
    double model_dev = 0;  ///< √ of the model's expectation of avar
    double ratio = 0;      ///< model_dev / data_dev (NaN when the data's variance is not positive)
    double lo95 = std::numeric_limits<double>::quiet_NaN();  ///< the data's 95 % chi-square interval of the deviation
    double hi95 = std::numeric_limits<double>::quiet_NaN();  ///< (NaN without EDF)
    bool inside = true;    ///< lo95 <= model_dev <= hi95; true when the point has no EDF
};

/// The verdict on a whole fit.
struct FitVerdict {
    std::vector<PointVerdict> points;  ///< one per curve point, in the curve's order
    double chi2 = 0;          ///< Σ r² over the points with EDF, r the log-domain residual (log_residual)
    int dof = 0;              ///< points with EDF − parameters
    double chi2_per_dof = std::numeric_limits<double>::quiet_NaN();  ///< chi2/dof; NaN when dof <= 0
    double worst_ratio = std::numeric_limits<double>::quiet_NaN();   ///< the ratio farthest from 1 in log
    double worst_tau = std::numeric_limits<double>::quiet_NaN();     ///< its τ [s]
    int outside = 0;          ///< points with EDF whose 95 % interval excludes the model
    bool acceptable = true;
    std::string warning;      ///< one line when not acceptable, "" otherwise
};

/// Residual of the log-domain objective for one point: data variance â, model expectation a, EDF ν.
/// Since ν·â/a ~ χ²_ν, ln(â/a) has mean b(ν) = ψ(ν/2) − ln(ν/2) and variance ψ′(ν/2) (ψ digamma, ψ′ trigamma;
/// Bartlett & Kendall 1946, the log-χ² moments), so r = (ln â − ln a − b(ν))/√ψ′(ν/2) has mean 0 and
/// variance 1 whatever a, and a model k times above the centre â·e^{−b} costs as much as one k times below.
/// @param data_avar, model_avar  variances in the same unit, > 0; @param edf ν > 0.
struct LogChiSquareMoments {
    double mean;  ///< b(ν) = ψ(ν/2) − ln(ν/2)
    double sd;    ///< √ψ′(ν/2)
};
inline LogChiSquareMoments log_chi_square_moments(double edf) {
    const double half = 0.5 * edf;
    return {boost::math::digamma(half) - std::log(half), std::sqrt(boost::math::trigamma(half))};
}
inline double log_residual(double data_avar, double model_avar, double edf) {
    const LogChiSquareMoments b = log_chi_square_moments(edf);
    return (std::log(data_avar) - std::log(model_avar) - b.mean) / b.sd;
}

namespace detail::fit_check {

inline std::string short_number(double x, int digits = 3) {
    std::ostringstream os;
    os.precision(digits);
    os << x;
    return os.str();
}

/// A τ [s] for a message: whole seconds from 1000 s on (4000, 12589), else 4 significant digits (0.02, 512).
inline std::string tau_text(double tau) {
    if (tau >= 1000 && tau < 1e9) return short_number(std::round(tau), 10);
    return short_number(tau, 4);
}

inline bool has_edf(const CurvePoint& p) { return std::isfinite(p.edf) && p.edf > 0; }

/// Fraction of the points with EDF at which the model may lie outside its 95 % interval (5 % expected for
/// a true model; neighbouring points are correlated, so the count scatters more than a binomial one).
constexpr double max_outside_fraction = 0.10;
/// Largest model/data factor of the deviations (either way) tolerated at a point outside its interval.
constexpr double max_factor = 2.0;

}  // namespace detail::fit_check

/// The verdict on a fit of `curve` whose model expects the variance model_avar[k] at curve.points[k]
/// (the caller evaluates the model the way the fit did: exact discrete curves, the statistic's own).
///
/// Not acceptable when the model lies outside the data's 95 % interval at more than 10 % of the points
/// with EDF, or at a point outside its interval by more than a factor 2 in deviation (either way). The
/// factor rule applies to the points outside their interval only: at a point with few EDF the interval
/// itself spans more than a factor 2 (ν = 3: 0.57…3.7× the data), and a ratio beyond 2 inside it is
/// chance, not misfit. Points whose data variance is not positive have a NaN ratio and are not judged.
///
/// @param parameters  number of fitted parameters (dof = points with EDF − parameters).
/// @param min_edf     points with fewer EDF (those a fit leaves out, FitOptions::min_edf) are listed with their
///                    ratio but not judged: not in χ², the outside count, the worst ratio or the warning.
/// @throws allan::invalid_argument when model_avar and curve.points differ in length, or a model variance
///         is negative or not finite.
inline FitVerdict judge_fit(const Curve& curve, const std::vector<double>& model_avar, std::size_t parameters, double min_edf = 0) {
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
        std::string where = fc::tau_text(outside_tau_min);
        if (outside_tau_max > outside_tau_min) where += "..." + fc::tau_text(outside_tau_max);
        v.warning = "model outside the data's 95 % interval at tau = " + where + " s (" + std::to_string(v.outside) +
                    " of " + std::to_string(with_edf) + " points), up to " + fc::short_number(worst_factor, 3) + "x " +
                    (outside_worst >= 1 ? "above" : "below");
    }
    return v;
}

/// The predictive check of a model against the curve it describes.
struct PredictiveCheck {
    std::vector<double> lo, hi;  ///< per curve point, 2.5 % and 97.5 % quantiles of the simulated deviations
    std::vector<bool> inside;    ///< the data's deviation lies in [lo, hi]
    int outside = 0;             ///< points outside their envelope
    int replicas = 0;
    std::uint64_t seed = 0;
};

/// The fewest replicas predictive_check() takes (see its `replicas`).
inline constexpr int min_predictive_replicas = 20;

namespace detail::fit_check {

/// Sample quantile of Hyndman & Fan (1996) definition 6: the p(K+1)-th order statistic, linearly
/// interpolated, clamped to the smallest/largest. A new draw from the same law falls below it with
/// probability ≈ p, so the envelope [Q(0.025), Q(0.975)] covers such a draw with probability ≈ 95 %
/// once K >= 39 (below, [min, max], which covers with probability (K−1)/(K+1)). `sorted` ascending, non-empty.
inline double quantile_type6(const std::vector<double>& sorted, double p) {
    const double K = static_cast<double>(sorted.size());
    const double h = p * (K + 1);  // 1-based rank
    if (h <= 1) return sorted.front();
    if (h >= K) return sorted.back();
    const std::size_t j = static_cast<std::size_t>(std::floor(h));  // 1 <= j < K
    const double g = h - static_cast<double>(j);
    return sorted[j - 1] + g * (sorted[j] - sorted[j - 1]);
}

}  // namespace detail::fit_check

/// Throws predictive_check()'s refusal of fewer than min_predictive_replicas replicas, for a caller that
/// checks its options before the work that precedes the check (the `allan fit --check` option).
inline void require_predictive_replicas(int replicas) {
    if (replicas < min_predictive_replicas)
        detail::throw_invalid_argument("predictive check: " + std::to_string(replicas) +
                                       " replicas are too few (at least 20: with K replicas the 95 % envelope is at "
                                       "best their range, which covers the model's own curves with probability "
                                       "(K-1)/(K+1), at most 90 % for K < 20)");
}

/// Re-simulates `model` `replicas` times and checks the data against the spread of the simulated curves.
///
/// Replica b is simulate(model, curve.tau0, N, seed + b) with N = curve.samples rate samples (phase
/// curves: curve.samples − 1, which make the same curve.samples phase points); on each, the curve's
/// statistic at the curve's m, without intervals. Per point, lo/hi are the 2.5 % and 97.5 % quantiles of
/// the K simulated deviations (Hyndman–Fan definition 6, see quantile_type6), and `inside` says whether
/// the data's deviation lies in [lo, hi]. Deterministic from the seed. The replicas run on up to
/// allan::threads() threads (parallel.hpp); the result does not depend on the count.
///
/// The simulated series have no gaps: with gaps the data's estimates scatter more than gap-free ones
/// (fewer terms), so a gapped curve may fall outside the envelope more often than 5 % of its points
/// (curve.gaps says whether it had gaps). A curve's m always has a term in a gap-free series of the same
/// length; a curve whose m does not fit curve.samples (an inconsistent, hand-made curve) is refused.
///
/// @param replicas  K >= 20: with fewer, the envelope is the range of the replicas, which covers a draw of
///                  the model itself with probability (K−1)/(K+1) <= 90 %, too far from 95 % to judge by.
/// @param progress  called after each replica with (replicas done, replicas in all), if set: under a lock,
///                  from whichever thread finished it, with the count rising by one each call.
/// @throws allan::invalid_argument for replicas < 20, a curve without points, tau0 or length, a curve
///         whose m exceeds its length, or a model simulate() refuses.
inline PredictiveCheck predictive_check(const Curve& curve, const Model& model, int replicas, std::uint64_t seed,
                                        const std::function<void(int, int)>& progress = {}) {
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
    detail::parallel_for(replicas, [&](std::int64_t b) {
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
