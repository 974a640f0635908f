#pragma once
/// @file
/// Any statistic by name, for code that chooses it at run time (the `allan dev` command).

#include <allan/curve.hpp>
#include <allan/detail/curve_builder.hpp>
#include <allan/series_view.hpp>
#include <allan/tau_grid.hpp>
#include <allan/theo.hpp>
#include <allan/time_error.hpp>

#include <Eigen/Core>

namespace allan {

/// The curve of `stat`, as the function of that statistic would give it (variance.hpp, hadamard.hpp,
/// total.hpp, theo.hpp, time_error.hpp). Parameters and units as there. `bias` applies to the statistics
/// with a bias rule (TOTDEV and the total family, Thêo1); ThêoH always removes Thêo1's bias by its own
/// ratio. MTIE and TIE rms have no intervals (`intervals` is not used for them), and Thêo1, ThêoH, MTIE and
/// TIE rms use the strict gap rule whatever `gaps` asks.
template <class Derived>
BasicCurve<typename Derived::Scalar> statistic_curve(Statistic stat, const Eigen::DenseBase<Derived>& data, double tau0,
                                                     const TauGrid& grid, DataKind kind = DataKind::rate,
                                                     const IntervalOptions& intervals = {},
                                                     const GapOptions& gaps = GapOptions::strict(),
                                                     BiasCorrection bias = BiasCorrection::stable32) {
    switch (stat) {
        case Statistic::theo1: return theo1(data, tau0, grid, kind, intervals, gaps, bias);
        case Statistic::theoh: return theoh(data, tau0, grid, kind, intervals, gaps);
        case Statistic::mtie: return mtie(data, tau0, grid, kind, gaps);
        case Statistic::tierms: return tie_rms(data, tau0, grid, kind, gaps);
        default: return detail::statistic_curve<typename Derived::Scalar>(stat, data, tau0, grid, kind, intervals, gaps, bias);
    }
}

/// statistic_curve of a std::vector, a pointer and a length, or (C++20) a std::span (series_view.hpp).
template <class Scalar, class Allocator, class... Args>
BasicCurve<Scalar> statistic_curve(Statistic stat, const std::vector<Scalar, Allocator>& data, Args&&... args) {
    return statistic_curve(stat, series_view(data), std::forward<Args>(args)...);
}

template <class Scalar, class... Args, std::enable_if_t<std::is_floating_point_v<Scalar>, int> = 0>
BasicCurve<Scalar> statistic_curve(Statistic stat, const Scalar* data, std::size_t size, Args&&... args) {
    return statistic_curve(stat, series_view(data, size), std::forward<Args>(args)...);
}

#if ALLAN_HAS_SPAN
template <class Scalar, std::size_t Extent, class... Args>
BasicCurve<std::remove_const_t<Scalar>> statistic_curve(Statistic stat, std::span<Scalar, Extent> data, Args&&... args) {
    return statistic_curve(stat, series_view(data), std::forward<Args>(args)...);
}
#endif

}  // namespace allan
