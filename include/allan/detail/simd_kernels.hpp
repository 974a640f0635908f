#pragma once
/// @file
/// The AVX2+FMA and AVX-512F versions of the kernels' hot loops on double (simd.hpp chooses among them;
/// the portable versions live beside their callers, in term_sums.hpp and phase_series.hpp). Each is
/// compiled for its own target with GCC/Clang function attributes, so the build needs no -m flags, and
/// each keeps several independent accumulators so that the loop runs at load or memory speed.

#include <allan/detail/compensated_sum.hpp>
#include <allan/simd.hpp>

#include <cstddef>
#include <cstdint>

#if ALLAN_SIMD_X86
namespace allan::detail::simd {

// Compiled in liballan (src/core/simd_kernels.cpp), so that no user of the headers parses <immintrin.h>.

/// Σ_{i<count} d_i² for the differences of the given order (2 or 3) with lag m starting at x:
/// x_{i+2m} − 2x_{i+m} + x_i (2) or x_{i+3m} − 3x_{i+2m} + 3x_{i+m} − x_i (3).
double difference_squares_avx2(const double* x, std::int64_t m, std::int64_t count, int order);
double difference_squares_avx512(const double* x, std::int64_t m, std::int64_t count, int order);

/// Octave chains m_k = 2^k·m0, k < g <= 8: adds Σ_{i<count} (x_{i+2m_k} − 2x_{i+m_k} + x_i)² to sums[k]
/// (x_{i+2m_k} is x_{i+m_{k+1}}, so one load per m and vector serves two terms).
void octave_chain_squares_avx2(const double* x, std::int64_t m0, std::int64_t count, std::size_t g, double* sums);

/// Σ_{j<count} of the squared modified-variance terms R2 − 2R1 + R0 of the double-double prefix sum
/// (hi, lo) (term_sums.hpp, sum_modified).
double modified_squares_avx2(const double* hi, const double* lo, std::int64_t m, std::int64_t count);
double modified_squares_avx512(const double* hi, const double* lo, std::int64_t m, std::int64_t count);

/// Σ of the non-NaN y_k as sum + compensation (a double-double), and the count of NaN ones. An infinite
/// sample makes the sum non-finite, which the caller checks (phase_series.hpp).
void valid_sum_avx2(const double* y, std::int64_t n, double& sum, double& compensation, std::int64_t& nans);

/// One block of the compensated cumulative sum (phase_series.hpp, cumulative_block): out[k] = off_hi +
/// (off_lo + L_{k+1}) for the block-local running total L of y_j − mean (NaN adding nothing), whose final
/// value is returned in (total_hi, total_lo). L is compensated every eight samples (Neumaier), as the
/// portable loop does every four.
void cumulative_block_avx2(const double* y, std::int64_t n, double mean, double off_hi, double off_lo, double* out,
                           double& total_hi, double& total_lo);

}  // namespace allan::detail::simd
#endif  // ALLAN_SIMD_X86
