#pragma once
/// @file
/// The published fits that go with Thêo1 under power-law noise S_y ∝ f^α: its bias against the Allan
/// variance and its equivalent degrees of freedom. Both are functions of r = 0.75·m, Thêo1's τ in units
/// of τ0, and (the EDF) of the number of phase points N_x.

#include <cstdint>

namespace allan::detail {

/// AVAR/Thêo1 expected for noise type α (2 white PM … −2 random-walk FM): a + b/r^c, r = 0.75·m
/// (D. A. Howe, "ThêoH: a hybrid, high-confidence statistic that improves on the Allan deviation",
/// Metrologia 43 (2006) S322; NIST SP 1065 §5.2.15). White FM has no bias.
double theo1_bias_ratio(int alpha, std::int64_t m);

/// EDF of Thêo1 at cluster size m from N_x phase points (Howe 2006, as NIST SP 1065 §5.3 gives it, in
/// r = 0.75·m). The random-walk FM fit turns negative for r > 0.63·N_x, beyond its range.
double theo1_edf_fit(int alpha, std::int64_t m, std::int64_t n_phase);

/// The run-wide noise type that Stable32 reads off the ThêoBR ratio k = AVAR/Thêo1: the nearest of the
/// nominal biases 0.4 (white PM), 0.6 (flicker PM), 1 (white FM), 1.71 (flicker FM), 2.24 (random-walk
/// FM) of Howe & Peppler (2003), with boundaries at their geometric means.
int theo_br_alpha(double ratio);

}  // namespace allan::detail
