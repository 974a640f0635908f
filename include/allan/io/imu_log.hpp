#pragma once
/// @file
/// Reader for a static IMU log (compiled, target allan::io): the three gyroscope and three accelerometer
/// axes in SI units (rad/s, m/s²) on a uniform time grid, with missing slots NaN, and what the timestamps
/// said. The layouts, told apart by their header (text_series.hpp reads the numbers):
///  - EuRoC / ASL (`#timestamp [ns],w_RS_S_x [rad s^-1],…,a_RS_S_z [m s^-2]`): time in ns, rad/s, m/s²;
///  - `rostopic echo -p` of sensor_msgs/Imu (`%time,field.header.seq,field.header.stamp,…,
///    field.angular_velocity.x,…,field.linear_acceleration.z`): the sensor's field.header.stamp in ns;
///  - a logger's preamble (`Fs,100` on the first line, then `key,value` lines, then a header such as
///    `ax,ay,az,gx,gy,gz`): no timestamps, the rate from Fs;
///  - generic: a header with gx,gy,gz and ax,ay,az, or the columns named in ImuLogOptions, with a time
///    column (ImuLogOptions::time, in time_unit) or a rate.
/// Values are multiplied by the scale (raw counts → unit), then converted from the unit (deg/s, g) to SI.
///
/// Timestamps: the step is the mean of the differences within ±50 % of their median (so gaps do not count);
/// each sample goes to slot round((t − t₀)/step),
/// and the interval is then (t_last − t₀)/slot_last, so a long log's interval is exact to the clock's
/// resolution. Empty slots are gaps (NaN). A time that does not increase, or two samples in one slot
/// (jitter above half a step), is refused with its file:line. Time columns are read as doubles: ns
/// since 1970 keep 256 ns, which bounds the jitter this reports.

#include <allan/io/gnss_errors.hpp>
#include <allan/io/text_series.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace allan::io {

enum class ImuLayout { euroc, rostopic, logger, generic };

const char* to_string(ImuLayout layout);

struct ImuLogOptions {
    std::vector<std::string> gyro, accel;  ///< column names (three each); empty: from the layout
    std::string time;                      ///< time column name; empty: from the layout (none: the rate)
    double time_unit = 0;                  ///< seconds per time unit (1e-9 for ns); 0: from the layout (ns), else 1
    double rate = 0;                       ///< [Hz] for a log without time column (overrides a logger's Fs); 0: none
    double gyro_scale = 1, accel_scale = 1;  ///< multiply the values by these first (counts → unit)
    double gyro_unit = 1;                  ///< rad/s per unit of the gyroscope values (π/180 for deg/s)
    double accel_unit = 1;                 ///< m/s² per unit of the accelerometer values (9.80665 for g)
    TimeWindow window;                     ///< --skip and --duration, from the first sample
};

/// What the timestamps (or the rate) said.
struct ImuTiming {
    double tau0 = 0;              ///< [s] the grid's interval
    double median_step = 0;       ///< [s] (the rate's interval when there are no timestamps)
    double jitter_rms = 0, jitter_max = 0;  ///< [s] of t − (t₀ + slot·tau0), about its mean
    std::int64_t samples = 0;     ///< samples read (within the window)
    std::int64_t slots = 0;       ///< grid slots
    std::int64_t missing = 0;     ///< empty slots (gaps)
    std::int64_t gaps = 0;        ///< runs of empty slots
    std::int64_t longest_gap = 0; ///< slots
    bool from_timestamps = false; ///< false: the grid is the rate's
};

struct ImuLog {
    ImuLayout layout = ImuLayout::generic;
    std::array<std::string, 3> gyro_names, accel_names;
    std::array<Eigen::VectorXd, 3> gyro, accel;  ///< [rad/s], [m/s²], one per slot
    ImuTiming timing;
};

/// Reads `path` (plain or .gz; `-`: standard input). Throws parse_error with file:line for what the file holds (no known layout
/// and no columns given, a missing column, a bad value, time not increasing) and invalid_argument for bad
/// options (a scale or unit not > 0, neither time nor rate, a window that leaves fewer than 2 samples).
ImuLog read_imu_log(const std::string& path, const ImuLogOptions& options = {});

/// As read_imu_log, from text already in memory; `source` names it in messages.
ImuLog parse_imu_log(const std::string& text, const std::string& source, const ImuLogOptions& options = {});

}  // namespace allan::io
