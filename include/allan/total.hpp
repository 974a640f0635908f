#pragma once
/// @file
/// The total variance (NIST SP 1065 §5.2.11; Howe 1995): the overlapping Allan variance of the series
/// extended by reflection about both ends, which keeps every term at large τ and so has more degrees of
/// freedom there. Parameters, units and intervals as in variance.hpp.

#include <allan/curve.hpp>
#include <allan/detail/curve_builder.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

namespace allan {

/// Total variance (SP 1065 eq. 25): Tot σ²(τ) = Σ_{i=2}^{N_x−1} (x*_{i−m} − 2x*_i + x*_{i+m})² / (2τ²(N_x − 2)),
/// x* the phase points reflected about both ends; n = N_x − 2 at every m (Stable32's "#"). m <= (N_x − 1)/2.
template <class Derived>
BasicCurve<typename Derived::Scalar> total_var(const Eigen::DenseBase<Derived>& data, double tau0, const TauGrid& grid,
                                               DataKind kind = DataKind::rate, const IntervalOptions& intervals = {},
                                               const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::totdev, data, tau0, grid, kind, intervals, gaps);
}

}  // namespace allan
