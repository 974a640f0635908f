#pragma once
/// @file
/// Streaming overlapping Allan variance in bounded memory: push samples one at a time or in blocks, ask
/// for the curve at any time. For a receiver or an IMU that logs for days.
///
/// Exact part, m <= M (the exact limit, default 4096): the fully overlapping AVAR (NIST SP 1065 eq. 11)
/// from a buffer of the last 2M phase points, equal to overlapping_avar() on the whole series to rounding
/// (1e-9 relative). Phase = compensated running sum of (y − y_first), y_first the first valid sample:
/// AVAR does not depend on a constant rate offset, and the subtraction keeps the phase small.
///
/// Above M, a multi-resolution estimate: level L keeps the phase decimated by 2^L (x_{k·2^L}, exact points,
/// not averages) in its own buffer of 2M points; a cluster size m = 2^L·m' with m' <= M sums the terms
/// (x_{i+2m} − 2x_{i+m} + x_i)² at i = 0, 2^L, 2·2^L, … only (stride s = 2^L, L minimal). Each such term
/// has the expectation of every overlapping term, so the estimate is unbiased; it uses 1 + ⌊(N_x − 1 − 2m)/s⌋
/// terms (n of the point), and its EDF is Greenhall & Riley's with stride factor m/s (edf_greenhall_strided).
/// An m of the grid above M that no level can hold (not a multiple of 2^L with m/2^L <= M: e.g. 10^6 on a
/// decade grid with M = 4096, 10^6 = 2^6·15625) is left out of a generated grid; an explicit list with such
/// an m is refused at construction (or, with TauGrid::skip_out_of_range(), lists it in Curve::skipped).
///
/// Missing samples (NaN), the strict rule of docs/design.md §2: a term is summed only if no sample it touches is
/// missing (rate data: none of the y between its end points; phase data: its three points), and the lag-1
/// series mask their values alike. The EDF counts all N_x phase points, as overlapping_avar's strict rule does.
///
/// Noise type α for the intervals (noise_id.hpp): the lag-1 autocorrelation method on u_j = x_{j·m}
/// (phase data) or the cluster sums u_{j+1} − u_j (rate data), and their first and second differences,
/// from running sums (detail/online_lag1.hpp), so that where it applies (>= 30 valid points) α equals
/// identify_noise(data, m) on the whole series, the FM floor included (the ladder m = 1, 2, 4, … is summed
/// for it). Where it does not (the largest τ), the B1 ratio of the in-memory method would need the whole
/// series: instead α is carried from the largest power of two m with 30 points (method `carried`); white
/// FM when there is none.
///
/// Memory: level 0's buffer holds 2M + 4·B_0 doubles (B_0 = 16384), level L >= 1's 2M + max(6M, B_0/2^L, 64),
/// so that the last 2M points are moved down once per 4 blocks (per 3 histories above); as many int64 gap
/// counts once a rate sample is missing. For the 1 + ⌈log2(N_x / 2M)⌉ levels, plus about 400 bytes per
/// cluster size: M = 4096, N = 2^40 samples (28 levels) takes about 8 MB (16 MB with gaps). memory_bytes()
/// says what the object holds.
///
/// Speed: per block, the phase is one compensated cumulative sum; the cluster sizes of a level that form
/// doubling runs (m, 2m, 4m, …) sum their terms in one pass per run (detail/online_kernels.hpp: G sizes
/// read G + 2 streams, not 3G); the lag-1 sums of each m come from one fused pass over its decimated
/// points, each ladder rung decimating the one below it. Runtime-dispatched as simd.hpp says.
///
/// Results do not depend on how the samples are cut into pushes: samples are processed in fixed blocks of
/// B_0, counted from the first, and curve() completes a copy of the state with the pending samples.

#include <allan/confidence.hpp>
#include <allan/curve.hpp>
#include <allan/detail/curve_start.hpp>
#include <allan/detail/online_levels.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/edf.hpp>
#include <allan/error.hpp>
#include <allan/noise_id.hpp>
#include <allan/tau_grid.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace allan {

class OnlineAllan {
public:
    static constexpr std::int64_t default_exact_limit = 4096;
    /// Samples processed together; pushes are cut into blocks of this size, counted from the first sample.
    static constexpr std::int64_t block_samples = 16384;
    /// Level 0 holds this many blocks beyond its history, so that the history is moved down once per
    /// four blocks (levels above hold three histories beyond theirs).
    static constexpr std::int64_t level0_blocks = 4;

