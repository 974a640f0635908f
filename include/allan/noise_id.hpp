#pragma once
/// @file
/// Identification of the power-law noise type at each τ, as Stable32 does it: the exponent α of
/// S_y(f) ∝ f^α (2 white PM, 1 flicker PM, 0 white FM, −1 flicker FM, −2 random-walk FM), which the
/// confidence intervals need. α at a cluster size m is a function of the data and m only, never of the
/// other τ a caller asked for: whatever it borrows from other cluster sizes comes from the fixed internal
/// ladder m = 1, 2, 4, 8, … .
///
/// With at least 30 points at this τ: the lag-1 autocorrelation method (Riley & Greenhall 2004, "Power
/// law noise identification using the lag 1 autocorrelation"): phase points decimated by m (phase data)
/// or cluster averages of m samples (rate data), differenced until ρ = r1/(1 + r1) < 0.25 (at most dmax
/// times, 2 for the Allan family, 3 for the Hadamard family), and α = −round(2ρ) − 2d (+2 for phase data).
/// The decimated series is NOT detrended, as in Stable32 (drift removal is the user's step before the
/// analysis, as there; the differencing takes care of a drift that is left).
///   Why: a least-squares quadratic (or line) fitted to the n = N/m points of one τ takes away the lowest
///   one or two cycles of the series' spectrum, where red (FM) noise keeps most of its power, so the fewer
///   the points the more of the FM signal it removes, and what is left looks whiter than the data. On a
///   caesium record of 556 990 phase points it turned white FM into white PM (α = 2) from
///   m ≈ 5000 (≈ 110 points) on, where Stable32, without the detrend, reports white FM; the EDF of white PM
///   at that m is ≈ N, so the interval came out ±0.13 %. On simulated power-law noise of that length the
///   two choices differ in a few per cent of seeds only; on every Stable32 table we hold they agree.
/// The FM floor: along the ladder, a lag-1 result of PM type (α ≥ 1) after an FM type (α ≤ 0) at the
/// rung below keeps that FM type (method fm_kept). In a sum of power-law noises σ_y of PM falls as 1/τ,
/// faster than any FM type, so the dominant type can only move towards FM as τ grows; a PM verdict there
/// rests on the sampling scatter of ρ from few points (its standard error is ≈ 2/√n in 2ρ), and its EDF,
/// of order N instead of N/m, would make the interval far narrower than the data support. None of the
/// Stable32 tables we hold has such a transition (their PM rungs all follow PM rungs).
/// With fewer points (the largest τ): Barnes' B1 ratio (standard variance over Allan variance, Riley 2008,
/// NIST SP 1065 §5.5.2), and the ratio R(n) = MVAR/AVAR to tell white from flicker PM (and, when R(n)
/// contradicts B1 by showing FM, white FM). With fewer than 5 clusters of m samples: the α of the
/// largest ladder rung that has 5 ("carried").
/// α is limited to −2 … 2: steeper noise is reported as −2.
/// Cost (a curve of a gap-free series): the lag-1 sums of every m come from one chunked, threaded pass over
/// the phase (detail/lag1_sums.hpp), each order of differencing only for the m that need it; B1 reuses the
/// kernel's Allan sums and is computed once per m; R(n) comes from a running sum over the phase with a
/// bound on its rounding (detail/modified_scan.hpp), one m per thread beside the lag-1 pass
/// (prepare_noise_id), which stops as soon as its partial sum proves R(n) above both thresholds (white FM)
/// and otherwise decides wherever R(n) lies farther than 1e-6 from a threshold; the rest (none in 13 000
/// simulated cases) is decided from the exact sums. So the verdict is the exact sums' verdict at every m
/// (rn_alpha_fast). A lower bound of the modified sum from second prefix sums, ~4N/m lookups per m, proves
/// white FM first where it can: with many verdicts (an all-τ grid) from prefix sums at every point (all
/// 12 000 B1 points of PM type in 1e5 white FM samples), and on the octave grid of rate data from the prefix
/// sums at the multiples of the lag-1 pass's chunk, made as the phase is written (the largest m, where B1
/// points to PM by chance: at 1e7 samples a 4e6-term scan). Only the rest are scanned.

