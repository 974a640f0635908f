#pragma once
// Reproducible Gaussian samples for tests: raw bits of std::mt19937_64, Box–Muller done here (docs/design.md §2).

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <random>

namespace allan::test {

inline Eigen::VectorXd gaussian_white(Eigen::Index n, std::uint64_t seed, double sigma = 1.0) {
    std::mt19937_64 bits(seed);
    auto uniform = [&bits] { return (static_cast<double>(bits() >> 11) + 0.5) * 0x1.0p-53; };  // in (0, 1)
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; i += 2) {
        const double r = std::sqrt(-2.0 * std::log(uniform()));
        const double a = 6.283185307179586 * uniform();
        v(i) = sigma * r * std::cos(a);
        if (i + 1 < n) v(i + 1) = sigma * r * std::sin(a);
    }
    return v;
}

}  // namespace allan::test