    /// @param tau0         sample interval [s], finite and > 0.
    /// @param kind         rate samples (data unit u) or phase samples (s), as overlapping_avar.
    /// @param grid         the cluster sizes (octave by default); see the file comment for m above the limit.
    /// @param exact_limit  M: every m <= M is exact; M >= 1.
    /// @param intervals    noise identification, EDF and chi-square bounds (IntervalOptions::none() skips them).
    /// @throws invalid_argument for a bad tau0, M, confidence or α, or an explicit m no level can hold.
    explicit OnlineAllan(double tau0, DataKind kind = DataKind::rate, const TauGrid& grid = TauGrid::octave(),
                         std::int64_t exact_limit = default_exact_limit, const IntervalOptions& intervals = {})
        : tau0_(tau0), kind_(kind), grid_(grid), limit_(exact_limit), intervals_(intervals) {
        if (!(std::isfinite(tau0) && tau0 > 0))
            detail::throw_invalid_argument("tau0 must be finite and positive, got " + std::to_string(tau0) + " s");
        if (exact_limit < 1 || exact_limit > (std::int64_t(1) << 26))
            detail::throw_invalid_argument("the exact limit M must lie in [1, 2^26], got " + std::to_string(exact_limit));
        if (intervals.compute && !(intervals.confidence > 0 && intervals.confidence < 1))
            detail::throw_invalid_argument("the confidence must lie in (0, 1), got " + std::to_string(intervals.confidence));
        if (intervals.compute && intervals.alpha_given && (intervals.alpha < -2 || intervals.alpha > 2))
            detail::throw_invalid_argument("alpha must be one of 2, 1, 0, -1, -2, got " + std::to_string(intervals.alpha));
        history_ = 2 * limit_;
        levels_.emplace_back(0, history_, history_ + level0_blocks * block_samples, false);
        if (kind_ == DataKind::rate) levels_[0].append(0.0, 0);  // x_0 = 0 (docs/design.md §2)
        if (grid_.is_explicit()) {
            for (std::int64_t m : grid_.cluster_sizes(0)) {
                const int level = level_of(m);
                if (level < 0) {
                    if (!grid_.skips_out_of_range())
                        detail::throw_invalid_argument(
                            "cluster size m = " + std::to_string(m) + " cannot be streamed with the exact limit M = " +
                            std::to_string(limit_) + ": above M it must be 2^L·m' with m' <= M");
                    unheld_.push_back(m);
                    continue;
                }
                wait(m, level, true, false);
            }
        }
        staged_.reserve(static_cast<std::size_t>(block_samples));
    }

    /// One sample (NaN: missing).
    void push(double sample) {
        if (std::isinf(sample))
            detail::throw_invalid_argument("sample " + std::to_string(samples()) + " (0-based) is infinite");
        staged_.push_back(sample);
        if (staged_.size() == static_cast<std::size_t>(block_samples)) {
            commit(staged_.data(), block_samples);
            staged_.clear();
        }
    }

    /// `count` samples in order (NaN: missing). @throws invalid_argument for an infinite sample: nothing of
    /// that push is kept.
    void push(const double* samples, std::size_t count) {
        const bool finite = detail::all_finite(samples, static_cast<std::int64_t>(count));
        if (!finite)
            for (std::size_t j = 0; j < count; ++j)
                if (std::isinf(samples[j]))
                    detail::throw_invalid_argument("sample " + std::to_string(samples_ + static_cast<std::int64_t>(staged_.size() + j)) +
                                                   " (0-based) is infinite");
        std::size_t k = 0;
        while (k < count) {
            if (staged_.empty() && count - k >= static_cast<std::size_t>(block_samples)) {
                commit(samples + k, block_samples, finite);
                k += static_cast<std::size_t>(block_samples);
                continue;
            }
            const std::size_t take = std::min(count - k, static_cast<std::size_t>(block_samples) - staged_.size());
            staged_.insert(staged_.end(), samples + k, samples + k + take);
            k += take;
            if (staged_.size() == static_cast<std::size_t>(block_samples)) {
                commit(staged_.data(), block_samples);
                staged_.clear();
            }
        }
    }

