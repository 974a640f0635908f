#pragma once
/// @file
/// Filling missing samples, for the cases where the user asks for it (`--fill linear` on phase data): the
/// Allan kernels themselves never fill (docs/design.md §2), and the tolerant gap policy of rate data is in
/// curve.hpp.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>

namespace allan {

/// Replaces every run of missing (NaN) samples that has a valid sample on both sides by the straight line
/// between those two samples; a run at either end stays missing, since nothing bounds it. Returns the
/// number of samples filled. For phase data a line is what a missing time-error reading is best guessed
/// by: the frequency over the gap is then the mean frequency of its ends.
template <class Derived>
std::int64_t fill_linear(Eigen::DenseBase<Derived>& data) {
    const Eigen::Index n = data.size();
    std::int64_t filled = 0;
    Eigen::Index last_valid = -1;
    for (Eigen::Index k = 0; k < n; ++k) {
        if (std::isnan(data(k))) continue;
        if (last_valid >= 0 && k - last_valid > 1) {
            const auto a = data(last_valid), b = data(k);
            const double span = static_cast<double>(k - last_valid);
            for (Eigen::Index j = last_valid + 1; j < k; ++j)
                data(j) = a + (b - a) * static_cast<double>(j - last_valid) / span;
            filled += k - last_valid - 1;
        }
        last_valid = k;
    }
    return filled;
}

}  // namespace allan
