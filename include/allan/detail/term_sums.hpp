#pragma once
/// @file
/// The sums of squared terms behind every statistic, on the working phase series: second and third
/// differences (Allan, Hadamard), range sums of second differences (modified Allan) and the series
/// extended by reflection (total). Each is O(N) per cluster size m, and each skips any term that touches a
/// missing sample (docs/design.md §2).

#include <allan/detail/compensated_sum.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/detail/prefix_sum.hpp>
#include <allan/detail/simd_kernels.hpp>
#include <allan/parallel.hpp>
#include <allan/simd.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <numeric>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace allan::detail {

template <class Acc>
struct TermSum {
    Acc sum = 0;         ///< Σ term²
    std::int64_t n = 0;  ///< valid terms
    /// Tolerant gap policy only: the valid samples in the union of the terms used (for the EDF); else 0.
    std::int64_t covered = 0;
};

/// The valid samples in the union of terms [first, first + length) added in ascending order of first
/// (rate data): each term adds only what lies beyond the coverage so far, so the count is O(1) per term.
template <class Acc>
class Coverage {
public:
    Coverage(const PhaseSeries<Acc>& s, std::int64_t length) : s_(s), length_(length) {}
    void add(std::int64_t first) {
        const std::int64_t from = std::max(first, end_), to = first + length_;
        if (to > from) covered_ += s_.valid_samples(from, to);
        end_ = std::max(end_, to);
    }
    std::int64_t covered() const { return covered_; }

private:
    const PhaseSeries<Acc>& s_;
    std::int64_t length_, end_ = 0, covered_ = 0;
};

/// Tolerant policy: the difference of the given order of the cluster means of m samples starting at i,
/// i + m (, i + 2m), times m (ȳ₁ − ȳ₀, or ȳ₂ − 2ȳ₁ + ȳ₀; IEEE Std 952 Annex C form of the Allan and
/// Hadamard terms); false when a cluster has too few valid samples.
template <class Acc>
bool tolerant_difference(const PhaseSeries<Acc>& s, std::int64_t i, std::int64_t m, int order, Acc& d) {
    bool ok0 = false, ok1 = false, ok2 = false;
    const Acc c0 = s.cluster_sum(i, m, ok0);
    const Acc c1 = ok0 ? s.cluster_sum(i + m, m, ok1) : Acc(0);
    if (!ok0 || !ok1) return false;
    if (order == 2) {
        d = c1 - c0;
        return true;
    }
    const Acc c2 = s.cluster_sum(i + 2 * m, m, ok2);
    d = c2 - Acc(2) * c1 + c0;
    return ok2;
}

template <class Acc>
using ConstMap = Eigen::Map<const Eigen::Matrix<Acc, Eigen::Dynamic, 1>>;

/// Σ d_i² of the d-th difference with lag m at i: x_{i+2m} − 2x_{i+m} + x_i (order 2) or
/// x_{i+3m} − 3x_{i+2m} + 3x_{i+m} − x_i (order 3), over `count` consecutive i from x, on one thread
/// with the SIMD path of simd.hpp (double only; others and the portable path use Eigen's packets).
template <class Acc>
Acc squared_differences(const Acc* x, std::int64_t m, std::int64_t count, int order) {
#if ALLAN_SIMD_X86
    if constexpr (std::is_same_v<Acc, double>) {
        const SimdPath path = simd_path();
        if (path == SimdPath::avx2) return simd::difference_squares_avx2(x, m, count, order);
        if (path == SimdPath::avx512) return simd::difference_squares_avx512(x, m, count, order);
    }
#endif
    if (order == 2) return (ConstMap<Acc>(x + 2 * m, count) - Acc(2) * ConstMap<Acc>(x + m, count) + ConstMap<Acc>(x, count)).squaredNorm();
    return (ConstMap<Acc>(x + 3 * m, count) - Acc(3) * ConstMap<Acc>(x + 2 * m, count) +
            Acc(3) * ConstMap<Acc>(x + m, count) - ConstMap<Acc>(x, count))
        .squaredNorm();
}

/// Terms per task of the long gap-free sums: a task is a fixed range of i (never a function of the
/// thread count), so a sum is bitwise the same for any count. Below eight tasks (~5e5 terms) one
/// thread does it all: starting threads costs more than it saves.
constexpr std::int64_t terms_per_task = std::int64_t(1) << 16;
constexpr std::int64_t min_tasks_per_thread = 4;

