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



#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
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
LogChiSquareMoments log_chi_square_moments(double edf);
double log_residual(double data_avar, double model_avar, double edf);

namespace detail::fit_check {

std::string short_number(double x, int digits = 3);

bool has_edf(const CurvePoint& p);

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
FitVerdict judge_fit(const Curve& curve, const std::vector<double>& model_avar, std::size_t parameters, double min_edf = 0);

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
double quantile_type6(const std::vector<double>& sorted, double p);

}  // namespace detail::fit_check

/// Throws predictive_check()'s refusal of fewer than min_predictive_replicas replicas, for a caller that
/// checks its options before the work that precedes the check (the `allan fit --check` option).
void require_predictive_replicas(int replicas);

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
PredictiveCheck predictive_check(const Curve& curve, const Model& model, int replicas, std::uint64_t seed,
                                        const std::function<void(int, int)>& progress = {});

}  // namespace allan
