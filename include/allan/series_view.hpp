#pragma once
/// @file
/// Every statistic takes an Eigen vector or expression; these let it take a series held otherwise, without a
/// copy: a std::vector, a pointer and a length, a std::span (C++20), and an Eigen matrix one column at a time.
///
///   allan::overlapping_avar(std::vector<double>{…}, tau0, grid);         // as an Eigen vector
///   allan::overlapping_avar(samples, count, tau0, grid);                  // const double*, its length
///   allan::per_column(imu, [&](const auto& axis) { return allan::overlapping_avar(axis, tau0, grid); });
///
/// The views are Eigen::Map objects over the caller's memory: it must outlive the call (not the result).

#include <Eigen/Core>

#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#if __cplusplus >= 202002L && __has_include(<span>)
#include <span>
#define ALLAN_HAS_SPAN 1
#else
#define ALLAN_HAS_SPAN 0
#endif

namespace allan {

/// A read-only Eigen view of a contiguous series of Scalar (float or double).
template <class Scalar>
using SeriesView = Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>;

/// The samples data[0 … size) as an Eigen vector, without a copy.
template <class Scalar>
SeriesView<Scalar> series_view(const Scalar* data, std::size_t size) {
    static_assert(std::is_floating_point_v<Scalar>, "a series holds float or double samples");
    return SeriesView<Scalar>(data, static_cast<Eigen::Index>(size));
}

/// A std::vector's samples as an Eigen vector, without a copy.
template <class Scalar, class Allocator>
SeriesView<Scalar> series_view(const std::vector<Scalar, Allocator>& data) {
    return series_view(data.data(), data.size());
}

#if ALLAN_HAS_SPAN
/// A std::span's samples as an Eigen vector, without a copy.
template <class Scalar, std::size_t Extent>
SeriesView<std::remove_const_t<Scalar>> series_view(std::span<Scalar, Extent> data) {
    return series_view(static_cast<const std::remove_const_t<Scalar>*>(data.data()), data.size());
}
#endif

/// f(column) for each column of an Eigen matrix (one series per column: an IMU's axes, E/N/U), in order:
/// a std::vector of what f returns.
template <class Derived, class Function>
auto per_column(const Eigen::DenseBase<Derived>& matrix, Function&& f) {
    using Result = std::decay_t<decltype(f(matrix.col(0)))>;
    std::vector<Result> out;
    out.reserve(static_cast<std::size_t>(matrix.cols()));
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) out.push_back(f(matrix.col(j)));
    return out;
}

}  // namespace allan

/// Declares, next to a statistic `name(const Eigen::DenseBase<Derived>& data, args…)`, the same statistic of
/// a std::vector, of a pointer and a length, and (C++20) of a std::span: each forwards to the Eigen one
/// through series_view(), so that its defaults and checks are the Eigen one's.
#define ALLAN_SERIES_INPUTS(name)                                                                        \
    template <class Scalar, class Allocator, class... Args>                                              \
    decltype(auto) name(const std::vector<Scalar, Allocator>& data, Args&&... args) {                   \
        return name(::allan::series_view(data), std::forward<Args>(args)...);                            \
    }                                                                                                    \
    template <class Scalar, class... Args, std::enable_if_t<std::is_floating_point_v<Scalar>, int> = 0>  \
    decltype(auto) name(const Scalar* data, std::size_t size, Args&&... args) {                          \
        return name(::allan::series_view(data, size), std::forward<Args>(args)...);                      \
    }                                                                                                    \
    ALLAN_SERIES_SPAN_INPUT(name)

#if ALLAN_HAS_SPAN
#define ALLAN_SERIES_SPAN_INPUT(name)                                                                    \
    template <class Scalar, std::size_t Extent, class... Args>                                           \
    decltype(auto) name(std::span<Scalar, Extent> data, Args&&... args) {                                \
        return name(::allan::series_view(data), std::forward<Args>(args)...);                            \
    }
#else
#define ALLAN_SERIES_SPAN_INPUT(name)
#endif
