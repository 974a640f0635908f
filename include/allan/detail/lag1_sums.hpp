#pragma once
/// @file
/// The sums behind the lag-1 noise identification of a gap-free series, for many cluster sizes in one
/// chunked, threaded pass over the phase, with no allocation per m.
///
/// At cluster size m the lag-1 method works on v_k = x_{(k+1)m} − x_{km} (rate data: cluster sums) or
/// v_k = x_{km} (phase data), k < n_0, and on its differences u^(d) (n_0 − d values). The d-th difference is
/// a (d + 1)-th (rate) or d-th (phase) difference of x at stride m, so each u^(d)_k is read straight from x:
/// nothing is materialised. For each order the pass sums w = u − c (c = u_0, so that a series far from zero
/// keeps its digits): Σw, Σw², Σw_k w_{k+1}. The centred lag-1 autocorrelation of Riley & Greenhall (2004,
/// eq. 2) follows from them and the last term. Orders are computed only for the m that still need them.

#include <allan/curve.hpp>
#include <allan/detail/modified_scan.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/parallel.hpp>
#include <allan/simd.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace allan::detail {

/// Σw, Σw², Σw_k w_{k+1} of one order at one m, and what turns them into r1.
template <class Acc>
struct Lag1Sums {
    Acc sum = 0, squares = 0, lagged = 0;
    Acc last = 0;         ///< w_{n−1}
    std::int64_t n = 0;   ///< values of this order
};

/// Centred lag-1 autocorrelation from shifted sums (w_0 = 0): with μ = Σw/n,
/// Σ(w−μ)² = Σw² − μΣw and Σ_{k<n−1}(w_k−μ)(w_{k+1}−μ) = Σw_k w_{k+1} − μ(2Σw − w_0 − w_{n−1}) + (n−1)μ².
template <class Acc>
double lag1_from_sums(const Lag1Sums<Acc>& s) {
    if (s.n < 2) return 0.0;
    const Acc n = static_cast<Acc>(s.n);
    const Acc mean = s.sum / n;
    const Acc den = s.squares - mean * s.sum;
    const Acc num = s.lagged - mean * (Acc(2) * s.sum - s.last) + (n - Acc(1)) * mean * mean;
    return den > 0 ? static_cast<double>(num / den) : 0.0;
}

/// Values of the decimated series at m: n_0.
template <class Acc>
std::int64_t decimated_values(const PhaseSeries<Acc>& s, std::int64_t m) {
    return s.kind == DataKind::phase ? (s.points() - 1) / m + 1 : (s.points() - 1) / m;
}

// (−1)^i C(Q, i): the weights of a Q-th difference, Q <= 4.
inline constexpr double difference_weights[5][5] = {
    {1, 0, 0, 0, 0}, {1, -1, 0, 0, 0}, {1, -2, 1, 0, 0}, {1, -3, 3, -1, 0}, {1, -4, 6, -4, 1}};

// The Q-th difference of p at j: Σ_i (−1)^i C(Q, i) p_{j+Q−i}, for one value or four lanes.
template <int Q, class Acc, class Load>
auto difference_of_points(Load load, std::int64_t j) {
    auto v = load(j + Q).eval();
    for (int i = 1; i <= Q; ++i) v += load(j + Q - i) * static_cast<Acc>(difference_weights[Q][i]);
    return v;
}