/// `sum(first, count)` over [0, count) cut into fixed tasks, on up to threads() threads; the task sums
/// are combined in task order, compensated (Neumaier).
template <class Acc, class RangeSum>
Acc sum_in_tasks(std::int64_t count, RangeSum&& sum) {
    if (count <= terms_per_task) return count > 0 ? sum(std::int64_t(0), count) : Acc(0);
    const std::int64_t tasks = (count + terms_per_task - 1) / terms_per_task;
    std::vector<Acc> partial(static_cast<std::size_t>(tasks));
    parallel_for(
        tasks,
        [&](std::int64_t t) {
            const std::int64_t first = t * terms_per_task;
            partial[static_cast<std::size_t>(t)] = sum(first, std::min(terms_per_task, count - first));
        },
        min_tasks_per_thread);
    CompensatedSum<Acc> total;
    for (const Acc& p : partial) total.add(p);
    return total.value();
}

/// squared_differences over a long range, in fixed tasks on the library's threads.
template <class Acc>
Acc squared_differences_parallel(const Acc* x, std::int64_t m, std::int64_t count, int order) {
    return sum_in_tasks<Acc>(count, [&](std::int64_t first, std::int64_t n) {
        return squared_differences(x + first, m, n, order);
    });
}

/// Sum of squared differences of the given order (2 Allan, 3 Hadamard) over i = 0, stride, 2·stride, …
/// with i + order·m <= N_x − 1, valid terms only.
template <class Acc>
TermSum<Acc> sum_differences(const PhaseSeries<Acc>& s, std::int64_t m, std::int64_t stride, int order) {
    const std::int64_t last = s.points() - 1 - order * m;  // largest first index
    TermSum<Acc> r;
    if (last < 0) return r;
    const Acc* x = s.x.data();
    if (!s.has_gaps() && stride == 1) {
        r.n = last + 1;
        r.sum = squared_differences_parallel(x, m, r.n, order);
        return r;
    }
    if (s.tolerant()) {
        Coverage<Acc> coverage(s, order * m);
        for (std::int64_t i = 0; i <= last; i += stride) {
            Acc d;
            if (!tolerant_difference(s, i, m, order, d)) continue;
            r.sum += d * d;
            ++r.n;
            coverage.add(i);
        }
        r.covered = coverage.covered();
        return r;
    }
    for (std::int64_t i = 0; i <= last; i += stride) {
        if (!s.term_valid(i, m, order * m)) continue;
        const Acc d = order == 2 ? x[i + 2 * m] - Acc(2) * x[i + m] + x[i]
                                 : x[i + 3 * m] - Acc(3) * x[i + 2 * m] + Acc(3) * x[i + m] - x[i];
        r.sum += d * d;
        ++r.n;
    }
    return r;
}

/// The block stride s of gathered_sums: the smallest power of two >= N_x/128, so that one gather of
/// every s-th block fits in L2; the m that are multiples of s run there, on series longer than 2^18
/// points (below, every window already fits in cache). 0 when no m can. A function of the length
/// alone, so that each m's sum is the same whatever else was asked with it.
inline std::int64_t gathered_stride(std::int64_t points) {
    constexpr std::int64_t min_points = std::int64_t(1) << 18, max_blocks = 128;
    if (points < min_points) return 0;
    std::int64_t s = 1;
    while (s * max_blocks < points) s *= 2;
    return s;
}

inline bool gathered(std::int64_t m, std::int64_t stride) { return stride > 0 && m >= stride && m % stride == 0; }

