#pragma once
/// @file
/// The fast sum of squared modified-Allan terms behind the R(n) test of the noise identification
/// (noise_id.hpp), with a bound on its rounding error and an early stop, so that R(n) = MVAR/AVAR can be
/// compared with its thresholds without the exact sums of NIST SP 1065 eq. (15) at every m.
///
/// t_j = Σ_{i=j}^{j+m−1} (x_{i+2m} − 2x_{i+m} + x_i) and t_{j+1} = t_j + s_j with the step
/// s_j = x_{j+3m} − 3x_{j+2m} + 3x_{j+m} − x_j, so Σ_j t_j² is one running sum over the phase: t_0 from
/// its m terms, then four t at a time as t_j plus an in-register prefix sum of four steps (AVX2), no
/// prefix arrays. The terms are summed in order, in blocks; after each block the caller's stop value is
/// checked: the squares are non-negative, so a partial sum is a lower bound of the whole sum.
/// The result carries a bound of its relative error (from the magnitudes the loop saw), which
/// the caller uses to tell when the fast value decides a comparison exactly and when to ask the exact sum.

#include <allan/detail/compensated_sum.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/detail/work_buffer.hpp>
#include <allan/simd.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace allan::detail {

/// Σ t_j² over the first `terms` of `total` terms, and a bound of its relative error.
struct ModifiedScan {
    double sum = 0;            ///< Σ_{j<terms} t_j²
    std::int64_t terms = 0;    ///< terms summed (== total unless stopped early)
    std::int64_t total = 0;    ///< terms of the full sum, N_x − 3m + 1
    double relative_error = 0; ///< bound: |sum − exact partial sum| <= relative_error · sum (rounding only)
    bool complete() const { return terms == total; }
};

/// Σ t_j² of the modified Allan variance at m of a gap-free series, summed in blocks of 4096 terms, in order,
/// stopping after the first block whose partial sum reaches `stop_at` (infinity: never). `portable` forces
/// the scalar loop (tests compare the paths). The bound (Higham, "Accuracy and Stability of Numerical
/// Algorithms", 2002, §4.2: a sum of k terms errs by at most (k−1)ε Σ|partial sums|): the steps and the sums
/// of four steps err by at most 9ε Σ(|x_{j+3m} − x_j| + 3|x_{j+m} − x_{j+2m}|), each addition to the running t
/// by ε·max|t|, t_0 by (256 + 8)ε Σ|its terms|; an error δ of every t moves Σt² by at most 2δ√(nΣt²) + nδ², and
/// the sum of the squares itself is within (block + blocks + 2)ε of exact.
/// `max_abs_x` (>= 0: max |x_k| of the series, which the caller knows) replaces the step magnitudes the
/// vector loop would otherwise gather by their bound 8·max|x| per step (a quarter fewer operations).
ModifiedScan modified_scan_sum(const PhaseSeries<double>& s, std::int64_t m,
                                      double stop_at = std::numeric_limits<double>::infinity(), bool portable = false,
                                      double max_abs_x = -1);

