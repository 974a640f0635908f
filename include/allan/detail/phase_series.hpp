#pragma once
/// @file
/// The working form every Allan-family kernel runs on: a phase series with its mean removed, gaps
/// zero-filled, and a prefix count of gaps so that any term's validity is an O(1) test.

#include <allan/curve.hpp>
#include <allan/detail/compensated_sum.hpp>
#include <allan/detail/simd_kernels.hpp>
#include <allan/detail/work_buffer.hpp>
#include <allan/error.hpp>
#include <allan/parallel.hpp>
#include <allan/simd.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace allan::detail {

template <class Acc>
struct PhaseSeries {
    DataKind kind = DataKind::rate;
    /// Phase points x_0 … x_{N_x−1}. Rate data: x_k = Σ_{j<k} (y_j − ȳ), in data-unit·samples
    /// (τ0 is applied once, in to_variance). Phase data: x_k − x̄. Missing values contribute 0.
    WorkBuffer<Acc> x;
    /// Empty when nothing is missing. Rate data: gaps_before[k] = missing y_j with j < k (size N_x).
    /// Phase data: gaps_before[k] = missing x_j with j < k (size N_x + 1).
    WorkBuffer<std::uint32_t> gaps_before;
    /// avar = Σ d² · to_variance / (m² · n) for second differences d of x (1/2 for rate, 1/(2τ0²) for phase).
    Acc to_variance = 0;
    std::int64_t samples = 0;        ///< input length
    std::int64_t missing = 0;        ///< NaN input samples
    double effective_samples = 0;    ///< M of paper eq. 2: valid rate samples (phase: valid points − 1)

    /// Tolerant gap policy (rate data with gaps only): the fraction of a cluster's samples that must be
    /// valid for its mean to be used. 1 means the strict rule.
    double min_valid = 1.0;

    std::int64_t points() const { return static_cast<std::int64_t>(x.size()); }
    bool has_gaps() const { return missing > 0; }
    /// Whether terms are formed from cluster means of their valid samples (GapPolicy::tolerant).
    bool tolerant() const { return kind == DataKind::rate && has_gaps() && min_valid < 1.0; }

    /// Valid rate samples among y_a … y_{b−1} (rate data; b ≤ N).
    std::int64_t valid_samples(std::int64_t a, std::int64_t b) const {
        if (!has_gaps()) return b - a;
        return (b - a) - static_cast<std::int64_t>(gaps_until(b) - gaps_until(a));
    }

    /// Tolerant policy: m times the mean of the valid y among y_a … y_{a+m−1} (= x_{a+m} − x_a when none is
    /// missing, so every normalisation stays that of the strict sums), and whether that mean is usable:
    /// at least min_valid·m valid samples.
    Acc cluster_sum(std::int64_t a, std::int64_t m, bool& usable) const {
        const std::int64_t valid = valid_samples(a, a + m);
        // The 1e-9 keeps f·m = 9 for f = 0.9, m = 10 from rounding above 9.
        usable = valid > 0 && static_cast<double>(valid) >= min_valid * static_cast<double>(m) - 1e-9;
        if (!usable) return Acc(0);
        const Acc sum = x[static_cast<std::size_t>(a + m)] - x[static_cast<std::size_t>(a)];
        return valid == m ? sum : sum * static_cast<Acc>(m) / static_cast<Acc>(valid);
    }

    /// Whether the term that uses the phase points first, first+step, …, first+span (a second difference
    /// has span = 2·step) touches only valid samples. Rate data: every y between the end points;
    /// phase data: the points themselves (docs/design.md §2 gap rule).
    bool term_valid(std::int64_t first, std::int64_t step, std::int64_t span) const {
        if (!has_gaps()) return true;
        if (kind == DataKind::rate) return gaps_until(first + span) == gaps_until(first);
        for (std::int64_t k = first; k <= first + span; k += step)
            if (gaps_until(k + 1) != gaps_until(k)) return false;
        return true;
    }

    /// Whether a term that uses every phase point first … first+span (a modified-variance term) touches
    /// only valid samples: rate data, the y between them; phase data, the points themselves.
    bool span_valid(std::int64_t first, std::int64_t span) const {
        if (!has_gaps()) return true;
        const std::int64_t end = kind == DataKind::rate ? first + span : first + span + 1;
        return gaps_until(end) == gaps_until(first);
    }
    /// Missing samples before sample k (gaps_before[k]).
    std::uint32_t gaps_until(std::int64_t k) const { return gaps_before[static_cast<std::size_t>(k)]; }
};

/// Samples per block of the mean and the cumulative sum: blocks are fixed (never a function of the
/// thread count), so the phase series is bitwise the same for any count; below eight blocks (~5e5
/// samples) one thread does it all.
constexpr std::int64_t samples_per_block = std::int64_t(1) << 16;
constexpr std::int64_t min_blocks_per_thread = 4;

