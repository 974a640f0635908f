#pragma once
/// @file
/// Online sums for the lag-1 noise identification (Riley & Greenhall 2004; noise_id.hpp): for one cluster
/// size m, the decimated series u_j = x_{j·m} of the phase arrives one point at a time, and for each
/// difference order the running Σw, Σw², Σw_k·w_{k+1} (and the pair sums that the ends need) are kept, so
/// that r1 = Σ(w_k − w̄)(w_{k+1} − w̄)/Σ(w_k − w̄)² is known at any time with exactly the definition of
/// noise_id.hpp's lag1_autocorrelation: the mean over the valid values, the numerator over valid pairs.
/// A NaN marks an invalid value (a term that touches a missing sample, docs/design.md §2), as the masked series do.

#include <allan/detail/compensated_sum.hpp>
#include <allan/detail/online_kernels.hpp>
#include <allan/error.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace allan::detail {

/// Whether p[0 … n) holds no NaN or infinity: one vectorised sum (x·0 is 0 for a finite x, NaN otherwise),
/// where Eigen's allFinite tests element by element.
inline bool all_finite(const double* p, std::int64_t n) {
    return !std::isnan((Eigen::Map<const Eigen::ArrayXd>(p, static_cast<Eigen::Index>(n)) * 0.0).sum());
}

/// Σv, Σv², Σ v_k v_{k+1} of a block of values v = w − shift (no NaN), vectorised over four lanes.
struct BlockSums {
    double sum = 0, squares = 0, products = 0;
};

inline BlockSums block_sums(const double* w, std::int64_t count, double shift) {
    using Lanes = Eigen::Array<double, 4, 1>;
    Lanes s = Lanes::Zero(), s2 = Lanes::Zero(), sp = Lanes::Zero();
    std::int64_t k = 0;
    for (; k + 5 <= count; k += 4) {
        const Lanes a = Eigen::Map<const Lanes>(w + k) - shift;
        const Lanes b = Eigen::Map<const Lanes>(w + k + 1) - shift;
        s += a;
        s2 += a * a;
        sp += a * b;
    }
    BlockSums r{s.sum(), s2.sum(), sp.sum()};
    for (; k < count; ++k) {
        const double a = w[k] - shift;
        r.sum += a;
        r.squares += a * a;
        if (k + 1 < count) r.products += a * (w[k + 1] - shift);
    }
    return r;
}

/// The running sums of one series w (values shifted by the first valid one, so that a large mean does not
/// cancel the variance away).
class StreamLag1Sums {
public:
    /// One value; NaN = invalid (it also breaks the pair with its neighbours).
    void add(double w) {
        if (std::isnan(w)) {
            prev_ok_ = false;
            return;
        }
        if (!started_) start(w);
        const double v = w - shift_;
        ++n_;
        sum_.add(v);
        squares_.add(v * v);
        if (prev_ok_) {
            ++pairs_;
            products_.add(prev_ * v);
            firsts_.add(prev_);
            seconds_.add(v);
        }
        prev_ = v;
        prev_ok_ = true;
    }

    /// `count` consecutive valid values (no NaN).
    void add_valid(const double* w, std::int64_t count) {
        if (count <= 0) return;
        if (!started_) start(w[0]);
        const BlockSums b = block_sums(w, count, shift_);
        const double first = w[0] - shift_, last = w[count - 1] - shift_;
        n_ += count;
        sum_.add(b.sum);
        squares_.add(b.squares);
        // Pairs inside the block, and the one that joins it to the value before when that was valid.
        double products = b.products, firsts = b.sum - last, seconds = b.sum - first;
        std::int64_t pairs = count - 1;
        if (prev_ok_) {
            products += prev_ * first;
            firsts += prev_;
            seconds += first;
            ++pairs;
        }
        products_.add(products);
        firsts_.add(firsts);
        seconds_.add(seconds);
        pairs_ += pairs;
        prev_ = last;
        prev_ok_ = true;
    }

    /// A run of `count` valid values that follows a valid one, given by its sums of v = w − shift(), with
    /// `products` including the pair that joins it to the value before, and its last v.
    void add_run(std::int64_t count, double sum, double squares, double products, double last) {
        ALLAN_ASSERT(started_ && prev_ok_);
        n_ += count;
        sum_.add(sum);
        squares_.add(squares);
        products_.add(products);
        firsts_.add(sum - last + prev_);
        seconds_.add(sum);
        pairs_ += count;
        prev_ = last;
    }

    std::int64_t valid() const { return n_; }
    bool started() const { return started_; }
    double shift() const { return shift_; }

    /// r1 as noise_id.hpp's lag1_autocorrelation computes it (0 when the series has no spread).
    double lag1() const {
        if (n_ == 0) return 0.0;
        const double s = sum_.value(), mean = s / static_cast<double>(n_);
        const double den = squares_.value() - mean * s;
        const double num = products_.value() - mean * (firsts_.value() + seconds_.value()) +
                           static_cast<double>(pairs_) * mean * mean;
        return den > 0 ? num / den : 0.0;
    }

private:
    void start(double w) {
        started_ = true;
        shift_ = w;
    }

    bool started_ = false, prev_ok_ = false;
    double shift_ = 0, prev_ = 0;
    std::int64_t n_ = 0, pairs_ = 0;
    CompensatedSum<double> sum_, squares_, products_, firsts_, seconds_;
};