// Σ(u−c), Σ(u−c)², Σ(u_j−c)(u_{j+1}−c) of u = the Q-th difference of the points p, for j < count (the
// lagged products for j < lagged <= count): four lanes at a time (Eigen packets), then the tail.
template <int Q, class Acc>
void add_difference_sums(const Acc* p, std::int64_t count, std::int64_t lagged, Acc c, Lag1Sums<Acc>& out) {
    using Lanes = Eigen::Array<Acc, 4, 1>;
    using One = Eigen::Array<Acc, 1, 1>;
    auto lanes = [p](std::int64_t j) { return Eigen::Map<const Lanes>(p + j); };
    auto one = [p](std::int64_t j) { return Eigen::Map<const One>(p + j); };
    Lanes sum = Lanes::Zero(), squares = Lanes::Zero(), products = Lanes::Zero();
    const std::int64_t whole = std::min(count, lagged) / 4 * 4;  // both u_j and u_{j+1} exist for j < lagged
    for (std::int64_t j = 0; j < whole; j += 4) {
        const Lanes a = difference_of_points<Q, Acc>(lanes, j) - c;
        const Lanes b = difference_of_points<Q, Acc>(lanes, j + 1) - c;
        sum += a;
        squares += a * a;
        products += a * b;
    }
    Acc s1 = sum.sum(), s2 = squares.sum(), pr = products.sum();
    for (std::int64_t j = whole; j < count; ++j) {
        const Acc a = difference_of_points<Q, Acc>(one, j)(0) - c;
        s1 += a;
        s2 += a * a;
        if (j < lagged) pr += a * (difference_of_points<Q, Acc>(one, j + 1)(0) - c);
    }
    out.sum += s1;
    out.squares += s2;
    out.lagged += pr;
}

#if ALLAN_SIMD_X86
/// The same sums on double with AVX2+FMA, q <= 4 (compiled in liballan: src/core/simd_kernels.cpp).
void add_difference_sums_avx2(int q, const double* p, std::int64_t count, std::int64_t lagged, double c,
                              Lag1Sums<double>& out);
#endif

// to[i] = from[2i] for i < (points + 1) / 2, in place when to == from (each step loads before it stores,
// and never stores beyond what it has loaded); returns the points kept.
template <class Acc>
std::int64_t keep_even_points_portable(const Acc* from, std::int64_t points, Acc* to) {
    const std::int64_t kept = (points + 1) / 2;
    for (std::int64_t i = 0; i < kept; ++i) to[i] = from[2 * i];
    return kept;
}

#if ALLAN_SIMD_X86
/// keep_even_points_portable on double with AVX2 (compiled in liballan: src/core/simd_kernels.cpp).
std::int64_t keep_even_points_avx2(const double* from, std::int64_t points, double* to);
#endif

template <class Acc>
std::int64_t keep_even_points(const Acc* from, std::int64_t points, Acc* to) {
#if ALLAN_SIMD_X86
    if constexpr (std::is_same_v<Acc, double>)
        if (simd_path() != SimdPath::portable) return keep_even_points_avx2(from, points, to);
#endif
    return keep_even_points_portable(from, points, to);
}

template <int Q, class Acc>
void add_difference_sums_dispatched(const Acc* p, std::int64_t count, std::int64_t lagged, Acc c, Lag1Sums<Acc>& out) {
#if ALLAN_SIMD_X86
    if constexpr (std::is_same_v<Acc, double>) {
        if (simd_path() != SimdPath::portable) return add_difference_sums_avx2(Q, p, count, lagged, c, out);
    }
#endif
    add_difference_sums<Q>(p, count, lagged, c, out);
}

/// The sums of the q-th difference (q <= 4) of the decimated points p (see add_difference_sums).
template <class Acc>
void add_points(int q, const Acc* p, std::int64_t count, std::int64_t lagged, Acc c, Lag1Sums<Acc>& out) {
    switch (q) {
        case 0: add_difference_sums_dispatched<0>(p, count, lagged, c, out); break;
        case 1: add_difference_sums_dispatched<1>(p, count, lagged, c, out); break;
        case 2: add_difference_sums_dispatched<2>(p, count, lagged, c, out); break;
        case 3: add_difference_sums_dispatched<3>(p, count, lagged, c, out); break;
        default: add_difference_sums_dispatched<4>(p, count, lagged, c, out); break;
    }
}

