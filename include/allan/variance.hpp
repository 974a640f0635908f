#pragma once
/// @file
/// The Allan family (Niu et al. 2013; NIST SP 1065 §5.2): cluster-averaging Allan variance (paper eq. 1),
/// fully overlapping Allan variance, modified Allan variance and time variance, from rate or phase data,
/// with the gap rule and offset invariance of docs/design.md §2 and, by default, Stable32's confidence intervals.
///
/// Common parameters: `data` rate samples (data unit u) or phase samples (s), NaN for missing ones; `tau0`
/// the sample interval [s], finite and > 0; `grid` the cluster sizes; `intervals` whether to identify the
/// noise and attach EDF and chi-square bounds (IntervalOptions::none() skips them); `gaps` the gap policy
/// (GapOptions::strict(), the default, or GapOptions::tolerant(f) for rate data: curve.hpp).
/// Variances are in u² for rate data and dimensionless for phase data in s (TDEV: see time_var).

#include <allan/curve.hpp>
#include <allan/detail/curve_builder.hpp>
#include <allan/series_view.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

namespace allan {

/// Non-overlapping, cluster-averaging Allan variance (Niu et al. 2013, eq. 1; IEEE Std 952 Annex C):
/// σ²(τ) = Σ_k (ȳ_{k+1} − ȳ_k)² / (2(N_C − 1)) over the N_C = ⌊N/m⌋ clusters of m rate samples;
/// n = N_C − 1 valid terms.
template <class Derived>
BasicCurve<typename Derived::Scalar> avar(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                          DataKind kind = DataKind::rate, const IntervalOptions& intervals = {},
                                          const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::adev, data, tau0, grid, kind, intervals, gaps);
}

/// Fully overlapping Allan variance (NIST SP 1065 §5.2.4, eq. 11):
/// σ²(τ) = Σ_{i=0}^{N_x−2m−1} (x_{i+2m} − 2x_{i+m} + x_i)² / (2τ²(N_x − 2m)), phase points N_x;
/// n = N_x − 2m valid terms.
template <class Derived>
BasicCurve<typename Derived::Scalar> overlapping_avar(const Eigen::DenseBase<Derived>& data, double tau0,
                                                      const TauGrid& grid, DataKind kind = DataKind::rate,
                                                      const IntervalOptions& intervals = {},
                                                      const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::oadev, data, tau0, grid, kind, intervals, gaps);
}

/// Modified Allan variance (NIST SP 1065 §5.2.5, eq. 15):
/// Mod σ²(τ) = Σ_{j=0}^{N_x−3m} [Σ_{i=j}^{j+m−1} (x_{i+2m} − 2x_{i+m} + x_i)]² / (2m²τ²(N_x − 3m + 1));
/// n = N_x − 3m + 1 valid terms.
template <class Derived>
BasicCurve<typename Derived::Scalar> modified_avar(const Eigen::DenseBase<Derived>& data, double tau0,
                                                   const TauGrid& grid, DataKind kind = DataKind::rate,
                                                   const IntervalOptions& intervals = {},
                                                   const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::mdev, data, tau0, grid, kind, intervals, gaps);
}

/// Time variance (NIST SP 1065 §5.2.6, eq. 17): σ_x²(τ) = (τ²/3)·Mod σ²(τ), in s² for phase data in s and
/// (u·s)² for rate data in u; TDEV = √ of it. n as modified_avar.
template <class Derived>
BasicCurve<typename Derived::Scalar> time_var(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                              DataKind kind = DataKind::rate, const IntervalOptions& intervals = {},
                                              const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::tdev, data, tau0, grid, kind, intervals, gaps);
}

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(avar)
ALLAN_SERIES_INPUTS(overlapping_avar)
ALLAN_SERIES_INPUTS(modified_avar)
ALLAN_SERIES_INPUTS(time_var)

}  // namespace allan
