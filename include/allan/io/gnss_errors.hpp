#pragma once
/// @file
/// From a solution file to the paper's error series (compiled, target allan::io): the epochs on a
/// uniform time grid (NaN in gaps), differenced from the station's reference and rotated to East, North,
/// Up [m] at the reference; and the usual accuracy statistics.

#include <allan/io/geodesy.hpp>
#include <allan/io/solution.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace allan::io {

/// The point the errors are measured from.
struct ReferenceChoice {
    enum class Kind { mean, geodetic, ecef };
    Kind kind = Kind::mean;
    Geodetic geodetic;
    Ecef ecef;

    /// The mean of the kept solutions (in ECEF): errors about the receiver's own average position.
    static ReferenceChoice mean() { return {}; }
    static ReferenceChoice at(const Geodetic& p) { return {Kind::geodetic, p, {}}; }
    static ReferenceChoice at(const Ecef& p) { return {Kind::ecef, {}, p}; }
    /// The command's --ref text: "mean" or "lat,lon,h" [deg, deg, m]; with ecef, "x,y,z" [m].
    /// Throws invalid_argument naming the offending field, or for a point more than 100 km below the
    /// WGS84 ellipsoid (ellipsoidal height < −100 km; e.g. ECEF 0,0,0).
    static ReferenceChoice parse(const std::string& text, bool ecef = false);
};

/// The part of the data to analyse (`--skip S`, `--duration S`): what lies from `skip` to `skip + duration`
/// seconds after the first epoch (or sample), start included, end excluded.
struct TimeWindow {
    double skip = 0;                                             ///< [s] from the first epoch to the window
    double duration = std::numeric_limits<double>::infinity();  ///< [s] the window's length; ∞: to the end

    /// Whether the window is the whole series (nothing to cut).
    bool whole() const { return skip == 0 && std::isinf(duration); }
    /// Throws invalid_argument naming --skip or --duration unless skip is finite and ≥ 0 and duration is
    /// > 0 (finite, or ∞ for the default).
    void validate() const;
    /// Whether a time `t` [s] after the first epoch lies in the window, to within `tolerance` [s].
    bool contains(double t, double tolerance) const {
        return t >= skip - tolerance && (std::isinf(duration) || t < skip + duration - tolerance);
    }
};

/// The epochs of `file` that `window` keeps (times counted from its first epoch, to within 1 µs; quality
/// not yet filtered), in a copy of the file: apply it before gnss_errors, so that the grid and the mean
/// reference are the window's. Throws invalid_argument with the numbers when fewer than two epochs are left.
SolutionFile apply_window(const SolutionFile& file, const TimeWindow& window);

/// Epoch times on a uniform grid: slot k at t0 + k·τ0.
struct UniformGrid {
    double tau0 = 0;                 ///< the modal epoch interval [s]
    double t0 = 0;                   ///< time of slot 0 (the first epoch), as SolutionEpoch::time
    std::int64_t slots = 0;          ///< slots from the first to the last epoch
    std::vector<std::int64_t> slot;  ///< slot of each epoch
};

/// Puts the epochs (in file order) on the grid of their modal interval. Throws parse_error naming the
/// line for time going backwards, a duplicate epoch, or an epoch off the grid by more than
/// `tolerance`·τ0; invalid_argument for fewer than two epochs.
UniformGrid make_uniform_grid(const SolutionFile& file, double tolerance = 0.1);

struct ErrorSeries {
    Geodetic reference;       ///< the reference point
    Ecef reference_ecef;
    UniformGrid grid;         ///< tau0, t0, slots
    std::int64_t epochs = 0;  ///< solutions kept (after the quality filter)
    std::int64_t gaps = 0;    ///< slots without a kept solution
    std::int64_t filtered = 0;  ///< solutions dropped by the quality filter
    Eigen::VectorXd e, n, u;  ///< per slot [m], NaN in gaps
};

/// The error series of a solution file about `reference`, keeping only the quality values listed in
/// `keep_quality` (all when empty). Positions given as e/n/u from a base are placed with the base the file
/// names (RTKLIB "ref pos", PBO reference); a file that names none allows only the mean reference.
ErrorSeries gnss_errors(const SolutionFile& file, const ReferenceChoice& reference,
                        const std::vector<int>& keep_quality = {});

struct AxisStatistics {
    double mean = 0, std = 0, rms = 0, max_abs = 0;  ///< [m]; std is the sample standard deviation (n − 1)
    std::int64_t count = 0;
};

/// Accuracy statistics of an error series (valid slots only).
struct ErrorStatistics {
    AxisStatistics e, n, u;
    double cep50 = 0;  ///< median of the horizontal error √(e² + n²) [m]
    double drms2 = 0;  ///< 2DRMS: twice the rms horizontal error, 2·√(mean(e² + n²)) [m]
};

ErrorStatistics error_statistics(const ErrorSeries& errors);

/// A convergence period at the start of an axis (an RTK or PPP filter settling), by a simple rule: the
/// first 10 % of the slots have a sample sd more than 3× that of the other 90 % (each part needs 10 valid
/// samples). Where the running spread settles is then the end of the last block of 1 % of the slots,
/// within the first half, whose rms about the mean of the other 90 % still exceeds 3× their sd.
struct Convergence {
    bool found = false;
    double ratio = 0;    ///< sd of the first 10 % over sd of the rest
    double settled = 0;  ///< [s] from the first slot: where the spread settles (a --skip to suggest)
};

/// The rule above on one axis `values` [any unit] (NaN in gaps) at the interval `tau0` [s].
Convergence detect_convergence(const Eigen::Ref<const Eigen::VectorXd>& values, double tau0);

}  // namespace allan::io