/// u^(d)_k for k in [k0, k0 + count) at m, as a lazily evaluated Eigen expression over x with stride m:
/// the q-th difference of x (q = d + 1 for rate data, d for phase data) with binomial weights.
template <class Acc>
class DifferenceAt {
public:
    DifferenceAt(const PhaseSeries<Acc>& s, std::int64_t m, int order)
        : x_(s.x.data()), m_(m), q_(order + (s.kind == DataKind::rate ? 1 : 0)) {}
    Acc at(std::int64_t k) const {
        Acc v = 0, weight = 1;
        for (int j = 0; j <= q_; ++j) {
            v += sign(j) * weight * x_[static_cast<std::size_t>((k + q_ - j) * m_)];
            weight = weight * static_cast<Acc>(q_ - j) / static_cast<Acc>(j + 1);
        }
        return v;
    }
    /// Values per block of work: the caller's buffer holds block + 8 (a block, the next value, q <= 4 more).
    static constexpr std::int64_t block = 4096;

    /// Σ(u−c), Σ(u−c)², Σ(u_k−c)(u_{k+1}−c) over k in [k0, k0 + count), the lagged one for k < k0 + lagged
    /// (lagged <= count), in blocks of `block` values through the caller's buffer `w` (block + 8 values).
    void add(std::int64_t k0, std::int64_t count, std::int64_t lagged, Acc c, Eigen::Array<Acc, Eigen::Dynamic, 1>& w,
             Lag1Sums<Acc>& out) const {
        for (std::int64_t b = 0; b < count; b += block) {
            const std::int64_t here = std::min(block, count - b);
            const std::int64_t lag_here = std::min(here, lagged - b);
            add_block(k0 + b, here, lag_here, c, w, out);
        }
    }

private:
    static Acc sign(int j) { return j % 2 == 0 ? Acc(1) : Acc(-1); }

    // One block: gathers the decimated points p_j = x_{(k0+j)m} (x itself at m = 1) and sums.
    void add_block(std::int64_t k0, std::int64_t count, std::int64_t lagged, Acc c, Eigen::Array<Acc, Eigen::Dynamic, 1>& w,
                   Lag1Sums<Acc>& out) const {
        const std::int64_t points = std::max(count, lagged + 1) + q_;
        const Acc* p = x_ + k0 * m_;
        if (m_ > 1) {
            for (std::int64_t j = 0; j < points; ++j) w[j] = p[j * m_];
            p = w.data();
        }
        add_points(q_, p, count, lagged, c, out);
    }

    const Acc* x_;
    std::int64_t m_;
    int q_;
};

/// The sums of order `order` for each m of `ms` (each with at least 2 values of that order), in one pass
/// over the phase cut into fixed chunks of 2^16 points: a value belongs to the chunk holding x_{km}, the
/// chunks' partial sums are added in chunk order, so the result does not depend on the thread count or
/// on which other m are in `ms`.
/// The pass behind lag1_sums, cut into tasks (one per chunk) that a caller may run beside its own.
template <class Acc>
class Lag1Pass {
public:
    static constexpr std::int64_t chunk = std::int64_t(1) << 14;  // 128 KiB of phase: it and its halvings stay in L2

    Lag1Pass(const PhaseSeries<Acc>& s, const std::vector<std::int64_t>& ms, int order)
        : s_(s), ms_(ms), order_(order), q_(order + (s.kind == DataKind::rate ? 1 : 0)),
          chunks_((s.points() + chunk - 1) / chunk), partial_(static_cast<std::size_t>(chunks_) * ms.size()), shift_(ms.size()) {
        for (std::size_t j = 0; j < ms.size(); ++j) shift_[j] = DifferenceAt<Acc>(s, ms[j], order).at(0);
        // The power-of-two m up to the chunk, by level L (m = 2^L): within a chunk their points are x, then
        // its even points, their even points, …, each level halved from the one before in L2; others gather.
        for (std::size_t j = 0; j < ms.size(); ++j) {
            int level = 0;
            while ((std::int64_t(1) << level) < ms[j]) ++level;
            if ((std::int64_t(1) << level) == ms[j] && ms[j] <= chunk)
                halved_.emplace_back(level, j);
            else
                gathered_.push_back(j);
        }
        std::sort(halved_.begin(), halved_.end());
    }

    std::int64_t tasks() const { return chunks_; }

