#pragma once
// The subcommands of the allan command; each registers its options and its action on the app.

#include <CLI/CLI.hpp>

namespace allan::cli {

/// `allan analyze`: the whole analysis of a solution file: accuracy, Allan deviation, model, PSD, plots (docs/design.md §4).
void add_analyze_command(CLI::App& app);

/// `allan dev`: Allan-family deviations of text series (docs/design.md §4).
void add_dev_command(CLI::App& app);

/// `allan errors`: the ENU error series of a GNSS solution file (docs/design.md §4).
void add_errors_command(CLI::App& app);

/// `allan fit`: the noise model of each series, with sd, and repeatability over several (docs/design.md §4).
void add_fit_command(CLI::App& app);

/// `allan imu`: the noise model of a static IMU log per axis, and Kalibr's / OpenVINS' noise files.
void add_imu_command(CLI::App& app);

/// `allan psd`: Welch PSD with frequency averaging (docs/design.md §4).
void add_psd_command(CLI::App& app);

/// `allan kalman`: a model SPEC as Kalman-filter states, Phi, Qd, H, R, P0 at a step dt (docs/design.md §4).
void add_kalman_command(CLI::App& app);

/// `allan model`: the curve of a model SPEC, total and per term (docs/design.md §4).
void add_model_command(CLI::App& app);

/// `allan simulate`: a series of a model SPEC, 17 significant digits per line (docs/design.md §4).
void add_simulate_command(CLI::App& app);

}  // namespace allan::cli
