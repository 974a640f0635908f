#pragma once
/// @file
/// The state behind OnlineAllan (online_allan.hpp): one linear buffer of recent phase points per level
/// (level L holds x_{k·2^L}, exact points of the phase, not averages) and, per cluster size m, the running
/// sum of its squared second differences and its lag-1 noise sums.

#include <allan/detail/compensated_sum.hpp>
#include <allan/detail/online_lag1.hpp>
#include <allan/detail/term_sums.hpp>
#include <allan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace allan::detail {

/// The recent points of one level in a linear buffer: x[k − first] is level point k (global phase index
/// k·2^L). When full, the last `history` points are moved to the front, so every kernel reads contiguous
/// memory without modulo indexing.
struct PhaseLevel {
    int depth = 0;                 ///< L
    std::int64_t history = 0;      ///< points kept across a shift: 2M, the reach of the widest term
    std::vector<double> x;         ///< phase points (NaN: a missing phase point)
    std::vector<std::int64_t> g;   ///< rate data once a sample is missing: missing samples before the point
    std::int64_t first = 0;        ///< level index of x[0]
    std::int64_t count = 0;        ///< level points so far
    std::int64_t last_nan = -1;    ///< phase data: level index of the latest missing point

    PhaseLevel(int level, std::int64_t kept, std::int64_t capacity, bool gaps)
        : depth(level), history(kept), x(static_cast<std::size_t>(capacity)) {
        if (gaps) g.assign(static_cast<std::size_t>(capacity), 0);
    }

    std::int64_t room() const { return static_cast<std::int64_t>(x.size()) - (count - first); }
    const double* at(std::int64_t k) const { return x.data() + (k - first); }
    std::int64_t gaps_at(std::int64_t k) const { return g[static_cast<std::size_t>(k - first)]; }

    /// Drops all but the last `history` points.
    void make_room() {
        const std::int64_t held = count - first, keep = std::min(history, held), drop = held - keep;
        std::memmove(x.data(), x.data() + drop, static_cast<std::size_t>(keep) * sizeof(double));
        if (!g.empty()) std::memmove(g.data(), g.data() + drop, static_cast<std::size_t>(keep) * sizeof(std::int64_t));
        first += drop;
    }

    /// Appends one point (room() > 0).
    void append(double v, std::int64_t gaps_before) {
        const auto at = static_cast<std::size_t>(count - first);
        x[at] = v;
        if (!g.empty()) g[at] = gaps_before;
        if (std::isnan(v)) last_nan = count;
        ++count;
    }

    /// Appends the parent's points k, k + 2, …, k + 2(points − 1) (room() >= points): the decimation by 2.
    void append_even(const PhaseLevel& parent, std::int64_t k, std::int64_t points) {
        const auto at = static_cast<std::size_t>(count - first);
        const double* from = parent.at(k);
        double* to = x.data() + at;
        for (std::int64_t j = 0; j < points; ++j) to[j] = from[2 * j];
        if (!g.empty()) {
            const std::int64_t* gaps = parent.g.data() + (k - parent.first);
            for (std::int64_t j = 0; j < points; ++j) g[at + static_cast<std::size_t>(j)] = gaps[2 * j];
        }
        if (parent.last_nan >= k)  // a missing phase point among them (phase data only)
            for (std::int64_t j = 0; j < points; ++j)
                if (std::isnan(to[j])) last_nan = count + j;
        count += points;
    }

    std::size_t bytes() const { return x.capacity() * sizeof(double) + g.capacity() * sizeof(std::int64_t); }
};

/// One cluster size m = 2^L·step: its terms (x_{i+2m} − 2x_{i+m} + x_i)² at i multiple of 2^L, summed,
/// and its lag-1 sums on u_j = x_{j·m}.
struct ClusterEntry {
    std::int64_t m = 0;
    std::int64_t step = 0;       ///< m / 2^L, the lag in level points
    int level = 0;
    bool on_grid = false;        ///< its variance is reported (else it serves the noise ladder only)
    std::int64_t next_term = 0;  ///< level index of the last point of the next term
    std::int64_t next_point = 0; ///< level index of the next u_j
    CompensatedSum<double> sum;
    std::int64_t n = 0;          ///< valid terms
    Lag1Ladder lag1;