    /// A block of samples from any Eigen vector expression (float data are converted to double).
    template <class Derived>
    void push(const Eigen::DenseBase<Derived>& block) {
        if constexpr (std::is_same_v<typename Derived::Scalar, double> && (Derived::Flags & Eigen::DirectAccessBit) != 0 &&
                      Derived::InnerStrideAtCompileTime == 1 && Derived::IsVectorAtCompileTime) {
            push(block.derived().data(), static_cast<std::size_t>(block.size()));
            return;
        }
        constexpr Eigen::Index piece = 4096;
        Eigen::VectorXd buffer;
        for (Eigen::Index b = 0; b < block.size(); b += piece) {
            const Eigen::Index n = std::min(piece, block.size() - b);
            buffer = block.derived().reshaped().segment(b, n).template cast<double>();
            push(buffer.data(), static_cast<std::size_t>(n));
        }
    }

    /// The overlapping Allan deviation curve of everything pushed so far (stat oadev), with intervals as
    /// asked. @throws invalid_argument with fewer than 3 phase points, no valid sample, no m with a valid
    /// term, or (explicit grid, not skipping) a listed m without a term yet.
    Curve curve() const {
        OnlineAllan done = *this;
        done.finish();
        return done.assemble();
    }

    std::int64_t samples() const { return samples_ + static_cast<std::int64_t>(staged_.size()); }
    std::int64_t exact_limit() const { return limit_; }
    /// The level that holds m (0: exact; L: stride 2^L), or −1 when none can.
    int level_of(std::int64_t m) const {
        for (int level = 0; level < 62; ++level) {
            if (m % (std::int64_t(1) << level) != 0) return -1;
            if ((m >> level) <= limit_) return level;
        }
        return -1;
    }
    /// Bytes of state held now (buffers, sums, staging), a bound on what the object adds to resident memory.
    std::size_t memory_bytes() const {
        std::size_t bytes = sizeof(*this) + staged_.capacity() * sizeof(double) +
                            (scratch_.capacity() + u_[0].capacity() + u_[1].capacity()) * sizeof(double) + ug_.capacity() * sizeof(std::int64_t);
        for (const detail::PhaseLevel& lv : levels_) bytes += lv.bytes() + sizeof(lv);
        for (const auto& entries : entries_) bytes += entries.capacity() * sizeof(detail::ClusterEntry);
        for (const auto& w : waiting_) bytes += w.size() * 64;
        return bytes;
    }

private:
    struct Candidate {
        bool on_grid = false;
        bool rung = false;
    };

    void wait(std::int64_t m, int level, bool on_grid, bool rung) {
        if (static_cast<std::size_t>(level) >= waiting_.size()) waiting_.resize(static_cast<std::size_t>(level) + 1);
        Candidate& c = waiting_[static_cast<std::size_t>(level)][m];
        c.on_grid = c.on_grid || on_grid;
        c.rung = c.rung || rung;
    }

    // The grid's m and the ladder's powers of two up to `bound` (the largest m with a term), queued at
    // their levels; the generated grids are enumerated with doubling bounds, so O(1) per m overall.
    void enumerate(std::int64_t bound) {
        if (bound <= enumerated_) return;
        const std::int64_t upto = std::max(bound, 2 * enumerated_);
        if (grid_.kind() == TauGrid::Kind::all) {
            // Only the m a level can hold: m' = 1 … M at each level L (not every m up to the bound).
            for (int level = 0; level < 62 && (std::int64_t(1) << level) <= upto; ++level)
                for (std::int64_t step = 1; step <= limit_; ++step) {
                    const std::int64_t m = step << level;
                    if (m > upto) break;
                    if (m > enumerated_ && level_of(m) == level) wait(m, level, true, false);
                }
        } else if (!grid_.is_explicit()) {
            for (std::int64_t m : grid_.cluster_sizes(upto))
                if (m > enumerated_) {
                    const int level = level_of(m);
                    if (level >= 0) wait(m, level, true, false);
                }
        }
        for (std::int64_t m = 1; m <= upto; m *= 2)
            if (m > enumerated_) wait(m, level_of(m), false, true);
        enumerated_ = upto;
    }

    // One block of samples, starting at a multiple of block_samples (or the pending tail, by finish()).
    // `known_finite`: the caller checked that y has no NaN.
    void commit(const double* y, std::int64_t count, bool known_finite = false) {
        detail::PhaseLevel& lv = levels_[0];
        if (lv.room() < count) lv.make_room();
        const bool finite = known_finite || detail::all_finite(y, count);  // else NaN only (push checked)
        const std::int64_t from = lv.count;
        if (kind_ == DataKind::rate)
            append_rate(lv, y, count, finite);
        else
            append_phase(lv, y, count);
        samples_ += count;
        enumerate((lv.count - 1) / 2);
        process(0, from);
    }