#include <allan/curve.hpp>
#include <allan/detail/lag1_sums.hpp>
#include <allan/detail/math_constants.hpp>
#include <allan/detail/modified_scan.hpp>
#include <allan/detail/phase_series.hpp>
#include <allan/detail/prefix_sum.hpp>
#include <allan/detail/term_sums.hpp>
#include <allan/error.hpp>
#include <allan/scalar_traits.hpp>
#include <allan/series_view.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <type_traits>
#include <vector>

namespace allan {

/// The noise type found at one cluster size.
struct NoiseId {
    int alpha = 0;                                   ///< exponent of S_y ∝ f^α, in −2 … 2
    NoiseIdMethod method = NoiseIdMethod::lag1_acf;  ///< which method decided
    int differences = 0;                             ///< lag-1 method: times the series was differenced
    double rho = 0;                                  ///< lag-1 method: the final ρ = r1/(1 + r1)
};

namespace detail {

inline constexpr std::int64_t lag1_min_points = 30;  // Stable32's limit for the lag-1 method
// Below 5 clusters B1 cannot tell the types apart (its expected values for N = 4 span 0.83 … 2); Stable32's
// own octave runs stop before that for every statistic but TOTDEV.
inline constexpr std::int64_t b1_min_clusters = 5;

/// A short series with validity flags (gaps stay gaps through decimation and differencing).
struct MaskedSeries {
    std::vector<double> v;
    std::vector<char> ok;

