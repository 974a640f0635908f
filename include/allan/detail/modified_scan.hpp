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

#include <allan/detail/phase_series.hpp>
#include <allan/detail/work_buffer.hpp>

#include <cstdint>
#include <limits>
#include <vector>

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

/// What the block lower bound needs of one chunk of the phase, x_0 … x_{count−1} of the chunk: Σx_l, Σ(top − l)·x_l
/// and Σ|x_l| (phase_chunk_moments).
struct PhaseChunkMoments {
    double sum = 0, weighted = 0, magnitude = 0;
};

/// The moments of `count` phase points from x with the weights top − l (AVX2 where the machine has it; the
/// paths differ in rounding only, which the bound's error terms cover).
PhaseChunkMoments phase_chunk_moments(const double* x, std::int64_t count, double top);

/// Lower bounds of Σ_{j<total} t_j² at any m from second prefix sums, at a cost of four lookups per block of terms
/// instead of one step per term: the R(n) test's white-FM verdict (Σt² above a stop value) needs only a lower
/// bound, and a thousand-fold cheaper one decides most m of an all-τ grid. With P_k = Σ_{i<k} x_i and
/// Q_k = Σ_{i<k} P_i, t_j = P_{j+3m} − 3P_{j+2m} + 3P_{j+m} − P_j, so the sum of t over a block [a, b) is
/// Σ_c w_c (Q_{b+cm} − Q_{a+cm}) with w = (−1, 3, −3, 1), and Cauchy–Schwarz gives Σ_{[a,b)} t² >= (Σ_{[a,b)} t)²/(b − a).
/// t changes by a step of a single term's size per j, so over blocks of m/4 terms the bound keeps most of the sum
/// wherever t is smooth (FM noise); where it is not (PM noise) the bound is weak and the caller scans.
/// Q is held at every k (from the series) or at the multiples of a stride only (from the moments of the chunks the
/// lag-1 pass read while the phase was written: no pass of its own); then only the m that are multiples of the
/// stride are bounded, in blocks of whole strides: the octave grid's large m, where B1 decides.
class ModifiedSumLowerBound {
public:
    /// Q_0 … Q_{N_x+1} of the series, in double rounded from double-double sums (Neumaier), with a bound of their
    /// rounding: |q_k − Q_k| <= q_error_ + u·|q_k| (u = ε/2).
    explicit ModifiedSumLowerBound(const PhaseSeries<double>& s);

    /// Q_{k·stride} for k·stride <= points + 1 from the moments of chunks of `stride` points (chunk c holds
    /// x_{c·stride} …, its weights top = stride − 1), with the same bound of their rounding. `stride`: a power of two.
    ModifiedSumLowerBound(std::int64_t points, std::int64_t stride, const std::vector<PhaseChunkMoments>& chunks);

    /// A value <= Σ_{j<total} t_j² at m, rounding included (total = N_x − 3m + 1 terms), from blocks of `block`
    /// terms (rounded up to whole strides); 0 when there are no terms or m is not a multiple of the stride.
    double operator()(std::int64_t m, std::int64_t block) const;

    std::int64_t stride() const { return stride_; }

private:
    WorkBuffer<double> q_;  // Q at 0, stride, 2·stride, …
    std::int64_t stride_ = 1;
    double q_error_ = 0;
};

}  // namespace allan::detail
