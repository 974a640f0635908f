#pragma once
/// @file
/// Umbrella header of the allan library (header-only part, target allan::allan).

#include <allan/confidence.hpp>
#include <allan/curve.hpp>
#include <allan/deviation.hpp>
#include <allan/edf.hpp>
#include <allan/error.hpp>
#include <allan/expected_statistic.hpp>
#include <allan/fit.hpp>
#include <allan/fit_check.hpp>
#include <allan/gaps.hpp>
#include <allan/hadamard.hpp>
#include <allan/kalman.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/noise_id.hpp>
#include <allan/psd.hpp>
#include <allan/read_off.hpp>
#include <allan/resolution.hpp>
#include <allan/scalar_traits.hpp>
#include <allan/simulate.hpp>
#include <allan/tau_grid.hpp>
#include <allan/term_traits.hpp>
#include <allan/total.hpp>
#include <allan/variance.hpp>