    void start_gaps() {
        gaps_ = true;
        for (detail::PhaseLevel& lv : levels_) lv.g.assign(lv.x.size(), 0);
    }

    // x_{k+1} = x_k + (y_k − y_first): the block's compensated running total plus the total before it
    // (compensated), as phase_series.hpp's cumulative_sum does it in memory.
    void append_rate(detail::PhaseLevel& lv, const double* y, std::int64_t count, bool finite) {
        double* x = lv.x.data() + (lv.count - lv.first);
        if (finite) {
            if (!offset_set_) set_offset(y[0]);
            double total_hi = 0, total_lo = 0;
            detail::cumulative_block(Eigen::Map<const Eigen::VectorXd>(y, static_cast<Eigen::Index>(count)), 0, count, offset_,
                                     hi_, lo_, x, total_hi, total_lo);
            detail::neumaier_add(hi_, lo_, total_hi);
            lo_ += total_lo;
            if (gaps_)
                for (std::int64_t j = 0; j < count; ++j) lv.g[static_cast<std::size_t>(lv.count - lv.first + j)] = missing_;
            lv.count += count;
            valid_ += count;
            return;
        }
        // With missing samples: one at a time; a missing y adds nothing and is counted before the next point.
        if (!gaps_) start_gaps();
        for (std::int64_t k = 0; k < count; ++k) {
            double v = 0;
            if (std::isnan(y[k])) {
                ++missing_;
            } else {
                if (!offset_set_) set_offset(y[k]);
                v = y[k] - offset_;
                ++valid_;
            }
            detail::neumaier_add(hi_, lo_, v);
            lv.append(hi_ + lo_, missing_);
        }
    }

    void append_phase(detail::PhaseLevel& lv, const double* p, std::int64_t count) {
        for (std::int64_t k = 0; k < count; ++k) {
            if (std::isnan(p[k])) {
                ++missing_;
                lv.append(p[k], 0);
                continue;
            }
            if (!offset_set_) set_offset(p[k]);
            lv.append(p[k] - offset_, 0);
            ++valid_;
        }
    }

    void set_offset(double v) {
        offset_ = v;
        offset_set_ = true;
    }

    // Level `level` has new points from `from` on: register the cluster sizes that now have a term, add
    // their terms and noise points, then hand the points at even indices to the next level (made when this
    // one holds `history` points, all of them from index 0 still).
    void process(int level, std::int64_t from) {
        const auto L = static_cast<std::size_t>(level);
        detail::PhaseLevel& lv = levels_[L];
        if (entries_.size() <= L) entries_.resize(L + 1);
        if (L < waiting_.size()) {
            auto& queue = waiting_[L];
            for (auto it = queue.begin(); it != queue.end();) {
                const std::int64_t step = it->first >> level;
                if (2 * step > lv.count - 1) break;
                entries_[L].emplace_back(it->first, level, it->second.on_grid, kind_ == DataKind::phase);
                it = queue.erase(it);
            }
        }
        add_terms(lv, entries_[L], from);
        // Rate data: the phase has no NaN (a missing sample adds nothing); phase data: since the last NaN.
        detail::ClusterEntry::Gathered before;
        for (detail::ClusterEntry& e : entries_[L]) {
            std::vector<double>& out = before.u == u_[0].data() ? u_[1] : u_[0];
            e.add_noise_points(lv, lv.last_nan < e.next_point, before, out, ug_, scratch_);
        }
        if (levels_.size() <= L + 1) {
            if (lv.count < history_) return;
            const std::int64_t capacity = history_ + std::max<std::int64_t>({3 * history_, block_samples >> (level + 1), 64});
            levels_.emplace_back(level + 1, history_, capacity, gaps_);
            from = 0;
        }
        forward(level, from);
    }