    std::int64_t valid() const { return std::count(ok.begin(), ok.end(), char(1)); }
};

/// Lag-1 autocorrelation r1 = Σ (x_k − x̄)(x_{k+1} − x̄) / Σ (x_k − x̄)² (Riley & Greenhall 2004, eq. 2).
double lag1_autocorrelation(const MaskedSeries& s);

MaskedSeries difference(const MaskedSeries& s);

/// The series the lag-1 method works on at cluster size m: phase points x_0, x_m, x_2m, … (phase data) or
/// cluster averages of y, up to a constant factor (rate data).
template <class Acc>
MaskedSeries series_at(const PhaseSeries<Acc>& s, std::int64_t m) {
    MaskedSeries r;
    if (s.kind == DataKind::phase) {
        for (std::int64_t k = 0; k < s.points(); k += m) {
            r.v.push_back(static_cast<double>(s.x[static_cast<std::size_t>(k)]));
            r.ok.push_back(static_cast<char>(s.span_valid(k, 0)));
        }
    } else {
        for (std::int64_t k = 0; k + m < s.points(); k += m) {
            bool usable = s.span_valid(k, m);
            const Acc sum = s.tolerant() ? s.cluster_sum(k, m, usable)
                                         : s.x[static_cast<std::size_t>(k + m)] - s.x[static_cast<std::size_t>(k)];
            r.v.push_back(static_cast<double>(sum));
            r.ok.push_back(static_cast<char>(usable));
        }
    }
    return r;
}

int clamp_alpha(int alpha);

/// Riley & Greenhall 2004: difference until ρ < 0.25 or d = dmax (no detrend: see the file comment).
NoiseId lag1_noise_id(MaskedSeries x, bool phase, int dmax);

/// Expected B1 for N frequency averages and the exponent μ of σ²(τ) ∝ τ^μ (NIST SP 1065 §5.5.2, eq. 72).
double b1_expected(double n, int mu);

/// R(n) = MVAR/AVAR expected for white PM (1/m) and flicker PM (f_h = 1/(2τ0)) (SP 1065 §5.5.3, Table 5 forms).
double rn_expected_white_pm(double m);
double rn_expected_flicker_pm(double m);

/// Σ t_j² of the modified Allan variance at m on a gap-free series without prefix arrays (the R(n) test
/// needs it at a few large m only): t_j = Σ_{i=j}^{j+m−1} (x_{i+2m} − 2x_{i+m} + x_i) (SP 1065 eq. 15) and
/// t_{j+1} − t_j = x_{j+3m} − 3x_{j+2m} + 3x_{j+m} − x_j, a sum of increments of t's own size, so the
/// running sum keeps its digits (its rounding grows as ε√N).
template <class Acc>
TermSum<Acc> modified_sum_sliding(const PhaseSeries<Acc>& s, std::int64_t m) {
    TermSum<Acc> r;
    const std::int64_t last = s.points() - 3 * m;
    if (last < 0) return r;
    const Acc* x = s.x.data();
    Acc t = (ConstMap<Acc>(x + 2 * m, m) - Acc(2) * ConstMap<Acc>(x + m, m) + ConstMap<Acc>(x, m)).sum();
    CompensatedSum<Acc> squares;
    constexpr std::int64_t block = 4096;
    Eigen::Array<Acc, Eigen::Dynamic, 1> step(block);
    for (std::int64_t j0 = 0; j0 <= last; j0 += block) {
        const std::int64_t count = std::min(block, last + 1 - j0);
        // step_j = t_{j+1} − t_j, needed for j < last only.
        const std::int64_t steps = std::min(count, last - j0);
        if (steps > 0)
            step.head(steps) = ConstMap<Acc>(x + j0 + 3 * m, steps).array() - Acc(3) * ConstMap<Acc>(x + j0 + 2 * m, steps).array() +
                               Acc(3) * ConstMap<Acc>(x + j0 + m, steps).array() - ConstMap<Acc>(x + j0, steps).array();
        if (steps < count) step[steps] = 0;  // the last block: t_last has no successor
        // t over the block by four independent running sums over its quarters (their starts from sums of
        // the steps before), so the additions overlap instead of waiting on one another.
        const std::int64_t quarter = count / 4;
        Acc start[4], sum[4] = {0, 0, 0, 0};
        start[0] = t;
        for (int c = 1; c < 4; ++c) start[c] = start[c - 1] + step.segment((c - 1) * quarter, quarter).sum();
        for (std::int64_t j = 0; j < quarter; ++j) {
            for (int c = 0; c < 4; ++c) {
                sum[c] += start[c] * start[c];
                start[c] += step[c * quarter + j];
            }
        }
        for (std::int64_t j = 4 * quarter; j < count; ++j) {
            sum[3] += start[3] * start[3];
            start[3] += step[j];
        }
        t = start[3];
        squares.add((sum[0] + sum[1]) + (sum[2] + sum[3]));
    }
    r.sum = squares.value();
    r.n = last + 1;
    return r;
}

/// What the identification reuses across cluster sizes of one curve: the lag-1 sums of a gap-free
/// series (lag1_sums.hpp), the overlapping Allan sums of the B1 fallback, the prefix sums of its R(n)
/// test, and the results at the ladder's rungs. Every entry is the same whichever m were asked before,
/// so α at a τ never depends on the rest of the grid.
template <class Acc>
class NoiseIdContext {
public:
    explicit NoiseIdContext(const PhaseSeries<Acc>& s) : s_(s) {}
    const PhaseSeries<Acc>& series() const { return s_; }
    const PrefixSum<Acc>& prefix() {
        if (!prefix_) prefix_ = std::make_unique<PrefixSum<Acc>>(s_.x.data(), s_.points());
        return *prefix_;
    }
    /// The identifications already made at rungs of the ladder, by (m, dmax, overlapping).
    const NoiseId* rung(std::int64_t m, int dmax, bool overlapping) const {
        const auto it = rungs_.find(key(m, dmax, overlapping));
        return it == rungs_.end() ? nullptr : &it->second;
    }
    void remember(std::int64_t m, int dmax, bool overlapping, const NoiseId& id) { rungs_[key(m, dmax, overlapping)] = id; }