/// Σ of squared differences (order 2 or 3) for each m of `ms` (multiples of s): the far windows of
/// large m are too far apart for any cache, and at power-of-two distances they also collide in the
/// same cache sets. For each offset r < s (in steps of the block length), the blocks x[r + j·s …] for
/// every j are copied into one contiguous buffer (one read of the series in all), and every term of
/// those m whose first index lies in one of the blocks reads its other points from the same buffer:
/// x_{i+k·m} sits k·m/s blocks further on. Tasks are fixed groups of r, combined in order.
template <class Acc>
std::vector<Acc> gathered_sums(const Acc* x, std::int64_t points, const std::vector<std::int64_t>& ms,
                               std::int64_t s, int order) {
    constexpr std::int64_t block = 256;  // 2 KiB of doubles
    const std::int64_t step = std::min(block, s);
    const std::int64_t blocks = (points + s - 1) / s;  // j = 0 … blocks − 1
    const std::int64_t offsets = (s + step - 1) / step, offsets_per_task = 16;
    const std::int64_t tasks = (offsets + offsets_per_task - 1) / offsets_per_task;
    const std::size_t k = ms.size();
    std::vector<Acc> partial(static_cast<std::size_t>(tasks) * k, Acc(0));  // task t, m j at t·k + j
    parallel_for(
        tasks,
        [&](std::int64_t t) {
            WorkBuffer<Acc> buffer(static_cast<std::size_t>(blocks * step));
            Acc* sums = partial.data() + static_cast<std::size_t>(t) * k;
            for (std::int64_t o = t * offsets_per_task; o < std::min(offsets, (t + 1) * offsets_per_task); ++o) {
                const std::int64_t r = o * step, width = std::min(step, s - r);
                for (std::int64_t j = 0; j < blocks; ++j) {
                    const std::int64_t from = r + j * s, n = std::clamp<std::int64_t>(points - from, 0, width);
                    Acc* to = buffer.data() + j * step;
                    std::copy(x + from, x + from + n, to);
                    std::fill(to + n, to + step, Acc(0));  // never summed: only terms inside the series are
                }
                // Block by block, every m on it: its first window stays in L1, and m's farthest window
                // is the next m's middle one (octave grid).
                for (std::int64_t j = 0; j < blocks; ++j) {
                    const std::int64_t from = r + j * s;
                    for (std::size_t q = 0; q < k; ++q) {
                        const std::int64_t n = std::min(width, points - order * ms[q] - from);  // terms i < N_x − order·m
                        if (n > 0) sums[q] += squared_differences(buffer.data() + j * step, ms[q] / s * step, n, order);
                    }
                }
            }
        },
        1);
    std::vector<Acc> out(k);
    for (std::size_t q = 0; q < k; ++q) {
        CompensatedSum<Acc> total;
        for (std::int64_t t = 0; t < tasks; ++t) total.add(partial[static_cast<std::size_t>(t) * k + q]);
        out[q] = total.value();
    }
    return out;
}

/// Whether m's second differences are summed by the octave-chain kernel (simd_kernels.hpp,
/// octave_chain_squares_avx2): on the AVX2 path, every power of two, alone or in a chain, so that its
/// sum has the same bits in any list.
template <class Acc>
bool on_chain_kernel(std::int64_t m, int order) {
#if ALLAN_SIMD_X86
    return std::is_same_v<Acc, double> && order == 2 && (m & (m - 1)) == 0 && simd_path() == SimdPath::avx2;
#else
    (void)m;
    (void)order;
    return false;
#endif
}

/// For each j of `ms`, the length (<= 8) of the octave chain m_j, 2m_j, 4m_j, … on the chain kernel
/// that starts there (0 inside a chain, 1 for an m alone or off the kernel), cut from the front.
template <class Acc>
std::vector<std::size_t> octave_chains(const std::vector<std::int64_t>& ms, int order) {
    std::vector<std::size_t> length(ms.size(), 0);
    for (std::size_t j = 0; j < ms.size();) {
        std::size_t g = 1;
        if (on_chain_kernel<Acc>(ms[j], order))
            while (g < 8 && j + g < ms.size() && ms[j + g] == 2 * ms[j + g - 1]) ++g;
        length[j] = g;
        j += g;
    }
    return length;
}

/// Where the m of overlapping_sums_all are cut into groups, each a task of its own for every range of i:
/// only for a short series (fewer than eight ranges, so its windows stay in cache) and many m (every τ),
/// 16 groups of consecutive m with about equal terms, cut at chain starts. {0, ms.size()} otherwise.
inline std::vector<std::size_t> groups_of_m(const std::vector<std::int64_t>& ms, const std::vector<std::size_t>& chains,
                                            std::int64_t points, int order, std::int64_t ranges) {
    constexpr std::size_t groups = 16;
    std::vector<std::size_t> cut{0};
    if (ranges < 8 && ms.size() >= 2 * groups) {
        double total = 0;
        for (std::int64_t m : ms) total += static_cast<double>(std::max<std::int64_t>(points - order * m, 0));
        double so_far = 0;
        for (std::size_t j = 0; j < ms.size(); ++j) {
            const bool chain_start = chains[j] > 0;
            if (chain_start && j > cut.back() && so_far >= total * static_cast<double>(cut.size()) / groups) cut.push_back(j);
            so_far += static_cast<double>(std::max<std::int64_t>(points - order * ms[j], 0));
        }
    }
    cut.push_back(ms.size());
    return cut;
}