    // The terms that end in [from, lv.count), in pieces of `piece` points taken by every m in turn, so the
    // windows the m share stay in the L1 cache. The m that continue from `from` over a clean block, in
    // doubling runs (m, 2m, 4m, …: the octave grid), go through the chain kernel, up to max_chain at once;
    // the others (an m that starts in this block, terms across a gap) one by one.
    void add_terms(const detail::PhaseLevel& lv, std::vector<detail::ClusterEntry>& entries, std::int64_t from) {
        const bool phase = kind_ == DataKind::phase;
        const std::int64_t end = lv.count;
        runs_.clear();
        singles_.clear();
        for (std::size_t j = 0; j < entries.size(); ++j) {
            const detail::ClusterEntry& e = entries[j];
            if (!e.on_grid) continue;
            if (e.next_term != from || !e.clean(lv, phase, end)) {
                singles_.push_back(j);
                continue;
            }
            if (!runs_.empty() && runs_.back().first + runs_.back().size == j && entries[j - 1].step * 2 == e.step)
                ++runs_.back().size;
            else
                runs_.push_back({j, 1});
        }
        // Runs longer than max_chain cut into near-equal chains.
        chains_.clear();
        for (const Chain& r : runs_) {
            const std::size_t parts = (r.size + detail::max_chain - 1) / detail::max_chain;
            for (std::size_t p = 0, at = r.first; p < parts; ++p) {
                const std::size_t size = r.size / parts + (p < r.size % parts ? 1 : 0);
                chains_.push_back({at, size});
                at += size;
            }
        }
        constexpr std::int64_t piece = 512;
        double sums[detail::max_chain];
        for (std::int64_t k = from; k < end; k += piece) {
            const std::int64_t stop = std::min(k + piece, end);
            for (const Chain& c : chains_) {
                detail::chain_squared_differences(lv.at(k), entries[c.first].step, static_cast<int>(c.size), stop - k, sums);
                for (std::size_t g = 0; g < c.size; ++g) entries[c.first + g].add_clean_sum(sums[g], stop - k);
            }
            for (std::size_t j : singles_) entries[j].add_terms(lv, phase, stop);
        }
    }

    void forward(int level, std::int64_t from) {
        const auto L = static_cast<std::size_t>(level);
        std::int64_t k = from + (from & 1);
        while (k < levels_[L].count) {
            detail::PhaseLevel& child = levels_[L + 1];
            if (child.room() == 0) child.make_room();
            const std::int64_t start = child.count;
            const std::int64_t take = std::min(child.room(), (levels_[L].count - k + 1) / 2);
            child.append_even(levels_[L], k, take);
            k += 2 * take;
            process(level + 1, start);
        }
    }

    // The pending samples as a last, shorter block.
    void finish() {
        if (!staged_.empty()) {
            commit(staged_.data(), static_cast<std::int64_t>(staged_.size()));
            staged_.clear();
        }
    }

    NoiseId lag1_id(const detail::ClusterEntry& e) const {
        for (int d = 0;; ++d) {
            const double r1 = e.lag1.series(d).lag1();
            const double rho = r1 / (1.0 + r1);
            if (rho < 0.25 || d >= 2) {
                NoiseId id;
                id.alpha = detail::clamp_alpha(static_cast<int>(-std::nearbyint(2.0 * rho)) - 2 * d +
                                               (kind_ == DataKind::phase ? 2 : 0));
                id.method = NoiseIdMethod::lag1_acf;
                id.differences = d;
                id.rho = rho;
                return id;
            }
        }
    }

    // identify_noise's lag-1 branch with its FM floor; the carried rule where lag-1 does not apply.
    NoiseId identify(std::int64_t m, const std::map<std::int64_t, const detail::ClusterEntry*>& by_m) const {
        const auto it = by_m.find(m);
        if (it != by_m.end() && it->second->lag1.series(0).valid() >= detail::lag1_min_points) {
            NoiseId id = lag1_id(*it->second);
            if (id.alpha >= 1 && m > 1) {
                const NoiseId below = identify(detail::rung_below(m), by_m);
                if (below.alpha <= 0) {
                    id.alpha = below.alpha;
                    id.method = NoiseIdMethod::fm_kept;
                }
            }
            return id;
        }
        std::int64_t rung = 0;
        for (const auto& [r, e] : by_m)
            if ((r & (r - 1)) == 0 && r < m && e->lag1.series(0).valid() >= detail::lag1_min_points) rung = r;
        NoiseId id;
        if (rung > 0) id = identify(rung, by_m);
        id.method = NoiseIdMethod::carried;
        return id;
    }

