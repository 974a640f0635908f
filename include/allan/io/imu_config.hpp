#pragma once
/// @file
/// The IMU noise files visual-inertial filters read (compiled, target allan::io), from allan::KalibrNoise
/// (imu.hpp): Kalibr's `imu.yaml` (github.com/ethz-asl/kalibr/wiki/yaml-formats: exactly its keys
/// accelerometer_noise_density, accelerometer_random_walk, gyroscope_noise_density, gyroscope_random_walk,
/// rostopic, update_rate) and OpenVINS' `kalibr_imu_chain.yaml` (`%YAML:1.0`, an `imu0` map with those
/// keys, T_i_b, time_offset and the "kalibr" intrinsics model with identity matrices). Each value is written
/// with 6 significant digits and a comment giving its unit, and the header comments record how the values
/// were made (policy, inflation, bounds) and their discrete equivalents at the update rate.

#include <allan/imu.hpp>

#include <string>
#include <vector>

namespace allan::io {

/// Kalibr's imu.yaml; `comments` are written first, each as a "# " line (the source, the command).
std::string kalibr_yaml(const KalibrNoise& noise, const std::string& rostopic, const std::vector<std::string>& comments = {});

/// OpenVINS' kalibr_imu_chain.yaml, with the same values and comments.
std::string openvins_yaml(const KalibrNoise& noise, const std::string& rostopic, const std::vector<std::string>& comments = {});

/// The header comment lines both files carry: policy and inflation, bounded walks, and the discrete
/// equivalents σ_d = σ_c/√Δt (white) and σ_bd = σ_bc·√Δt (random walk) at Δt = 1/update_rate.
std::vector<std::string> kalibr_comments(const KalibrNoise& noise);

}  // namespace allan::io