/// Adds each m's Σ of squared second differences over `count` i from x to sums, for the octave chain of
/// `length` m from m0 (only where octave_chains gave a chain).
template <class Acc>
void add_octave_chain(const Acc* x, std::int64_t m0, std::int64_t count, std::size_t length, Acc* sums) {
#if ALLAN_SIMD_X86
    if constexpr (std::is_same_v<Acc, double>) {
        simd::octave_chain_squares_avx2(x, m0, count, length, sums);
        return;
    }
#endif
    for (std::size_t q = 0; q < length; ++q) sums[q] += squared_differences(x, m0 << q, count, 2);
}

/// Overlapping sums for every m at once (no gaps). Each m alone streams the whole series from memory;
/// walking the series in short chunks and doing every m, in ascending order, on a chunk reads each
/// window x[s + k] once per chunk where the m's share it (octave grid: 2m of one m is m of the next), and
/// from L1 for the second use. The largest m go through gathered_sums. Tasks are fixed groups of
/// chunks, their sums combined in task order.
template <class Acc>
std::vector<TermSum<Acc>> overlapping_sums_all(const PhaseSeries<Acc>& s, const std::vector<std::int64_t>& ms,
                                               int order) {
    constexpr std::int64_t chunk = 1024;  // 8 KiB of doubles per window: three windows stay in L1
    constexpr std::int64_t chunks_per_task = terms_per_task / chunk;
    const Acc* x = s.x.data();
    const std::int64_t points = s.points();
    const std::int64_t stride = gathered_stride(points);
    std::vector<std::int64_t> near, far;  // the m summed in chunks, and on gathered blocks
    for (std::int64_t m : ms) (gathered(m, stride) ? far : near).push_back(m);
    const std::size_t k = near.size();
    const std::vector<std::size_t> chains = octave_chains<Acc>(near, order);
    const std::int64_t tasks = (points + terms_per_task - 1) / terms_per_task;
    const std::vector<std::size_t> groups = groups_of_m(near, chains, points, order, tasks);
    const auto group_count = static_cast<std::int64_t>(groups.size() - 1);
    std::vector<Acc> partial(static_cast<std::size_t>(tasks) * k, Acc(0));  // task t, m j at t·k + j
    parallel_for(
        tasks * group_count,
        [&](std::int64_t task) {
            const std::int64_t t = task / group_count;  // the range of i; the group of m is task % group_count
            const std::size_t from = groups[static_cast<std::size_t>(task % group_count)];
            const std::size_t to = groups[static_cast<std::size_t>(task % group_count) + 1];
            Acc* sums = partial.data() + static_cast<std::size_t>(t) * k;
            const std::int64_t task_end = std::min(points, (t + 1) * terms_per_task);
            for (std::int64_t first = t * chunks_per_task * chunk; first < task_end; first += chunk) {
                for (std::size_t j = from; j < to; j += chains[j]) {
                    // The chain's members whose terms fill the chunk go together, the others alone.
                    std::size_t full = 0;
                    while (full < chains[j] && first + chunk <= points - order * near[j + full]) ++full;
                    if (full > 0 && on_chain_kernel<Acc>(near[j], order)) add_octave_chain(x + first, near[j], chunk, full, sums + j);
                    for (std::size_t q = on_chain_kernel<Acc>(near[j], order) ? full : 0; q < chains[j]; ++q) {
                        const std::int64_t m = near[j + q], end = std::min(first + chunk, points - order * m);  // one past the last i
                        if (end <= first) continue;
                        if (on_chain_kernel<Acc>(m, order))
                            add_octave_chain(x + first, m, end - first, 1, sums + j + q);
                        else
                            sums[j + q] += squared_differences(x + first, m, end - first, order);
                    }
                }
            }
        },
        min_tasks_per_thread);
    const std::vector<Acc> far_sums = far.empty() ? std::vector<Acc>() : gathered_sums(x, points, far, stride, order);
    std::vector<TermSum<Acc>> out(ms.size());
    std::size_t next_near = 0, next_far = 0;
    for (std::size_t q = 0; q < ms.size(); ++q) {
        const std::int64_t n = std::max<std::int64_t>(points - order * ms[q], 0);
        if (gathered(ms[q], stride)) {
            out[q] = {far_sums[next_far++], n};
            continue;
        }
        CompensatedSum<Acc> total;
        for (std::int64_t t = 0; t < tasks; ++t) total.add(partial[static_cast<std::size_t>(t) * k + next_near]);
        out[q] = {total.value(), n};
        ++next_near;
    }
    return out;
}