    Curve assemble() const {
        const std::int64_t points = levels_[0].count;
        if (points < 3)
            detail::throw_invalid_argument("too few samples: " + std::to_string(samples_) + " " + to_string(kind_) +
                                           " sample(s) give no Allan term (need at least " +
                                           std::to_string(kind_ == DataKind::rate ? 2 : 3) + ")");
        if (valid_ == 0) detail::throw_invalid_argument("every sample is missing (NaN)");
        detail::PhaseSeries<double> about;
        about.samples = samples_;
        about.missing = missing_;
        Curve curve = detail::start_curve<double>(Statistic::oadev, kind_, tau0_, about, GapPolicy::strict, 1.0,
                                                  intervals_.compute ? intervals_.confidence : 0.0, BiasCorrection::none);
        std::map<std::int64_t, const detail::ClusterEntry*> by_m;
        for (const auto& entries : entries_)
            for (const detail::ClusterEntry& e : entries) by_m[e.m] = &e;
        std::vector<std::int64_t> listed;  // explicit m still waiting for their first term
        for (const auto& queue : waiting_)
            for (const auto& [m, c] : queue)
                if (c.on_grid) listed.push_back(m);
        std::vector<std::int64_t> empty = unheld_;
        std::map<std::int64_t, bool> ms;  // every m of the grid known so far, true when it has an entry
        for (const auto& [m, e] : by_m)
            if (e->on_grid) ms[m] = true;
        for (std::int64_t m : listed) ms[m] = false;

        const double to_variance = kind_ == DataKind::rate ? 0.5 : 0.5 / (tau0_ * tau0_);
        const double effective = kind_ == DataKind::rate ? static_cast<double>(valid_) : static_cast<double>(valid_ - 1);
        for (const auto& [m, held] : ms) {
            const detail::ClusterEntry* e = held ? by_m.at(m) : nullptr;
            if (e == nullptr || e->n == 0) {
                if (grid_.is_explicit() && grid_.skips_out_of_range()) empty.push_back(m);
                if (grid_.is_explicit() && !grid_.skips_out_of_range())
                    detail::throw_invalid_argument("cluster size m = " + std::to_string(m) + " has no valid oadev term in " +
                                                   std::to_string(samples_) + " " + to_string(kind_) + " samples");
                continue;
            }
            const double md = static_cast<double>(m);
            // NIST SP 1065 eq. 11: Σd²/(2τ²n), the 1/2 and τ0 in to_variance.
            const double var = e->sum.value() * to_variance / (md * md * static_cast<double>(e->n));
            if (!std::isfinite(var))
                detail::throw_invalid_argument("the oadev variance at m = " + std::to_string(m) +
                                               " overflows: the data are too large for double arithmetic; rescale them");
            CurvePoint p;
            p.m = m;
            p.tau = md * tau0_;
            p.n = e->n;
            p.avar = var;
            p.eq2_error = paper_eq2_error(effective, md);
            if (intervals_.compute) {
                if (intervals_.alpha_given) {
                    p.alpha = intervals_.alpha;
                    p.alpha_method = NoiseIdMethod::given;
                } else {
                    const NoiseId id = identify(m, by_m);
                    p.alpha = id.alpha;
                    p.alpha_method = id.method;
                }
                const std::int64_t stride = std::int64_t(1) << e->level;
                const double edf = e->level == 0 ? edf_greenhall(p.alpha, 2, m, points, true, false)
                                                 : edf_greenhall_strided(p.alpha, 2, m, points, stride);
                // No more degrees of freedom than squares summed (curve_builder.hpp).
                detail::attach_interval(p, var, std::min(edf, static_cast<double>(e->n)), intervals_.confidence);
            }
            curve.points.push_back(p);
        }
        std::sort(empty.begin(), empty.end());
        curve.skipped = empty;
        if (curve.points.empty())
            detail::throw_invalid_argument("no cluster size of the grid '" + grid_.to_string() + "' has a valid oadev term");
        return curve;
    }

    double tau0_;
    DataKind kind_;
    TauGrid grid_;
    std::int64_t limit_;
    IntervalOptions intervals_;
    std::int64_t history_ = 0;

    std::vector<double> staged_;  // samples of the block being filled
    std::int64_t samples_ = 0, missing_ = 0, valid_ = 0;
    bool offset_set_ = false, gaps_ = false;
    double offset_ = 0, hi_ = 0, lo_ = 0;  // the first valid sample; the running phase total (Neumaier)

    std::vector<detail::PhaseLevel> levels_;
    std::vector<std::vector<detail::ClusterEntry>> entries_;      // by level
    std::vector<std::map<std::int64_t, Candidate>> waiting_;      // by level: m not yet with a term
    std::vector<std::int64_t> unheld_;                            // explicit m no level can hold (skipped)
    std::int64_t enumerated_ = 0;
    std::vector<double> scratch_, u_[2];
    std::vector<std::int64_t> ug_;
    struct Chain {
        std::size_t first, size;  // entries[first … first + size): m, 2m, 4m, …
    };
    std::vector<Chain> runs_, chains_;  // working lists of add_terms
    std::vector<std::size_t> singles_;
};

}  // namespace allan
