#pragma once
/// @file
/// The inertial noise model of one static IMU axis, and the values a visual-inertial filter's
/// configuration asks for (Kalibr's imu.yaml, OpenVINS), from the axis's rate samples in SI units
/// (rad/s for a gyroscope, m/s² for an accelerometer).
///
/// Per axis: the overlapping Allan deviation at 10 τ per decade with 68.3 % intervals, the automatic fit
/// (fit.hpp's fit_auto: white, flicker, random walk, Gauss–Markov and quantization terms as the data demand),
/// and from the fitted model the three numbers of IEEE Std 952-1997 Annex C:
///   N  white-noise density [u/√Hz] (angle or velocity random walk): AVAR N²/τ, σ(1 s) = N;
///   K  rate random walk [u/√s = u·√Hz per second]: AVAR K²τ/3, σ(3 s) = K;
///   B  bias instability [u]: the flicker floor, AVAR 2B²ln2/π, σ_min ≈ 0.664·B;
/// each with its sd from the fit. Beside them the Table 1 read-offs of the curve (read_off.hpp), so that a
/// reader can check the fit against the plot.
/// A Gauss–Markov term whose hump (at 1.8926·Tc) lies beyond a tenth of the log, where the curve's points
/// keep too few degrees of freedom to show it fall again, is over the log a random walk of density q = σ√(2/Tc) (AVAR q²τ/3
/// for τ ≪ Tc): it is counted in K (in quadrature with a fitted walk), not listed as a GM.
/// A term the fit did not include is reported absent (NaN), never invented; for K, the curve's last
/// point gives an upper bound instead (K² ≤ 3·AVAR_hi(τ)/τ: a random walk larger than that would lift the
/// curve above the interval there), which is what a filter needs from a log too short to show the walk.
///
/// Kalibr's continuous-time convention (github.com/ethz-asl/kalibr/wiki/IMU-Noise-Model): noise density
/// σ_c = N [u/√Hz], bias random walk σ_bc = K [u/s/√Hz]; the discrete equivalents at the update interval
/// Δt are σ_d = σ_c/√Δt and σ_bd = σ_bc·√Δt.

#include <allan/curve.hpp>
#include <allan/fit.hpp>
#include <allan/models.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace allan {

enum class ImuSensor { gyroscope, accelerometer };

inline const char* to_string(ImuSensor s) { return s == ImuSensor::gyroscope ? "gyroscope" : "accelerometer"; }

/// A value with its standard deviation; NaN when absent.
struct ValueWithSd {
    double value = 0, sd = 0;
    bool present() const;
};

/// The noise of one axis (see the file comment). Units: u = rad/s (gyroscope) or m/s² (accelerometer).
struct ImuAxisNoise {
    std::string axis;    ///< its name in the log ("gx", "w_RS_S_x", …)
    ImuSensor sensor = ImuSensor::gyroscope;
    Curve curve;         ///< OADEV, per-decade:10, 68.3 % intervals
    FitResult fit;       ///< fit_auto of the curve
    ValueWithSd N;       ///< white-noise density [u/√Hz]
    ValueWithSd K;       ///< rate random walk [u/√s]
    ValueWithSd B;       ///< bias instability (flicker coefficient) [u]
    double K_upper = 0;  ///< upper bound of K from the last point [u/√s] (always computed)
    double tau_min = 0, sigma_min = 0;  ///< the curve's lowest point: τ [s] and σ [u]
    /// Table 1's read-offs of the curve (read_off.hpp): N, K, B; NaN where the curve has no region of the slope.
    double N_read = 0, K_read = 0, B_read = 0;
    std::vector<GaussMarkov> gauss_markov;  ///< the fitted GM terms whose hump the curve shows (correlated bias), in model order
    std::vector<std::string> notes;         ///< what a reader should know (a term absent, a fit warning)
};

struct ImuAnalysisOptions {
    int bootstrap = 0;       ///< FitOptions::bootstrap (0: Gauss–Newton sd, understated)
    std::uint64_t seed = 1;  ///< of the bootstrap
    int max_gm = 2;          ///< FitOptions::max_gm
};

/// The noise of one axis from its samples `y` [u] at interval tau0 [s], NaN for missing ones (the strict
/// gap rule). Throws invalid_argument for too few samples or a curve that cannot be fitted.
ImuAxisNoise analyze_imu_axis(const Eigen::Ref<const Eigen::VectorXd>& y, double tau0, ImuSensor sensor,
                              const std::string& axis, const ImuAnalysisOptions& options = {});

/// Which value of three axes a one-value-per-sensor configuration gets.
enum class AxisPolicy { worst, mean };

/// The largest (worst) or the mean of the axes' values.
double combine_axes(const std::vector<double>& values, AxisPolicy policy);

/// The four numbers of Kalibr's imu.yaml (continuous time) and the update rate [Hz].
struct KalibrNoise {
    double gyroscope_noise_density = 0;      ///< [rad/s/√Hz]
    double gyroscope_random_walk = 0;        ///< [rad/s²/√Hz]
    double accelerometer_noise_density = 0;  ///< [m/s²/√Hz]
    double accelerometer_random_walk = 0;    ///< [m/s³/√Hz]
    double update_rate = 0;                  ///< [Hz]
    double inflate = 1;                      ///< the factor the values were multiplied by
    AxisPolicy policy = AxisPolicy::worst;
    bool gyroscope_walk_bounded = false;     ///< a gyroscope K is the upper bound (the log does not show the walk)
    bool accelerometer_walk_bounded = false;
};

/// Kalibr's values from the axes (three of each sensor): N, and K or its upper bound where the fit has no
/// random walk, combined by `policy`, times `inflate` (> 0). Throws invalid_argument for an axis without a
/// white-noise density, a missing sensor, or inflate <= 0.
KalibrNoise kalibr_noise(const std::vector<ImuAxisNoise>& axes, double tau0, AxisPolicy policy = AxisPolicy::worst,
                         double inflate = 1);

}  // namespace allan