/// The data as contiguous doubles when they are (the SIMD kernels read them in place), else nullptr.
template <class Derived>
const double* contiguous_doubles(const Eigen::DenseBase<Derived>& data) {
    if constexpr (std::is_same_v<typename Derived::Scalar, double> && (int(Derived::Flags) & Eigen::DirectAccessBit) != 0) {
        if (data.derived().innerStride() == 1) return data.derived().data();
    }
    return nullptr;
}

/// The valid (non-NaN) samples of one block: their sum as a double-double hi + lo (Neumaier) and their
/// count. An infinite sample makes hi non-finite.
template <class Acc>
struct BlockTotal {
    Acc hi = 0, lo = 0;
    std::int64_t valid = 0;
};

template <class Acc, class Derived>
BlockTotal<Acc> block_total(const Eigen::DenseBase<Derived>& data, std::int64_t first, std::int64_t count) {
    BlockTotal<Acc> t;
#if ALLAN_SIMD_X86
    if constexpr (std::is_same_v<Acc, double>) {
        const double* y = contiguous_doubles(data);
        if (y != nullptr && simd_path() != SimdPath::portable) {
            std::int64_t nans = 0;
            simd::valid_sum_avx2(y + first, count, t.hi, t.lo, nans);
            t.valid = count - nans;
            return t;
        }
    }
#endif
    // The AVX2 kernel's algorithm (simd::valid_sum_avx2) lane for lane: eight running TwoSums (Knuth, TAOCP
    // vol. 2, §4.2.2), NaN adding +0, the lanes then added in the same order; so both paths give the same
    // bits, and the lanes' independent chains run at the adder's throughput, not its latency.
    constexpr int lanes = 8;
    Acc s[lanes] = {}, c[lanes] = {};
    std::int64_t valid = 0, k = first;
    const std::int64_t end = first + count;
    for (; k + lanes <= end; k += lanes)
        for (int j = 0; j < lanes; ++j) {
            const Acc y = static_cast<Acc>(data(k + j));
            const bool ok = y == y;
            const Acc v = ok ? y : Acc(0);
            const Acc sum = s[j] + v, bv = sum - s[j];
            c[j] += (s[j] - (sum - bv)) + (v - bv);
            s[j] = sum;
            valid += ok ? 1 : 0;
        }
    for (int j = 0; j < lanes; ++j) neumaier_add(t.hi, t.lo, s[j]);
    for (int j = 0; j < lanes; ++j) neumaier_add(t.hi, t.lo, c[j]);
    for (; k < end; ++k) {
        const Acc v = static_cast<Acc>(data(k));
        if (std::isnan(v)) continue;
        neumaier_add(t.hi, t.lo, v);
        ++valid;
    }
    t.valid = valid;
    return t;
}

/// The BlockTotal of each fixed block of samples_per_block samples, on the library's threads.
template <class Acc, class Derived>
std::vector<BlockTotal<Acc>> block_totals(const Eigen::DenseBase<Derived>& data) {
    const std::int64_t n = data.size(), blocks = (n + samples_per_block - 1) / samples_per_block;
    std::vector<BlockTotal<Acc>> totals(static_cast<std::size_t>(blocks));
    parallel_for(
        blocks,
        [&](std::int64_t b) {
            const std::int64_t first = b * samples_per_block;
            totals[static_cast<std::size_t>(b)] = block_total<Acc>(data, first, std::min(samples_per_block, n - first));
        },
        min_blocks_per_thread);
    return totals;
}

/// Throws for the first infinite sample, or, when there is none, for a sum beyond double's range.
template <class Derived>
[[noreturn]] void throw_non_finite_sum(const Eigen::DenseBase<Derived>& data) {
    for (Eigen::Index k = 0; k < data.size(); ++k)
        if (std::isinf(static_cast<double>(data(k))))
            throw_invalid_argument("sample " + std::to_string(k) + " (0-based) is infinite");
    throw_invalid_argument("the sum of the samples overflows: the data are too large for double arithmetic; rescale them");
}