    /// The values whose point x_{km} lies in chunk c.
    void run(std::int64_t c) {
        const std::int64_t first = c * chunk, end = std::min(first + chunk, s_.points());
        const Acc* x = s_.x.data();
        auto sums_at = [&](std::size_t j) -> Lag1Sums<Acc>& { return partial_[static_cast<std::size_t>(c) * ms_.size() + j]; };
        // The values of m that belong to this chunk: k0 … k1 − 1, lagged for k < n − 1.
        auto owned = [&](std::int64_t m, std::int64_t& k0, std::int64_t& count, std::int64_t& lagged) {
            const std::int64_t n = decimated_values(s_, m) - order_;
            k0 = (first + m - 1) / m;
            const std::int64_t k1 = std::min((end + m - 1) / m, n);
            count = k1 - k0;
            lagged = std::min(k1, n - 1) - k0;
            return count > 0;
        };
        Eigen::Array<Acc, Eigen::Dynamic, 1> level(chunk / 2 + 8), buffer(DifferenceAt<Acc>::block + 8);
        int built = 0;                            // the level held in `level` (0: x itself)
        std::int64_t built_points = end - first;  // its points inside the chunk
        for (const auto& [L, j] : halved_) {
            const std::int64_t m = ms_[j];
            std::int64_t k0, count, lagged;
            if (!owned(m, k0, count, lagged)) continue;
            const Acc* p = x + first;
            if (L > 0) {
                for (; built < L; ++built)  // in place from level 1 on
                    built_points = keep_even_points(built == 0 ? x + first : level.data(), built_points, level.data());
                // The points past the chunk that its last values reach (at most q + 1).
                const std::int64_t points = std::max(count, lagged + 1) + q_;
                for (std::int64_t i = built_points; i < points; ++i) level[i] = x[(k0 + i) * m];
                p = level.data();
            }
            add_points(q_, p, count, lagged, shift_[j], sums_at(j));
        }
        for (std::size_t j : gathered_) {
            std::int64_t k0, count, lagged;
            if (owned(ms_[j], k0, count, lagged))
                DifferenceAt<Acc>(s_, ms_[j], order_).add(k0, count, lagged, shift_[j], buffer, sums_at(j));
        }
    }

    /// The chunks' partial sums added in chunk order, with each m's count and last value.
    std::vector<Lag1Sums<Acc>> sums() const {
        std::vector<Lag1Sums<Acc>> out(ms_.size());
        for (std::size_t j = 0; j < ms_.size(); ++j) {
            Lag1Sums<Acc>& o = out[j];
            for (std::int64_t c = 0; c < chunks_; ++c) {
                const Lag1Sums<Acc>& p = partial_[static_cast<std::size_t>(c) * ms_.size() + j];
                o.sum += p.sum, o.squares += p.squares, o.lagged += p.lagged;
            }
            o.n = decimated_values(s_, ms_[j]) - order_;
            o.last = o.n > 0 ? DifferenceAt<Acc>(s_, ms_[j], order_).at(o.n - 1) - shift_[j] : Acc(0);
        }
        return out;
    }

private:
    const PhaseSeries<Acc>& s_;
    std::vector<std::int64_t> ms_;
    int order_, q_;
    std::int64_t chunks_;
    std::vector<Lag1Sums<Acc>> partial_;
    std::vector<Acc> shift_;
    std::vector<std::pair<int, std::size_t>> halved_;
    std::vector<std::size_t> gathered_;
};

/// The order-0 sums of the power-of-two m up to Lag1Pass's chunk (the ones it halves) with at least
/// `min_values` values, computed while make_phase_series writes the phase of gap-free rate data
/// (PhaseObserver): each chunk as soon as the points it reads are written, still in cache, instead of in a
/// later pass that reads the whole phase from memory again. The same Lag1Pass, so the same bits as
/// lag1_sums(s, cluster_sizes(), 0). On double, each chunk's moments too, for the block lower bound of the
/// modified sums at the multiples of the chunk (modified_scan.hpp), which settles B1's white-FM verdicts
/// at the largest m without their scans.
template <class Acc>
class Lag1WhileSumming : public PhaseObserver<Acc> {
public:
    Lag1WhileSumming(std::vector<std::int64_t> candidates, std::int64_t min_values)
        : candidates_(std::move(candidates)), min_values_(min_values) {}

