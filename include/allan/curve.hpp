#pragma once
/// @file
/// The result of every Allan-family statistic: a Curve of points (m, τ, variance, term count).

#include <allan/error.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace allan {

/// What the samples are (docs/design.md §2). `rate`: y_k averaged over clusters (position errors, gyro rates,
/// fractional frequency). `phase`: x_k, Stable32's phase data; x_{k+1} = x_k + τ0·y_k.
enum class DataKind { rate, phase };

inline const char* to_string(DataKind kind) { return kind == DataKind::rate ? "rate" : "phase"; }

/// Which statistic produced a curve (NIST SP 1065 §5.2; Stable32 names).
enum class Statistic {
    adev,    ///< non-overlapping (cluster-averaging) Allan variance, Niu et al. 2013 eq. 1
    oadev,   ///< fully overlapping Allan variance
    mdev,    ///< modified Allan variance
    tdev,    ///< time variance, τ²/3 · modified Allan variance
    hdev,    ///< non-overlapping Hadamard variance
    ohdev,   ///< overlapping Hadamard variance
    totdev,  ///< total variance (Allan variance of the series extended by reflection)
    mtotdev, ///< modified total variance (SP 1065 §5.2.12)
    ttotdev, ///< time total variance, τ²/3 · modified total variance (SP 1065 §5.2.13)
    htotdev, ///< Hadamard total variance (SP 1065 §5.2.14)
    theo1,   ///< Thêo1 at τ = 0.75·m·τ0, even m (SP 1065 §5.2.15)
    theoh,   ///< ThêoH: the Allan variance joined to the bias-corrected Thêo1 (SP 1065 §5.2.16)
    mtie,    ///< maximum time interval error (SP 1065 §5.2.17); avar holds MTIE², so dev() is MTIE
    tierms,  ///< rms time interval error (SP 1065 §5.2.18); avar holds TIE rms², so dev() is TIE rms
};

/// The second- and third-difference statistics and TOTDEV: the ones with a brute-force definition in the tests
/// and the gap rules of docs/design.md §2.
inline constexpr Statistic difference_statistics[] = {Statistic::adev, Statistic::oadev, Statistic::mdev,
                                                      Statistic::tdev, Statistic::hdev,  Statistic::ohdev,
                                                      Statistic::totdev};

inline constexpr Statistic all_statistics[] = {
    Statistic::adev,    Statistic::oadev,   Statistic::mdev,    Statistic::tdev,  Statistic::hdev,
    Statistic::ohdev,   Statistic::totdev,  Statistic::mtotdev, Statistic::ttotdev, Statistic::htotdev,
    Statistic::theo1,   Statistic::theoh,   Statistic::mtie,    Statistic::tierms};

inline const char* to_string(Statistic stat) {
    switch (stat) {
        case Statistic::adev: return "adev";
        case Statistic::oadev: return "oadev";
        case Statistic::mdev: return "mdev";
        case Statistic::tdev: return "tdev";
        case Statistic::hdev: return "hdev";
        case Statistic::ohdev: return "ohdev";
        case Statistic::totdev: return "totdev";
        case Statistic::mtotdev: return "mtotdev";
        case Statistic::ttotdev: return "ttotdev";
        case Statistic::htotdev: return "htotdev";
        case Statistic::theo1: return "theo1";
        case Statistic::theoh: return "theoh";
        case Statistic::mtie: return "mtie";
        case Statistic::tierms: return "tierms";
    }
    return "?";
}

/// The statistic named `text`, in any case ("OADEV", "oadev", "TheoH"): one of the names to_string gives.
inline Statistic parse_statistic(const std::string& text) {
    std::string lower = text;
    for (char& c : lower) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    std::string names;
    for (Statistic s : all_statistics) {
        if (lower == to_string(s)) return s;
        names += names.empty() ? "" : ", ";
        names += to_string(s);
    }
    detail::throw_invalid_argument("unknown statistic '" + text + "' (expected one of " + names + ")");
}

/// The largest cluster size m with at least one term among `points` phase points (n rate samples make
/// n + 1 points): a second difference spans 2m + 1 points (TOTDEV keeps Stable32's limit alike), a third
/// difference 3m + 1, a modified term and an MTOT window 3m, an HTOT window 3m rate samples (3m + 1
/// points). 0 for Thêo1, MTIE and TIE rms, whose grids have their own limits (theo.hpp, time_error.hpp).
std::int64_t largest_cluster_size(Statistic stat, std::int64_t points);