/// Lower bounds of Σ_{j<total} t_j² at any m from second prefix sums, at a cost of four lookups per block of terms
/// instead of one step per term: the R(n) test's white-FM verdict (Σt² above a stop value) needs only a lower
/// bound, and a thousand-fold cheaper one decides most m of an all-τ grid. With P_k = Σ_{i<k} x_i and
/// Q_k = Σ_{i<k} P_i, t_j = P_{j+3m} − 3P_{j+2m} + 3P_{j+m} − P_j, so the sum of t over a block [a, b) is
/// Σ_c w_c (Q_{b+cm} − Q_{a+cm}) with w = (−1, 3, −3, 1), and Cauchy–Schwarz gives Σ_{[a,b)} t² >= (Σ_{[a,b)} t)²/(b − a).
/// t changes by a step of a single term's size per j, so over blocks of m/4 terms the bound keeps most of the sum
/// wherever t is smooth (FM noise); where it is not (PM noise) the bound is weak and the caller scans.
class ModifiedSumLowerBound {
public:
    /// Q_0 … Q_{N_x+1} of the series, in double rounded from double-double sums (Neumaier), with a bound of their
    /// rounding: |q_k − Q_k| <= q_error_ + u·|q_k| (u = ε/2).
    explicit ModifiedSumLowerBound(const PhaseSeries<double>& s) : q_(static_cast<std::size_t>(s.points() + 2)) {
        constexpr double u = std::numeric_limits<double>::epsilon() / 2;
        const double* x = s.x.data();
        const std::int64_t n = s.points();
        // P and Q as hi + lo; TwoSum's error terms are exact, so the only roundings are those of the lo parts,
        // each at most u·|lo| (Higham 2002, §4.3), and Q inherits the error of every P it adds.
        double p_hi = 0, p_lo = 0, q_hi = 0, q_lo = 0, p_error = 0, q_error = 0;
        q_[0] = 0;
        for (std::int64_t k = 0; k <= n; ++k) {
            // Q_{k+1} = Q_k + P_k
            neumaier_add(q_hi, q_lo, p_hi);
            const double q_lo_mid = q_lo;
            q_lo += p_lo;
            q_error += p_error + u * (std::abs(q_lo_mid) + std::abs(q_lo));
            q_[static_cast<std::size_t>(k + 1)] = q_hi + q_lo;
            if (k == n) break;
            // P_{k+1} = P_k + x_k
            neumaier_add(p_hi, p_lo, x[k]);
            p_error += u * std::abs(p_lo);
        }
        // The bound's own sums of non-negative terms err by at most n·u relative: doubling covers them.
        q_error_ = 2.0 * q_error;
    }

    /// A value <= Σ_{j<total} t_j² at m, rounding included (total = N_x − 3m + 1 terms), from blocks of `block`
    /// terms; 0 when there are no terms.
    double operator()(std::int64_t m, std::int64_t block) const {
        constexpr double u = std::numeric_limits<double>::epsilon() / 2;
        const std::int64_t total = static_cast<std::int64_t>(q_.size()) - 1 - 3 * m;
        if (m < 1 || total <= 0) return 0;
        block = std::max<std::int64_t>(block, 1);
        const double* q = q_.data();
        double bound = 0;
        std::int64_t blocks = 0;
        for (std::int64_t a = 0; a < total; a += block, ++blocks) {
            const std::int64_t b = std::min(a + block, total);
            const double d0 = q[b] - q[a], d1 = q[b + m] - q[a + m], d2 = q[b + 2 * m] - q[a + 2 * m],
                         d3 = q[b + 3 * m] - q[a + 3 * m];
            const double sum = (d3 - d0) + 3.0 * (d1 - d2);
            // |sum − Σ_{[a,b)} t|: the entries' bounds (16 = Σ 2|w_c|), their last rounding and the arithmetic
            // here (5u of the weighted magnitudes), with a little to spare for this line's own rounding.
            const double magnitude = (std::abs(q[b]) + std::abs(q[a]) + std::abs(q[b + 3 * m]) + std::abs(q[a + 3 * m])) +
                                     3.0 * ((std::abs(q[b + m]) + std::abs(q[a + m])) +
                                            (std::abs(q[b + 2 * m]) + std::abs(q[a + 2 * m])));
            const double error = 16.5 * q_error_ + 6.5 * u * magnitude;
            const double v = std::abs(sum) - error;
            if (v > 0) bound += v * v / static_cast<double>(b - a);
        }
        // v, its square, the division and the sum each round up by at most u per operation and per term.
        return bound * (1.0 - 4.0 * static_cast<double>(blocks + 8) * u);
    }

private:
    WorkBuffer<double> q_;
    double q_error_ = 0;
};

}  // namespace allan::detail