    void begin(const PhaseSeries<Acc>& s) override {
        if (s.has_gaps() || s.kind != DataKind::rate) return;
        for (std::int64_t m : candidates_)
            if (m >= 1 && m <= Lag1Pass<Acc>::chunk && (m & (m - 1)) == 0 && decimated_values(s, m) >= min_values_)
                ms_.push_back(m);
        std::sort(ms_.begin(), ms_.end());
        ms_.erase(std::unique(ms_.begin(), ms_.end()), ms_.end());
        blocks_ = (s.samples + samples_per_block - 1) / samples_per_block;
        if (ms_.empty()) return;
        pass_.emplace(s, ms_, 0);
        series_ = &s;
        if constexpr (std::is_same_v<Acc, double>) moments_.resize(static_cast<std::size_t>(pass_->tasks()));
    }
    // Block b's chunks read points up to 2·chunk past the block, which block b + 1 holds.
    void block_ready(std::int64_t block) override {
        if (!pass_) return;
        constexpr std::int64_t per_block = samples_per_block / Lag1Pass<Acc>::chunk;
        const std::int64_t end = block + 1 == blocks_ ? pass_->tasks() : std::min((block + 1) * per_block, pass_->tasks());
        for (std::int64_t c = block * per_block; c < end; ++c) {
            pass_->run(c);
            if constexpr (std::is_same_v<Acc, double>) {
                constexpr std::int64_t chunk = Lag1Pass<Acc>::chunk;
                const std::int64_t first = c * chunk;
                moments_[static_cast<std::size_t>(c)] =
                    phase_chunk_moments(series_->x.data() + first, std::min(chunk, series_->points() - first), chunk - 1);
            }
        }
    }
    void end() override {
        if (!pass_) return;
        sums_ = pass_->sums();
        if constexpr (std::is_same_v<Acc, double>)
            bound_ = std::make_shared<const ModifiedSumLowerBound>(series_->points(), Lag1Pass<Acc>::chunk, moments_);
        pass_.reset();  // it and series_ refer to the series, which is about to move
        series_ = nullptr;
    }
    /// The m computed (empty for phase data or a series with gaps) and their sums.
    const std::vector<std::int64_t>& cluster_sizes() const { return ms_; }
    const std::vector<Lag1Sums<Acc>>& sums() const { return sums_; }
    /// The block lower bound of the modified sums at the multiples of Lag1Pass's chunk (double only; else null).
    const std::shared_ptr<const ModifiedSumLowerBound>& modified_bound() const { return bound_; }

private:
    static_assert(samples_per_block % Lag1Pass<Acc>::chunk == 0 && samples_per_block >= 2 * Lag1Pass<Acc>::chunk);
    std::vector<std::int64_t> candidates_, ms_;
    std::int64_t min_values_, blocks_ = 0;
    std::optional<Lag1Pass<Acc>> pass_;
    const PhaseSeries<Acc>* series_ = nullptr;
    std::vector<Lag1Sums<Acc>> sums_;
    std::vector<PhaseChunkMoments> moments_;
    std::shared_ptr<const ModifiedSumLowerBound> bound_;
};

/// The sums of order `order` for each m of `ms` (each with at least 2 values of that order), in one pass
/// over the phase cut into fixed chunks: a value belongs to the chunk holding x_{km}, the chunks' partial
/// sums are added in chunk order, so the result does not depend on the thread count or on which other m
/// are in `ms`.
template <class Acc>
std::vector<Lag1Sums<Acc>> lag1_sums(const PhaseSeries<Acc>& s, const std::vector<std::int64_t>& ms, int order) {
    Lag1Pass<Acc> pass(s, ms, order);
    parallel_for(pass.tasks(), [&](std::int64_t c) { pass.run(c); }, 2);
    return pass.sums();
}

}  // namespace allan::detail