/// How the noise type α of a point was found (see noise_id.hpp).
enum class NoiseIdMethod {
    none,      ///< not identified: intervals were not asked for
    lag1_acf,  ///< lag-1 autocorrelation (Riley & Greenhall 2004), at least 30 points at this τ
    b1_ratio,  ///< too few points for the autocorrelation: Barnes' B1 ratio, with R(n) for PM noise
    carried,   ///< fewer than 5 clusters: the α of the largest m = 2^k with 5 clusters
    fm_kept,   ///< lag-1 said PM where the rung m/2 of the ladder said FM: that FM type is kept (noise_id.hpp)
    given,     ///< supplied by the caller
};

inline const char* to_string(NoiseIdMethod method) {
    switch (method) {
        case NoiseIdMethod::none: return "none";
        case NoiseIdMethod::lag1_acf: return "lag1_acf";
        case NoiseIdMethod::b1_ratio: return "b1_ratio";
        case NoiseIdMethod::carried: return "carried";
        case NoiseIdMethod::fm_kept: return "fm_kept";
        case NoiseIdMethod::given: return "given";
    }
    return "?";
}

/// Whether and how a statistic attaches confidence intervals to its points (noise identification, EDF,
/// chi-square bounds). Default: intervals at 0.683 (1 σ) with α identified per τ, as Stable32 does.
struct IntervalOptions {
    bool compute = true;
    double confidence = 0.683;  ///< two-sided level in (0, 1)
    bool alpha_given = false;   ///< use `alpha` at every τ instead of identifying it
    int alpha = 0;

    static IntervalOptions none() { return {false, 0.683, false, 0}; }
    static IntervalOptions at(double confidence) { return {true, confidence, false, 0}; }
    /// Intervals for a known noise type (e.g. Stable32 with its α fixed): S_y ∝ f^α, α in −2 … 2.
    static IntervalOptions with_alpha(int alpha, double confidence = 0.683) { return {true, confidence, true, alpha}; }
};

/// How missing (NaN) samples enter a statistic (docs/design.md §2 "Gaps").
enum class GapPolicy {
    strict,    ///< a term is used only if every sample it touches is valid (Stable32; the library's default)
    tolerant,  ///< rate data: a cluster mean uses its valid samples when at least `min_valid` of them are valid
};

inline const char* to_string(GapPolicy policy) { return policy == GapPolicy::strict ? "strict" : "tolerant"; }

/// The gap policy of a statistic. The tolerant policy applies to rate data only: a phase point cannot be
/// averaged around, so phase data keep the strict rule (fill them first if that is wanted: gaps.hpp).
/// Default min_valid 0.9: a cluster that lost a fraction 1 − f of its samples has its mean's white-noise
/// variance raised by 1/f (≤ 11 %) and its centre moved by at most (1 − f)/2 of its length (≤ 5 %), so a
/// term that uses it is within the scatter of its neighbours; a 3-sample gap every 900 then cuts no m ≥ 30.
struct GapOptions {
    GapPolicy policy = GapPolicy::strict;
    double min_valid = 0.9;  ///< tolerant: the fraction of a cluster's samples that must be valid, in (0, 1]

    static GapOptions strict() { return {GapPolicy::strict, 1.0}; }
    static GapOptions tolerant(double min_valid = 0.9) { return {GapPolicy::tolerant, min_valid}; }
};

/// Whether the biased statistics (TOTDEV for flicker and random-walk FM, HTOTDEV, Thêo1) are divided by
/// their expected bias, as Stable32 does by default, or left as estimated.
enum class BiasCorrection {
    stable32,  ///< divide by the bias Stable32 (NIST SP 1065) gives for the point's noise type α
    none,      ///< the estimate as summed
};

inline const char* to_string(BiasCorrection b) { return b == BiasCorrection::stable32 ? "stable32" : "none"; }

/// Relative 1-σ error of an Allan deviation from M samples at cluster size m:
/// 1/√(2(M/m − 1)) (Niu et al. 2013, eq. 2); +∞ when fewer than two clusters fit.
inline double paper_eq2_error(double samples, double m) {
    const double clusters = samples / m;
    if (!(clusters > 1.0)) return std::numeric_limits<double>::infinity();
    return 1.0 / std::sqrt(2.0 * (clusters - 1.0));
}