/// One block of the cumulative sum: out[k] = off_hi + (off_lo + L_{k+1}) for k < count, with L the
/// block-local running total of y_{first+j} − mean (NaN samples adding nothing), compensated (Neumaier)
/// every four samples, whose final value is returned as total_hi + total_lo. With a zero offset, out
/// holds L itself, and adding the offset later gives the same bits (cumulative_sum's parallel passes).
template <class Acc, class Derived>
void cumulative_block(const Eigen::DenseBase<Derived>& y, std::int64_t first, std::int64_t count, Acc mean, Acc off_hi,
                      Acc off_lo, Acc* out, Acc& total_hi, Acc& total_lo) {
#if ALLAN_SIMD_X86
    if constexpr (std::is_same_v<Acc, double>) {
        const double* data = contiguous_doubles(y);
        if (data != nullptr && simd_path() != SimdPath::portable) {
            simd::cumulative_block_avx2(data + first, count, mean, off_hi, off_lo, out, total_hi, total_lo);
            return;
        }
    }
#endif
    auto centred = [&](std::int64_t k) {
        const Acc v = static_cast<Acc>(y(first + k));
        return std::isnan(v) ? Acc(0) : v - mean;
    };
    Acc hi = 0, lo = 0;
    std::int64_t k = 0;
    for (; k + 4 <= count; k += 4) {
        const Acc p1 = centred(k), p2 = p1 + centred(k + 1), p3 = p2 + centred(k + 2), p4 = p3 + centred(k + 3);
        out[k] = off_hi + (off_lo + (hi + (lo + p1)));
        out[k + 1] = off_hi + (off_lo + (hi + (lo + p2)));
        out[k + 2] = off_hi + (off_lo + (hi + (lo + p3)));
        out[k + 3] = off_hi + (off_lo + (hi + (lo + p4)));
        neumaier_add(hi, lo, p4);  // the running total, compensated
    }
    // The last count % 4 samples; the bound of 3 tells GCC so (at -O3 it otherwise warns of an overflow in
    // iterations this loop never reaches).
    for (int tail = 0; tail < 3 && k < count; ++tail, ++k) {
        neumaier_add(hi, lo, centred(k));
        out[k] = off_hi + (off_lo + (hi + lo));
    }
    total_hi = hi;
    total_lo = lo;
}

/// Work that reads the phase of rate data while the cumulative sum writes it, so that it finds the phase
/// in cache rather than in memory: begin() once block 0 is written, then block_ready(b) once blocks
/// b − 1, b and b + 1 are (the points x_{b·B} … x_{(b+2)·B}, B = samples_per_block), on whichever thread
/// wrote the last of them, and end() when every point is written.
template <class Acc>
class PhaseObserver {
public:
    virtual ~PhaseObserver() = default;
    virtual void begin(const PhaseSeries<Acc>& s) = 0;
    virtual void block_ready(std::int64_t block) = 0;
    virtual void end() = 0;
};

/// x_{k+1} = x_k + (y_k − mean), x_0 = 0, NaN samples adding nothing, in the fixed blocks of
/// block_totals: each block's local running total (compensated) from the block's offset, the centred
/// total of the blocks before it, which the block totals give exactly as Σ (hi + lo) − mean·valid (the
/// product split exactly by fma): so every block is independent, runs on any thread, and each x_k is
/// nearly exact — the same bits for any thread count.
/// With an observer (see PhaseObserver), block 0 is written first, alone.
template <class Acc, class Derived>
void cumulative_sum(const Eigen::DenseBase<Derived>& y, Acc mean, const std::vector<BlockTotal<Acc>>& totals, Acc* x,
                    const PhaseSeries<Acc>* series = nullptr, PhaseObserver<Acc>* observer = nullptr) {
    const std::int64_t n = y.size(), blocks = static_cast<std::int64_t>(totals.size());
    x[0] = 0;
    std::vector<Acc> offsets(static_cast<std::size_t>(2 * blocks));
    Acc off_hi = 0, off_lo = 0;
    for (std::int64_t b = 0; b < blocks; ++b) {
        const auto u = static_cast<std::size_t>(b);
        offsets[2 * u] = off_hi;
        offsets[2 * u + 1] = off_lo;
        const BlockTotal<Acc>& t = totals[u];
        const Acc valid = static_cast<Acc>(t.valid), product = mean * valid;
        const Acc product_error = std::fma(mean, valid, -product);  // mean·valid = product + product_error exactly
        const Acc centred = t.hi - product, back = centred - t.hi;
        const Acc centred_error = (t.hi - (centred - back)) + (-product - back);  // Knuth's TwoSum remainder
        neumaier_add(off_hi, off_lo, centred);
        off_lo += centred_error + (t.lo - product_error);
    }
    auto write_block = [&](std::int64_t b) {
        const auto u = static_cast<std::size_t>(2 * b);
        const std::int64_t first = b * samples_per_block;
        Acc total_hi, total_lo;
        cumulative_block(y, first, std::min(samples_per_block, n - first), mean, offsets[u], offsets[u + 1],
                         x + first + 1, total_hi, total_lo);
    };
    if (observer == nullptr) {
        parallel_for(blocks, write_block, min_blocks_per_thread);
        return;
    }
    // waiting[b]: how many of blocks b − 1, b, b + 1 are still to be written; whoever writes the last one
    // hands block b to the observer.
    std::vector<std::atomic<int>> waiting(static_cast<std::size_t>(blocks));
    for (std::int64_t b = 0; b < blocks; ++b)
        waiting[static_cast<std::size_t>(b)] = 1 + (b > 0 ? 1 : 0) + (b + 1 < blocks ? 1 : 0);
    auto written = [&](std::int64_t b) {
        for (std::int64_t c = std::max<std::int64_t>(b - 1, 0); c <= std::min(b + 1, blocks - 1); ++c)
            if (waiting[static_cast<std::size_t>(c)].fetch_sub(1) == 1) observer->block_ready(c);
    };
    write_block(0);
    observer->begin(*series);
    written(0);
    parallel_for(
        blocks - 1,
        [&](std::int64_t t) {
            write_block(t + 1);
            written(t + 1);
        },
        min_blocks_per_thread);
    observer->end();
}

