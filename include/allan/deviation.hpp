#pragma once
/// @file
/// Any statistic by name, for code that chooses it at run time (the `allan dev` command).

#include <allan/curve.hpp>
#include <allan/detail/curve_builder.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

namespace allan {

/// The curve of `stat` (adev … totdev), as the function of that statistic would give it (variance.hpp,
/// hadamard.hpp, total.hpp). Parameters and units as there.
template <class Derived>
BasicCurve<typename Derived::Scalar> statistic_curve(Statistic stat, const Eigen::DenseBase<Derived>& data, double tau0,
                                                     const TauGrid& grid, DataKind kind = DataKind::rate,
                                                     const IntervalOptions& intervals = {},
                                                     const GapOptions& gaps = GapOptions::strict()) {
    return detail::statistic_curve<typename Derived::Scalar>(stat, data, tau0, grid, kind, intervals, gaps);
}

}  // namespace allan