/// One point of a curve. Units: tau in s; avar in data-unit² (rate data) or, for phase data in s,
/// dimensionless (fractional frequency)². TDEV's avar is the time variance: (data-unit·s)² for rate
/// data, s² for phase data in s.
template <class Scalar>
struct BasicCurvePoint {
    std::int64_t m = 0;      ///< cluster size, in samples
    Scalar tau = 0;          ///< cluster time m·τ0 [s]
    Scalar avar = 0;         ///< the variance
    std::int64_t n = 0;      ///< number of terms summed (Stable32's "#"), valid terms only
    Scalar eq2_error = 0;    ///< paper eq. 2: relative 1-σ error of dev(), a fraction (0.01 = 1 %)
    int alpha = 0;           ///< power-law exponent of S_y ∝ f^α used for the interval (2 white PM … −2 RW FM)
    NoiseIdMethod alpha_method = NoiseIdMethod::none;  ///< how alpha was found
    Scalar edf = std::numeric_limits<Scalar>::quiet_NaN();    ///< equivalent degrees of freedom
    Scalar ci_lo = std::numeric_limits<Scalar>::quiet_NaN();  ///< lower bound of dev() at the curve's confidence
    Scalar ci_hi = std::numeric_limits<Scalar>::quiet_NaN();  ///< upper bound of dev()
    Scalar bias = 1;         ///< the factor the summed variance was divided by (BiasCorrection); 1 when none

    /// The deviation, √avar.
    Scalar dev() const {
        using std::sqrt;
        return sqrt(avar);
    }
};

/// A statistic evaluated over a tau grid, with what it was computed from.
template <class Scalar>
struct BasicCurve {
    using Point = BasicCurvePoint<Scalar>;

    Statistic stat = Statistic::oadev;
    DataKind kind = DataKind::rate;
    Scalar tau0 = 0;            ///< sample interval [s]
    std::int64_t samples = 0;   ///< input length (valid and missing)
    std::int64_t gaps = 0;      ///< input samples that were NaN
    GapPolicy gap_policy = GapPolicy::strict;  ///< the rule the terms were chosen by (tolerant only for rate data)
    double min_valid = 1.0;     ///< tolerant: the fraction of valid samples a cluster needed; 1 when strict
    double confidence = 0;      ///< level of ci_lo/ci_hi (e.g. 0.683); 0 when no intervals were computed
    BiasCorrection bias_correction = BiasCorrection::none;  ///< the rule `bias` of the points followed
    std::vector<Point> points;  ///< ascending m
    std::vector<std::int64_t> skipped;  ///< listed m left out for having no term (TauGrid::skip_out_of_range), ascending

    auto begin() const { return points.begin(); }
    auto end() const { return points.end(); }
    std::size_t size() const { return points.size(); }
    bool empty() const { return points.empty(); }
    const Point& operator[](std::size_t i) const { return points[i]; }
};

using CurvePoint = BasicCurvePoint<double>;
using Curve = BasicCurve<double>;

/// The curve with its values in another scalar type (e.g. a float curve in double, for the fit).
template <class To, class From>
BasicCurve<To> curve_cast(const BasicCurve<From>& c) {
    BasicCurve<To> out;
    out.stat = c.stat;
    out.kind = c.kind;
    out.tau0 = static_cast<To>(c.tau0);
    out.samples = c.samples;
    out.gaps = c.gaps;
    out.gap_policy = c.gap_policy;
    out.min_valid = c.min_valid;
    out.confidence = c.confidence;
    out.bias_correction = c.bias_correction;
    out.skipped = c.skipped;
    out.points.reserve(c.points.size());
    for (const BasicCurvePoint<From>& p : c.points) {
        BasicCurvePoint<To> q;
        q.m = p.m;
        q.tau = static_cast<To>(p.tau);
        q.avar = static_cast<To>(p.avar);
        q.n = p.n;
        q.eq2_error = static_cast<To>(p.eq2_error);
        q.alpha = p.alpha;
        q.alpha_method = p.alpha_method;
        q.edf = static_cast<To>(p.edf);
        q.ci_lo = static_cast<To>(p.ci_lo);
        q.ci_hi = static_cast<To>(p.ci_hi);
        q.bias = static_cast<To>(p.bias);
        out.points.push_back(q);
    }
    return out;
}

}  // namespace allan