/// The three series the lag-1 method may difference at one m: rate data v = Δu (cluster sums), Δv, Δ²v;
/// phase data u, Δu, Δ²u. Fed with the decimated phase points u_j in order, in blocks.
class Lag1Ladder {
public:
    explicit Lag1Ladder(bool phase) : lowest_(phase ? 0 : 1) {}

    /// The next `count` points u (NaN: a missing phase point) and, for rate data with gaps, the count of
    /// missing samples before each (`gaps`, nullptr when none is missing): v_j = u_{j+1} − u_j is invalid
    /// when a sample between them is. `scratch` is reused working memory. `finite`: the caller knows that
    /// u has no NaN (else it is checked).
    void add(const double* u, const std::int64_t* gaps, std::int64_t count, std::vector<double>& scratch, bool finite = false) {
        constexpr std::int64_t head = 4;  // points before the first one whose differences all lie in u
        if (gaps == nullptr && count > 2 * head && (finite || all_finite(u, count))) {
            add_general(u, nullptr, head, scratch);
            add_clean(u, head, count);
            return;
        }
        add_general(u, gaps, count, scratch);
    }

    /// Points u fed so far. (Gap counts held from before the first gap are zero, as they should be.)
    std::int64_t points() const { return points_; }
    /// The series differenced k times from the lowest (k = 0: v for rate data, u for phase data).
    const StreamLag1Sums& series(int k) const { return series_[k]; }

private:
    // u[from … count) with no NaN, after `from` >= 4 points of the same block went through add_general (so
    // that every series has a valid value before): the differences and their sums in one vectorised pass.
    void add_clean(const double* u, std::int64_t from, std::int64_t count) {
        double shift[3];
        for (int k = 0; k < 3; ++k) shift[k] = series_[k].shift();
        Lag1Block b;
        lag1_block_sums(u, from, count, lowest_, shift, b);
        // The last value of each series, computed as the kernel computes it.
        const double* e = u + count - 1;
        const double d10 = e[0] - e[-1], d11 = e[-1] - e[-2], d12 = e[-2] - e[-3];
        const double d20 = d10 - d11, d21 = d11 - d12;
        const double last[3] = {lowest_ == 0 ? e[0] : d10, lowest_ == 0 ? d10 : d20, lowest_ == 0 ? d20 : d20 - d21};
        for (int k = 0; k < 3; ++k) series_[k].add_run(count - from, b.sum[k], b.squares[k], b.products[k], last[k] - shift[k]);
        for (std::int64_t p = 0; p < 3; ++p) last_[p] = u[count - 3 + p], last_gaps_[p] = 0;
        held_ = 3;
        points_ += count - from;
    }

    void add_general(const double* u, const std::int64_t* gaps, std::int64_t count, std::vector<double>& scratch) {
        if (count <= 0) return;
        const std::int64_t h = held_, len = h + count;
        if (scratch.size() < static_cast<std::size_t>(4 * len)) scratch.resize(static_cast<std::size_t>(4 * len));
        double* d[4] = {scratch.data(), scratch.data() + len, scratch.data() + 2 * len, scratch.data() + 3 * len};
        for (std::int64_t p = 0; p < h; ++p) d[0][p] = last_[p];
        for (std::int64_t p = 0; p < count; ++p) d[0][h + p] = u[p];
        bool any_nan = false;
        const int highest = lowest_ + 2;
        for (int q = 1; q <= highest; ++q) {
            const double* below = d[q - 1];
            double* out = d[q];
            for (std::int64_t p = q; p < len; ++p) out[p] = below[p] - below[p - 1];
        }
        if (gaps != nullptr) {
            // A cluster sum across a missing sample is invalid, and so is every difference that uses it.
            for (std::int64_t p = 1; p < len; ++p) {
                const std::int64_t g1 = p < h ? last_gaps_[p] : gaps[p - h];
                const std::int64_t g0 = p - 1 < h ? last_gaps_[p - 1] : gaps[p - 1 - h];
                if (g1 != g0) any_nan = true, d[1][p] = std::nan("");
            }
            if (any_nan) {
                for (int q = 2; q <= highest; ++q)
                    for (std::int64_t p = q; p < len; ++p) d[q][p] = d[q - 1][p] - d[q - 1][p - 1];
            }
        }
        for (int k = 0; k < 3; ++k) {
            const int q = lowest_ + k;
            const std::int64_t from = std::max<std::int64_t>(h, q);
            if (from >= len) continue;
            const double* w = d[q] + from;
            const std::int64_t c = len - from;
            if (gaps == nullptr && !any_nan && all_finite(w, c))
                series_[k].add_valid(w, c);
            else
                for (std::int64_t p = 0; p < c; ++p) series_[k].add(w[p]);
        }
        // Keep the last three points (and their gap counts) for the differences of the next block.
        const std::int64_t keep = std::min<std::int64_t>(len, 3);
        double kept[3];
        std::int64_t kept_gaps[3] = {0, 0, 0};
        for (std::int64_t p = 0; p < keep; ++p) {
            const std::int64_t at = len - keep + p;
            kept[p] = d[0][at];
            if (gaps != nullptr) kept_gaps[p] = at < h ? last_gaps_[at] : gaps[at - h];
        }
        for (std::int64_t p = 0; p < keep; ++p) last_[p] = kept[p], last_gaps_[p] = kept_gaps[p];
        held_ = keep;
        points_ += count;
    }

    int lowest_;
    std::int64_t held_ = 0, points_ = 0;
    double last_[3] = {0, 0, 0};
    std::int64_t last_gaps_[3] = {0, 0, 0};
    StreamLag1Sums series_[3];
};

}  // namespace allan::detail