/// Tolerant policy, modified Allan variance: term j = Σ_{i=j}^{j+m−1} m(ȳ_{i+m} − ȳ_i) over the cluster
/// means ȳ_i of m samples from i (SP 1065 eq. 15 written with cluster means), used when all m inner
/// differences are; the inner differences and a count of unusable ones are prefix-summed, so O(N) per m.
template <class Acc>
TermSum<Acc> sum_modified_tolerant(const PhaseSeries<Acc>& s, std::int64_t m) {
    TermSum<Acc> r;
    const std::int64_t inner = s.points() - 2 * m;  // i = 0 … N_x − 2m − 1
    const std::int64_t last = s.points() - 3 * m;
    if (last < 0 || inner <= 0) return r;
    WorkBuffer<Acc> d(static_cast<std::size_t>(inner));
    std::vector<std::int64_t> bad_before(static_cast<std::size_t>(inner + 1), 0);
    for (std::int64_t i = 0; i < inner; ++i) {
        Acc v = 0;
        const bool ok = tolerant_difference(s, i, m, 2, v);
        d[static_cast<std::size_t>(i)] = ok ? v : Acc(0);
        bad_before[static_cast<std::size_t>(i + 1)] = bad_before[static_cast<std::size_t>(i)] + (ok ? 0 : 1);
    }
    const PrefixSum<Acc> sums(d.data(), inner);
    Coverage<Acc> coverage(s, 3 * m);
    for (std::int64_t j = 0; j <= last; ++j) {
        if (bad_before[static_cast<std::size_t>(j + m)] != bad_before[static_cast<std::size_t>(j)]) continue;
        const Acc t = sums.range(j, j + m);
        r.sum += t * t;
        ++r.n;
        coverage.add(j);
    }
    r.covered = coverage.covered();
    return r;
}

/// Σ_{j<count} (R2 − 2R1 + R0)² for the k-th range sums of m points R_k = (hi_{j+(k+1)m} − hi_{j+km}) +
/// (lo_{j+(k+1)m} − lo_{j+km}) of a double-double prefix sum, on one thread, on the SIMD path of simd.hpp.
template <class Acc>
Acc modified_squares(const Acc* hi, const Acc* lo, std::int64_t m, std::int64_t count) {
#if ALLAN_SIMD_X86
    if constexpr (std::is_same_v<Acc, double>) {
        const SimdPath path = simd_path();
        if (path == SimdPath::avx2) return simd::modified_squares_avx2(hi, lo, m, count);
        if (path == SimdPath::avx512) return simd::modified_squares_avx512(hi, lo, m, count);
    }
#endif
    auto range_sums = [&](std::int64_t k) {
        return (ConstMap<Acc>(hi + (k + 1) * m, count) - ConstMap<Acc>(hi + k * m, count)) +
               (ConstMap<Acc>(lo + (k + 1) * m, count) - ConstMap<Acc>(lo + k * m, count));
    };
    return (range_sums(2) - Acc(2) * range_sums(1) + range_sums(0)).squaredNorm();
}

/// Modified Allan variance terms (NIST SP 1065 eq. 15): Σ_{i=j}^{j+m−1} (x_{i+2m} − 2x_{i+m} + x_i) for
/// j = 0 … N_x − 3m, each as D3 − 2·D2 + D1 of three adjacent range sums of m points.
template <class Acc>
TermSum<Acc> sum_modified(const PhaseSeries<Acc>& s, const PrefixSum<Acc>& prefix, std::int64_t m) {
    TermSum<Acc> r;
    const std::int64_t last = s.points() - 3 * m;
    if (last < 0) return r;
    if (!s.has_gaps()) {
        r.n = last + 1;
        r.sum = sum_in_tasks<Acc>(r.n, [&](std::int64_t first, std::int64_t n) {
            return modified_squares(prefix.hi() + first, prefix.lo() + first, m, n);
        });
        return r;
    }
    if (s.tolerant()) return sum_modified_tolerant(s, m);
    for (std::int64_t j = 0; j <= last; ++j) {
        if (!s.span_valid(j, 3 * m - 1)) continue;
        const Acc d1 = prefix.range(j, j + m), d2 = prefix.range(j + m, j + 2 * m), d3 = prefix.range(j + 2 * m, j + 3 * m);
        const Acc t = d3 - Acc(2) * d2 + d1;
        r.sum += t * t;
        ++r.n;
    }
    return r;
}