    /// Gap-free series: computes the lag-1 sums of every m of `ms` with enough points, order by order, each
    /// order only for the m whose previous order left ρ ≥ 0.25 (Riley & Greenhall's stopping rule). The
    /// `alongside` tasks run on the same threads as the first pass (the R(n) sums of prepare_noise_id).
    void prepare_lag1(const std::vector<std::int64_t>& ms, int dmax, const std::vector<std::function<void()>>& alongside = {}) {
        if (s_.has_gaps()) return;
        std::vector<std::int64_t> need;
        for (std::int64_t m : ms)
            if (m >= 1 && decimated_values(s_, m) >= lag1_min_points) need.push_back(m);
        std::sort(need.begin(), need.end());
        need.erase(std::unique(need.begin(), need.end()), need.end());
        for (int order = 0; order <= dmax && (!need.empty() || (order == 0 && !alongside.empty())); ++order) {
            std::vector<std::int64_t> missing;
            for (std::int64_t m : need)
                if (lag1_.find({m, order}) == lag1_.end()) missing.push_back(m);
            Lag1Pass<Acc> pass(s_, missing, order);
            const auto side = static_cast<std::int64_t>(order == 0 ? alongside.size() : 0);
            parallel_for(side + (missing.empty() ? 0 : pass.tasks()), [&](std::int64_t t) {
                if (t < side)
                    alongside[static_cast<std::size_t>(t)]();
                else
                    pass.run(t - side);
            });
            const std::vector<Lag1Sums<Acc>> sums = pass.sums();
            for (std::size_t j = 0; j < missing.size(); ++j) lag1_[{missing[j], order}] = sums[j];
            std::vector<std::int64_t> next;
            for (std::int64_t m : need)
                if (rho(m, order) >= 0.25) next.push_back(m);
            need.swap(next);
        }
    }
    /// Lag-1 sums of order `order` computed elsewhere (Lag1WhileSumming), for the m of `ms`.
    void adopt_lag1(const std::vector<std::int64_t>& ms, int order, const std::vector<Lag1Sums<Acc>>& sums) {
        for (std::size_t j = 0; j < ms.size(); ++j) lag1_[{ms[j], order}] = sums[j];
    }
    /// The block lower bound of the modified sums made while the phase was written (Lag1WhileSumming), or null.
    void adopt_modified_bound(std::shared_ptr<const ModifiedSumLowerBound> bound) { modified_bound_ = std::move(bound); }
    const std::shared_ptr<const ModifiedSumLowerBound>& modified_bound() const { return modified_bound_; }
    /// ρ = r1/(1 + r1) of the order-d series at m, from the prepared sums.
    double rho(std::int64_t m, int order) const {
        const double r1 = lag1_from_sums(lag1_.at({m, order}));
        return r1 / (1.0 + r1);
    }
    /// The overlapping Allan sums at m (the B1 fallback), computed once, or given by the caller's kernel.
    TermSum<Acc> overlapping_avar_terms(std::int64_t m) {
        const auto it = avar_.find(m);
        if (it != avar_.end()) return it->second;
        const TermSum<Acc> t = s_.has_gaps() ? sum_differences(s_, m, 1, 2) : overlapping_sums_all(s_, {m}, 2)[0];
        avar_[m] = t;
        return t;
    }
    void remember_overlapping_avar(std::int64_t m, const TermSum<Acc>& t) { avar_[m] = t; }
    /// The modified Allan sums at m (B1's R(n) test, exact), computed once.
    TermSum<Acc> modified_avar_terms(std::int64_t m) {
        const auto it = mvar_.find(m);
        if (it != mvar_.end()) return it->second;
        return mvar_[m] = modified_terms(m);
    }

    /// B1's verdict at m, kept: μ (or b1_undecided) and the Allan sums it used.
    struct B1 {
        int mu = 0;
        TermSum<Acc> adev_terms;
    };
    const B1* b1(std::int64_t m, bool overlapping) const {
        const auto it = b1_.find(key(m, 0, overlapping));
        return it == b1_.end() ? nullptr : &it->second;
    }
    const B1& remember_b1(std::int64_t m, bool overlapping, const B1& b) { return b1_[key(m, 0, overlapping)] = b; }

    /// R(n)'s α at m (2, 1 or 0), kept; rn_undecided when the fast sum could not decide it.
    static constexpr int rn_undecided = -99;
    const int* rn_alpha(std::int64_t m, bool overlapping) const {
        const auto it = rn_.find(key(m, 0, overlapping));
        return it == rn_.end() ? nullptr : &it->second;
    }
    void remember_rn_alpha(std::int64_t m, bool overlapping, int alpha) { rn_[key(m, 0, overlapping)] = alpha; }

