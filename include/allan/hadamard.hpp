#pragma once
/// @file
/// The Hadamard variance (NIST SP 1065 §5.2.8–5.2.9): third differences, insensitive to a linear
/// frequency drift, the usual choice for GNSS clocks and for data with a rate ramp. Parameters, units and
/// intervals as in variance.hpp.

#include <allan/curve.hpp>
#include <allan/detail/curve_builder.hpp>
#include <allan/series_view.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

namespace allan {

/// Non-overlapping Hadamard variance (SP 1065 eq. 18 at stride m):
/// Hσ²(τ) = Σ_k (x_{(k+3)m} − 3x_{(k+2)m} + 3x_{(k+1)m} − x_{km})² / (6τ²n), n = ⌊(N_x − 1)/m⌋ − 2.
template <class Derived>
BasicCurve<typename Derived::Scalar> hadamard_var(const Eigen::DenseBase<Derived>& data, double tau0,
                                                  const TauGrid& grid, DataKind kind = DataKind::rate,
                                                  const IntervalOptions& intervals = {},
                                                  const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::hdev, data, tau0, grid, kind, intervals, gaps);
}

/// Overlapping Hadamard variance (SP 1065 eq. 18):
/// Hσ²(τ) = Σ_{i=0}^{N_x−3m−1} (x_{i+3m} − 3x_{i+2m} + 3x_{i+m} − x_i)² / (6τ²(N_x − 3m)), n = N_x − 3m.
template <class Derived>
BasicCurve<typename Derived::Scalar> overlapping_hadamard_var(const Eigen::DenseBase<Derived>& data, double tau0,
                                                              const TauGrid& grid, DataKind kind = DataKind::rate,
                                                              const IntervalOptions& intervals = {},
                                                              const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(Statistic::ohdev, data, tau0, grid, kind, intervals, gaps);
}

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(hadamard_var)
ALLAN_SERIES_INPUTS(overlapping_hadamard_var)

}  // namespace allan
