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

    /// Terms whose last point lies before level index `k1` and that are not summed yet (all their points
    /// are still held).
    void add_terms(const PhaseLevel& lv, bool phase, std::int64_t k1) {
        const std::int64_t k0 = next_term;
        if (!on_grid || k1 <= k0) return;
        const std::int64_t i0 = k0 - 2 * step, count = k1 - k0;
        ALLAN_ASSERT(i0 >= lv.first);
        const double* x = lv.at(i0);
        const bool clean = phase ? lv.last_nan < i0 : (lv.g.empty() || lv.gaps_at(k1 - 1) == lv.gaps_at(i0));
        if (clean) {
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

    /// The new points u_j = level points j·step into the lag-1 sums.
    void add_noise_points(const PhaseLevel& lv, std::vector<double>& u, std::vector<std::int64_t>& ug,
                          std::vector<double>& scratch) {
        const std::int64_t k = next_point;
        if (k >= lv.count) return;
        ALLAN_ASSERT(k >= lv.first);
        const std::int64_t c = (lv.count - 1 - k) / step + 1;
        const bool gaps = !lv.g.empty();
        if (step == 1) {
            lag1.add(lv.at(k), gaps ? lv.g.data() + (k - lv.first) : nullptr, c, scratch);
        } else {
            u.resize(static_cast<std::size_t>(c));
            if (gaps) ug.resize(static_cast<std::size_t>(c));
            const double* x = lv.at(k);
            for (std::int64_t j = 0; j < c; ++j) u[static_cast<std::size_t>(j)] = x[j * step];
            if (gaps)
                for (std::int64_t j = 0; j < c; ++j) ug[static_cast<std::size_t>(j)] = lv.gaps_at(k + j * step);
            lag1.add(u.data(), gaps ? ug.data() : nullptr, c, scratch);
        }
        next_point = k + c * step;
    }
};

}  // namespace allan::detail