/// Builds the working phase series from rate or phase samples at interval tau0 [s].
/// Throws invalid_argument for empty or too short data, a bad tau0, or an infinite sample.
/// `observer` (rate data only) reads the phase as it is written.
template <class Acc, class Derived>
PhaseSeries<Acc> make_phase_series(const Eigen::DenseBase<Derived>& data, double tau0, DataKind kind,
                                   const GapOptions& gaps = GapOptions::strict(), PhaseObserver<Acc>* observer = nullptr) {
    if (gaps.policy == GapPolicy::tolerant && !(gaps.min_valid > 0 && gaps.min_valid <= 1))
        throw_invalid_argument("min_valid must lie in (0, 1], got " + std::to_string(gaps.min_valid));
    if (!(std::isfinite(tau0) && tau0 > 0))
        throw_invalid_argument("tau0 must be finite and positive, got " + std::to_string(tau0) + " s");
    if (data.rows() != 1 && data.cols() != 1)
        throw_invalid_argument("the data must be a vector, got a " + std::to_string(data.rows()) + "×" +
                               std::to_string(data.cols()) + " matrix");
    const std::int64_t n = data.size();
    if (n == 0) throw_invalid_argument("the data are empty");
    const std::int64_t points = kind == DataKind::rate ? n + 1 : n;
    if (points < 3)
        throw_invalid_argument("too few samples: " + std::to_string(n) + " " + to_string(kind) +
                               " sample(s) give no Allan term (need at least " +
                               std::to_string(kind == DataKind::rate ? 2 : 3) + ")");
    if (n >= static_cast<std::int64_t>(UINT32_MAX)) throw_invalid_argument("series longer than 2^32 samples");

    PhaseSeries<Acc> s;
    s.kind = kind;
    s.samples = n;
    if (gaps.policy == GapPolicy::tolerant && kind == DataKind::rate) s.min_valid = gaps.min_valid;
    const std::vector<BlockTotal<Acc>> totals = block_totals<Acc>(data);
    CompensatedSum<Acc> sum;
    std::int64_t valid = 0;
    for (const BlockTotal<Acc>& t : totals) {
        sum.add(t.hi);
        sum.add(t.lo);
        valid += t.valid;
    }
    if (!std::isfinite(static_cast<double>(sum.value()))) throw_non_finite_sum(data);
    const Acc total = sum.value();
    s.missing = n - valid;
    if (valid == 0) throw_invalid_argument("every sample is missing (NaN)");
    // Removing the mean first makes every result independent of a constant offset (docs/design.md §2).
    const Acc mean = total / static_cast<Acc>(valid);

    s.x = WorkBuffer<Acc>(static_cast<std::size_t>(points));
    if (kind == DataKind::rate) {
        cumulative_sum(data, mean, totals, s.x.data(), &s, observer);
        s.to_variance = Acc(0.5);
        s.effective_samples = static_cast<double>(valid);
    } else {
        for (std::int64_t k = 0; k < n; ++k) {
            const Acc v = static_cast<Acc>(data(k));
            s.x[static_cast<std::size_t>(k)] = std::isnan(v) ? Acc(0) : v - mean;
        }
        s.to_variance = Acc(0.5) / (static_cast<Acc>(tau0) * static_cast<Acc>(tau0));
        s.effective_samples = static_cast<double>(valid - 1);
    }
    if (s.has_gaps()) {
        // Prefix counts of missing samples: a term's validity is then one or three comparisons.
        s.gaps_before = WorkBuffer<std::uint32_t>(static_cast<std::size_t>(n + 1));
        std::uint32_t so_far = 0;
        for (std::int64_t k = 0; k < n; ++k) {
            s.gaps_before[static_cast<std::size_t>(k)] = so_far;
            if (std::isnan(static_cast<Acc>(data(k)))) ++so_far;
        }
        s.gaps_before[static_cast<std::size_t>(n)] = so_far;
    }
    return s;
}

}  // namespace allan::detail