    ClusterEntry(std::int64_t m_, int level_, bool on_grid_, bool phase)
        : m(m_), step(m_ >> level_), level(level_), on_grid(on_grid_), next_term(2 * (m_ >> level_)), lag1(phase) {}

    /// Whether the terms ending in [next_term, k1) touch no missing sample (docs/design.md §2's strict rule).
    bool clean(const PhaseLevel& lv, bool phase, std::int64_t k1) const {
        const std::int64_t i0 = next_term - 2 * step;
        return phase ? lv.last_nan < i0 : (lv.g.empty() || lv.gaps_at(k1 - 1) == lv.gaps_at(i0));
    }

    /// The sum of the `count` clean terms after next_term, computed by the caller (a chain kernel).
    void add_clean_sum(double s, std::int64_t count) {
        sum.add(s);
        n += count;
        next_term += count;
    }

    /// Terms whose last point lies before level index `k1` and that are not summed yet (all their points
    /// are still held).
    void add_terms(const PhaseLevel& lv, bool phase, std::int64_t k1) {
        const std::int64_t k0 = next_term;
        if (!on_grid || k1 <= k0) return;
        const std::int64_t i0 = k0 - 2 * step, count = k1 - k0;
        ALLAN_ASSERT(i0 >= lv.first);
        const double* x = lv.at(i0);
        if (clean(lv, phase, k1)) {
            sum.add(squared_differences(x, step, count, 2));
            n += count;
        } else {
            // Strict gap rule: a term is used only if no sample it touches is missing.
            double s = 0;
            for (std::int64_t j = 0; j < count; ++j) {
                const double d = x[j + 2 * step] - 2.0 * x[j + step] + x[j];
                const bool ok = phase ? !std::isnan(d) : lv.gaps_at(i0 + j + 2 * step) == lv.gaps_at(i0 + j);
                if (!ok) continue;
                s += d * d;
                ++n;
            }
            sum.add(s);
        }
        next_term = k1;
    }

    /// Decimated points gathered by the previous entry: level points first + j·step for j < count, in u.
    struct Gathered {
        const double* u = nullptr;
        std::int64_t first = 0, step = 0, count = 0;
    };

    /// The new points u_j = level points j·step into the lag-1 sums. Without gaps they are taken from
    /// `before` (the previous entry's, m/2 on the octave ladder: a short stride in the L1 cache) when it
    /// holds them, else from the level, into `out` (not before's buffer); `before` then describes them.
    /// `finite`: no NaN among the level's points from next_point on.
    void add_noise_points(const PhaseLevel& lv, bool finite, Gathered& before, std::vector<double>& out,
                          std::vector<std::int64_t>& ug, std::vector<double>& scratch) {
        const std::int64_t k = next_point;
        if (k >= lv.count) return;
        ALLAN_ASSERT(k >= lv.first);
        const std::int64_t c = (lv.count - 1 - k) / step + 1;
        const bool gaps = !lv.g.empty();
        if (step == 1) {
            lag1.add(lv.at(k), gaps ? lv.g.data() + (k - lv.first) : nullptr, c, scratch, finite);
            before = {lv.at(k), k, 1, c};
        } else {
            if (out.size() < static_cast<std::size_t>(c)) out.resize(static_cast<std::size_t>(c));
            const double* from = lv.at(k);
            std::int64_t stride = step;
            if (!gaps && before.u != nullptr && step % before.step == 0 && k >= before.first && (k - before.first) % before.step == 0) {
                from = before.u + (k - before.first) / before.step;
                stride = step / before.step;
            }
            double* u = out.data();
            for (std::int64_t j = 0; j < c; ++j) u[j] = from[j * stride];
            if (gaps) {
                if (ug.size() < static_cast<std::size_t>(c)) ug.resize(static_cast<std::size_t>(c));
                for (std::int64_t j = 0; j < c; ++j) ug[static_cast<std::size_t>(j)] = lv.gaps_at(k + j * step);
            }
            lag1.add(u, gaps ? ug.data() : nullptr, c, scratch, finite);
            before = {u, k, step, c};
        }
        next_point = k + c * step;
    }
};

}  // namespace allan::detail