    /// Tasks that make the R(n) verdicts of the m of `ms` from the fast sums, one m each, to run beside the
    /// lag-1 pass (`decide(m, adev_terms)` gives the verdict or rn_undecided); keep_rn_alpha() keeps them.
    template <class Decide>
    std::vector<std::function<void()>> rn_tasks(const std::vector<std::int64_t>& ms, bool overlapping, Decide decide) {
        pending_.clear();
        for (std::int64_t m : ms)
            if (!rn_alpha(m, overlapping) && b1(m, overlapping) &&
                std::find(pending_.begin(), pending_.end(), m) == pending_.end())
                pending_.push_back(m);
        pending_alpha_.assign(pending_.size(), rn_undecided);
        pending_overlapping_ = overlapping;
        std::vector<std::function<void()>> tasks;
        for (std::size_t j = 0; j < pending_.size(); ++j)
            tasks.emplace_back([this, j, overlapping, decide] {
                pending_alpha_[j] = decide(pending_[j], b1(pending_[j], overlapping)->adev_terms);
            });
        return tasks;
    }
    /// Keeps the verdicts the tasks made, and returns the m they left undecided.
    std::vector<std::int64_t> keep_rn_alpha() {
        std::vector<std::int64_t> undecided;
        for (std::size_t j = 0; j < pending_.size(); ++j) {
            if (pending_alpha_[j] != rn_undecided)
                remember_rn_alpha(pending_[j], pending_overlapping_, pending_alpha_[j]);
            else
                undecided.push_back(pending_[j]);
        }
        pending_.clear();
        return undecided;
    }

private:
    // Up to 2^20 points (16 MiB of prefix sums) the modified sums come from the prefix sums, whose terms
    // are vectorised (all-τ grids ask for thousands of them); beyond, from the sliding sum, which needs no
    // array. The choice depends on the series only, so each m's value is the same in any grid.
    bool uses_prefix() const { return s_.has_gaps() || s_.points() <= (std::int64_t(1) << 20); }
    TermSum<Acc> modified_terms(std::int64_t m) {
        return uses_prefix() ? sum_modified(s_, prefix(), m) : modified_sum_sliding(s_, m);
    }
    static std::int64_t key(std::int64_t m, int dmax, bool overlapping) { return m * 8 + dmax * 2 + (overlapping ? 1 : 0); }
    const PhaseSeries<Acc>& s_;
    std::unique_ptr<PrefixSum<Acc>> prefix_;
    std::map<std::int64_t, NoiseId> rungs_;
    std::map<std::pair<std::int64_t, int>, Lag1Sums<Acc>> lag1_;
    std::shared_ptr<const ModifiedSumLowerBound> modified_bound_;
    std::map<std::int64_t, TermSum<Acc>> avar_, mvar_;
    std::map<std::int64_t, B1> b1_;
    std::map<std::int64_t, int> rn_;
    std::vector<std::int64_t> pending_;
    std::vector<int> pending_alpha_;
    bool pending_overlapping_ = true;
};

/// Riley & Greenhall 2004 on a gap-free series, from the context's sums: the same rule as lag1_noise_id.
template <class Acc>
NoiseId lag1_noise_id(NoiseIdContext<Acc>& context, std::int64_t m, int dmax) {
    context.prepare_lag1({m}, dmax);
    for (int d = 0;; ++d) {
        const double rho = context.rho(m, d);
        if (rho < 0.25 || d >= dmax) {
            NoiseId id;
            id.alpha = clamp_alpha(static_cast<int>(-std::nearbyint(2.0 * rho)) - 2 * d +
                                   (context.series().kind == DataKind::phase ? 2 : 0));
            id.method = NoiseIdMethod::lag1_acf;
            id.differences = d;
            id.rho = rho;
            return id;
        }
    }
}

/// B1 method for too few points: compares the measured ratio with the expected ones; μ = −2 is white or
/// flicker PM, told apart by R(n).
/// No B1 verdict: too few usable clusters or no Allan variance.
inline constexpr int b1_undecided = 99;

/// Barnes' B1 ratio at m and the exponent μ of σ²(τ) ∝ τ^μ it points to (1, 0, −1 or −2; b1_undecided);
/// `adev_terms` receives the Allan sums it used. Kept in the context: each m is computed once per curve.
template <class Acc>
int b1_mu(NoiseIdContext<Acc>& context, std::int64_t m, bool overlapping, TermSum<Acc>& adev_terms) {
    if (const auto* known = context.b1(m, overlapping)) {
        adev_terms = known->adev_terms;
        return known->mu;
    }
    const PhaseSeries<Acc>& s = context.series();
    typename NoiseIdContext<Acc>::B1 b;
    // Stable32 takes the non-overlapping Allan variance for ADEV and the overlapping one for every other
    // statistic: any other choice changes α at the largest τ of the GPS 1PPS or the TIC set.
    b.adev_terms = overlapping ? context.overlapping_avar_terms(m) : sum_differences(s, m, m, 2);
    adev_terms = b.adev_terms;
    b.mu = b1_undecided;
    // Cluster averages (in x units per cluster) for the standard variance, in two passes over the clusters
    // (their mean, then the squares about it) rather than a stored copy.
    const std::int64_t clusters = (s.points() - 1) / m;
    auto for_each_cluster = [&](auto&& use) {
        for (std::int64_t k = 0; k < clusters; ++k) {
            bool usable = s.span_valid(k * m, m);
            const Acc sum = s.tolerant() ? s.cluster_sum(k * m, m, usable)
                                         : s.x[static_cast<std::size_t>((k + 1) * m)] - s.x[static_cast<std::size_t>(k * m)];
            if (usable) use(static_cast<double>(sum));
        }
    };
    double mean = 0;
    std::int64_t count = 0;
    for_each_cluster([&](double v) { mean += v, ++count; });
    if (count < 2 || adev_terms.n == 0 || !(adev_terms.sum > 0)) return context.remember_b1(m, overlapping, b).mu;
    mean /= static_cast<double>(count);
    double var = 0;
    for_each_cluster([&](double v) { var += (v - mean) * (v - mean); });
    var /= static_cast<double>(count - 1);
    const double avar = static_cast<double>(adev_terms.sum) / (2.0 * static_cast<double>(adev_terms.n));
    const double b1 = var / avar;
    const double n = static_cast<double>(count);

    // μ = 1 (α −2), 0 (α −1), −1 (α 0), −2 (α 1 or 2); B1 grows with μ; boundaries at geometric means.
    const int mus[] = {1, 0, -1, -2};
    b.mu = -2;
    for (int i = 0; i < 3; ++i)
        if (b1 > std::sqrt(b1_expected(n, mus[i]) * b1_expected(n, mus[i + 1]))) {
            b.mu = mus[i];
            break;
        }
    return context.remember_b1(m, overlapping, b).mu;
}

/// R(n)'s thresholds at m: below `white` white PM (α 2), below `flicker` flicker PM (α 1), else white FM (α 0)
/// (the boundaries at the geometric means of the expected values; white FM has R(n) = 1/2).
struct RnThresholds {
    double white, flicker;
    int alpha(double rn) const { return rn < white ? 2 : rn < flicker ? 1 : 0; }
};
RnThresholds rn_thresholds(std::int64_t m);

/// R(n) = MVAR/AVAR from the modified sums and the Allan sums at m.
template <class Acc>
double rn_ratio(double modified_sum, std::int64_t modified_terms, const TermSum<Acc>& adev_terms, std::int64_t m) {
    const double md = static_cast<double>(m);
    return (modified_sum / (md * md * static_cast<double>(modified_terms))) /
           (static_cast<double>(adev_terms.sum) / static_cast<double>(adev_terms.n));
}

/// R(n)'s α from the exact modified sums (NIST SP 1065 eq. 15), computed once per m.
template <class Acc>
int rn_alpha_exact(NoiseIdContext<Acc>& context, std::int64_t m, const TermSum<Acc>& adev_terms) {
    const TermSum<Acc> mo = context.modified_avar_terms(m);
    if (mo.n == 0) return 2;
    return rn_thresholds(m).alpha(rn_ratio(static_cast<double>(mo.sum), mo.n, adev_terms, m));
}

/// The relative rounding error the exact sums may have for the fast verdict to stand (rn_alpha_fast).
inline constexpr double rn_exact_tolerance = 8e-7;
/// The relative error bound the fast sum must meet, and the distance it must keep from a threshold.
inline constexpr double rn_fast_tolerance = 1e-7;
inline constexpr double rn_margin = 1e-6;

/// R(n)'s α from the fast running sum (modified_scan.hpp), gap-free double series only: the same verdict as
/// rn_alpha_exact, or rn_undecided. The verdict is a step function of R(n) that falls as R(n) grows. The scan
/// stops once its partial sum (a lower bound) puts R(n) above both thresholds by the margin: α = 0. A finished
/// scan decides when R(n) lies farther than the margin from each threshold. Both need the scan's own bound
/// <= 1e-7; then the exact sum, were its rounding error below 8e-7 relative (it is below 1e-9 for any series
/// of up to 2^30 points: double-double prefix sums, or the sliding sum), would fall on the same side of every
/// threshold. A verdict the scan cannot make (R(n) within 1e-6 of a threshold) is left to the exact sums.
/// R(n) above which the verdict is white FM beyond doubt, and the Σt² of `total` terms that reaches a little
/// more (the scan's stop, so that rn_alpha_fast's check passes where it stops).
double rn_above(std::int64_t m);
double rn_stop_sum(std::int64_t m, std::int64_t total, const TermSum<double>& adev_terms);

/// `max_abs_x`: max |x_k| when the caller has it (modified_scan_sum), else −1. `lower`: the block lower bound of
/// Σt² (modified_scan.hpp) when the caller built it; where it reaches the stop value (blocks of m/4 terms: ~4N/m
/// lookups, about 1 % of a PM scan where it fails) the verdict is white FM without a scan, as the scan's early
/// stop would give it.
int rn_alpha_fast(const PhaseSeries<double>& s, std::int64_t m, const TermSum<double>& adev_terms,
                         double max_abs_x = -1, const ModifiedSumLowerBound* lower = nullptr);

/// R(n)'s α at m: kept, else the fast verdict, else the exact one.
template <class Acc>
int rn_alpha(NoiseIdContext<Acc>& context, std::int64_t m, bool overlapping, const TermSum<Acc>& adev_terms) {
    if (const int* known = context.rn_alpha(m, overlapping)) return *known;
    int alpha = NoiseIdContext<Acc>::rn_undecided;
    if constexpr (std::is_same_v<Acc, double>)
        if (!context.series().has_gaps())
            alpha = rn_alpha_fast(context.series(), m, adev_terms, -1, context.modified_bound().get());
    if (alpha == NoiseIdContext<Acc>::rn_undecided) alpha = rn_alpha_exact(context, m, adev_terms);
    context.remember_rn_alpha(m, overlapping, alpha);
    return alpha;
}

template <class Acc>
NoiseId b1_noise_id(NoiseIdContext<Acc>& context, std::int64_t m, bool overlapping) {
    TermSum<Acc> adev_terms;
    const int mu = b1_mu(context, m, overlapping, adev_terms);
    NoiseId id;
    id.method = NoiseIdMethod::b1_ratio;
    if (mu == b1_undecided) return id;  // nothing to tell: white FM
    if (mu > -2) {
        id.alpha = -mu - 1;
        return id;
    }
    // White or flicker PM: R(n) = MVAR/AVAR at this m. Beyond flicker PM, R(n) says FM: B1 was misled by
    // its few points, and α is taken as white FM, the middle of the FM types. This reproduces Stable32 on
    // the GPS and pink sets.
    id.alpha = rn_alpha(context, m, overlapping, adev_terms);
    return id;
}

/// The largest power of two below m (the ladder rung under m), or 0 for m = 1.
std::int64_t rung_below(std::int64_t m);

template <class Acc>
NoiseId identify_noise(NoiseIdContext<Acc>& context, std::int64_t m, int dmax, bool overlapping);

/// The identification at a rung of the ladder, made once per curve.
template <class Acc>
NoiseId identify_rung(NoiseIdContext<Acc>& context, std::int64_t rung, int dmax, bool overlapping) {
    if (const NoiseId* known = context.rung(rung, dmax, overlapping)) return *known;
    const NoiseId id = identify_noise(context, rung, dmax, overlapping);
    context.remember(rung, dmax, overlapping, id);
    return id;
}

template <class Acc>
NoiseId identify_noise(NoiseIdContext<Acc>& context, std::int64_t m, int dmax, bool overlapping) {
    const PhaseSeries<Acc>& s = context.series();
    const std::int64_t clusters = (s.points() - 1) / m;
    const bool gap_free_lag1 = !s.has_gaps() && decimated_values(s, m) >= lag1_min_points;
    MaskedSeries x = s.has_gaps() ? series_at(s, m) : MaskedSeries();
    if (gap_free_lag1 || x.valid() >= lag1_min_points) {
        NoiseId id = gap_free_lag1 ? lag1_noise_id(context, m, dmax) : lag1_noise_id(std::move(x), s.kind == DataKind::phase, dmax);
        if (id.alpha >= 1 && m > 1) {
            // The FM floor (file comment): PM after FM on the ladder keeps the FM type.
            const NoiseId below = identify_rung(context, rung_below(m), dmax, overlapping);
            if (below.alpha <= 0) {
                id.alpha = below.alpha;
                id.method = NoiseIdMethod::fm_kept;
            }
        }
        return id;
    }
    if (clusters >= b1_min_clusters) return b1_noise_id(context, m, overlapping);
    // Too few clusters for any ratio to mean something: the α of the largest rung with enough.
    std::int64_t rung = 1;
    while (rung * 2 <= (s.points() - 1) / b1_min_clusters) rung *= 2;
    if ((s.points() - 1) / rung < b1_min_clusters) return b1_noise_id(context, m, overlapping);  // no rung has 5
    NoiseId id = identify_rung(context, rung, dmax, overlapping);
    id.method = NoiseIdMethod::carried;
    return id;
}

/// Before the points of a curve: the lag-1 sums of every m in one pass, and the R(n) verdicts of the m
/// whose B1 ratio points to PM, from the fast sums, one m per thread beside that pass (the few the fast sums
/// leave undecided then from the exact sums). Gap-free series only; what it computes is what identify_noise
/// would compute at each m, so results do not change.
template <class Acc>
void prepare_noise_id(NoiseIdContext<Acc>& context, const std::vector<std::int64_t>& ms, int dmax, bool overlapping) {
    const PhaseSeries<Acc>& s = context.series();
    if (s.has_gaps()) return;
    std::vector<std::int64_t> pm;
    for (std::int64_t m : ms) {
        if (m < 1 || decimated_values(s, m) >= lag1_min_points || (s.points() - 1) / m < b1_min_clusters) continue;
        TermSum<Acc> adev_terms;
        if (b1_mu(context, m, overlapping, adev_terms) == -2) pm.push_back(m);
    }
    std::vector<std::function<void()>> tasks;
    if constexpr (std::is_same_v<Acc, double>) {
        // Many verdicts (an all-τ grid): max |x| once, so that the scans need not gather their step sizes, and
        // the block lower bound (one pass, 8 B per point), which settles white FM with ~100 lookups instead of
        // a scan of tens of thousands of terms.
        const bool many = pm.size() >= 16;
        const double max_abs_x = many ? ConstMap<double>(s.x.data(), s.points()).cwiseAbs().maxCoeff() : -1.0;
        std::shared_ptr<const ModifiedSumLowerBound> lower;
        if (many && s.points() <= (std::int64_t(1) << 22)) lower = std::make_shared<const ModifiedSumLowerBound>(s);
        if (!lower) lower = context.modified_bound();  // the one made with the phase: the multiples of its stride
        tasks = context.rn_tasks(pm, overlapping, [&s, max_abs_x, lower](std::int64_t m, const TermSum<double>& adev_terms) {
            return rn_alpha_fast(s, m, adev_terms, max_abs_x, lower.get());
        });
    }
    context.prepare_lag1(ms, dmax, tasks);
    for (std::int64_t m : context.keep_rn_alpha())
        context.remember_rn_alpha(m, overlapping, rn_alpha_exact(context, m, context.b1(m, overlapping)->adev_terms));
}

}  // namespace detail

/// The noise type of rate or phase data at cluster size m (τ = m·τ0), as above.
/// @param dmax  most differences of the lag-1 method: 2 for the Allan family, 3 for the Hadamard family.
/// @param overlapping  for the B1 fallback: false for ADEV (non-overlapping AVAR), true otherwise.
/// Throws invalid_argument for m < 1 or m > (N_x − 1)/2, and for the data errors of the kernels.
template <class Derived>
NoiseId identify_noise(const Eigen::DenseBase<Derived>& data, std::int64_t m, DataKind kind = DataKind::rate,
                       int dmax = 2, bool overlapping = true) {
    using Acc = typename ScalarTraits<typename Derived::Scalar>::accumulator;
    const detail::PhaseSeries<Acc> s = detail::make_phase_series<Acc>(data, 1.0, kind);
    if (m < 1 || m > (s.points() - 1) / 2)
        detail::throw_invalid_argument("noise identification needs 1 <= m <= " + std::to_string((s.points() - 1) / 2) +
                                       ", got m = " + std::to_string(m));
    detail::NoiseIdContext<Acc> context(s);
    return detail::identify_noise(context, m, dmax, overlapping);
}

// The same statistics of a std::vector, a pointer and a length, a std::span (series_view.hpp).
ALLAN_SERIES_INPUTS(identify_noise)

}  // namespace allan