/// The series of the total variance (NIST SP 1065 §5.2.11): N_x − 2 points reflected about each end,
/// x*_{−j} = 2x_0 − x_j and x*_{N_x−1+j} = 2x_{N_x−1} − x_{N_x−1−j} for j = 1 … N_x − 2. Gaps are
/// reflected with the points (rate data: the missing y are mirrored; phase data: a reflected point is
/// valid when both points it is made of are).
template <class Acc>
PhaseSeries<Acc> reflect_both_ends(const PhaseSeries<Acc>& s) {
    const std::int64_t nx = s.points(), pad = nx - 2;
    PhaseSeries<Acc> e;
    e.kind = s.kind;
    e.samples = s.samples;
    e.missing = s.missing;
    e.to_variance = s.to_variance;
    e.effective_samples = s.effective_samples;
    e.min_valid = s.min_valid;
    e.x = WorkBuffer<Acc>(static_cast<std::size_t>(nx + 2 * pad));
    auto at = [&](std::int64_t k) { return s.x[static_cast<std::size_t>(k)]; };
    for (std::int64_t j = 1; j <= pad; ++j) e.x[static_cast<std::size_t>(pad - j)] = Acc(2) * at(0) - at(j);
    for (std::int64_t k = 0; k < nx; ++k) e.x[static_cast<std::size_t>(pad + k)] = at(k);
    for (std::int64_t j = 1; j <= pad; ++j)
        e.x[static_cast<std::size_t>(pad + nx - 1 + j)] = Acc(2) * at(nx - 1) - at(nx - 1 - j);
    if (!s.has_gaps()) return e;

    // missing(k): whether sample k of the original is missing (rate: y_k, k < N_x − 1; phase: x_k).
    auto missing = [&](std::int64_t k) {
        const auto u = static_cast<std::size_t>(k);
        return s.gaps_before[u + 1] != s.gaps_before[u];
    };
    const std::int64_t samples = s.kind == DataKind::rate ? nx - 1 : nx;
    const std::int64_t extended = s.kind == DataKind::rate ? e.points() - 1 : e.points();
    e.gaps_before = WorkBuffer<std::uint32_t>(static_cast<std::size_t>(extended + 1));
    std::uint32_t count = 0;
    for (std::int64_t k = 0; k < extended; ++k) {
        e.gaps_before[static_cast<std::size_t>(k)] = count;
        bool gap;
        if (s.kind == DataKind::rate) {
            // y*_{pad−j} = y_{j−1} on the left, y*_{pad+N_x−2+j} = y_{N_x−1−j} on the right.
            const std::int64_t o = k - pad;
            gap = o < 0 ? missing(-o - 1) : o < samples ? missing(o) : missing(2 * samples - 1 - o);
        } else {
            const std::int64_t o = k - pad;
            gap = o < 0 ? missing(0) || missing(-o) : o < samples ? missing(o) : missing(nx - 1) || missing(2 * (nx - 1) - o);
        }
        if (gap) ++count;
    }
    e.gaps_before[static_cast<std::size_t>(extended)] = count;
    return e;
}

/// Total variance terms: x*_{i−m} − 2x*_i + x*_{i+m} for the N_x − 2 inner points i = 1 … N_x − 2.
template <class Acc>
TermSum<Acc> sum_total(const PhaseSeries<Acc>& reflected, std::int64_t nx, std::int64_t m) {
    const std::int64_t pad = nx - 2;
    const std::int64_t first = pad + 1 - m;  // the term of i = 1 starts at x*_{1−m}
    TermSum<Acc> r;
    if (first < 0) return r;
    const Acc* x = reflected.x.data();
    if (!reflected.has_gaps()) {
        r.n = nx - 2;
        r.sum = squared_differences_parallel(x + first, m, r.n, 2);
        return r;
    }
    if (reflected.tolerant()) {
        for (std::int64_t i = first; i < first + nx - 2; ++i) {
            Acc d;
            if (!tolerant_difference(reflected, i, m, 2, d)) continue;
            r.sum += d * d;
            ++r.n;
        }
        return r;  // covered stays 0: TOTDEV's EDF takes the valid samples of the whole record
    }
    for (std::int64_t i = first; i < first + nx - 2; ++i) {
        if (!reflected.term_valid(i, m, 2 * m)) continue;
        const Acc d = x[i + 2 * m] - Acc(2) * x[i + m] + x[i];
        r.sum += d * d;
        ++r.n;
    }
    return r;
}

}  // namespace allan::detail
