#pragma once
// The benchmarks' input: n uniform white samples in [−0.5, 0.5), the same for every program and run.

#include <Eigen/Core>

#include <random>

namespace allan::bench {

inline Eigen::VectorXd white_samples(Eigen::Index n) {
    std::mt19937_64 bits(42);
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v(i) = static_cast<double>(bits() >> 11) * 0x1.0p-53 - 0.5;
    return v;
}

}  // namespace allan::bench
