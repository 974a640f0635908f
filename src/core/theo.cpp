// Definitions of <allan/theo.hpp>.

#include <allan/theo.hpp>

#include <cmath>
#include <string>

namespace allan {

double theo1_bias(int alpha, std::int64_t m) {
    if (alpha < -2 || alpha > 2) detail::throw_invalid_argument("theo1_bias: alpha must lie in -2 ... 2, got " + std::to_string(alpha));
    if (m < 2) detail::throw_invalid_argument("theo1_bias: m must be >= 2, got " + std::to_string(m));
    return detail::theo1_bias_ratio(alpha, m);
}

double edf_theo1(int alpha, std::int64_t m, std::int64_t n_phase) {
    if (alpha < -2 || alpha > 2) detail::throw_invalid_argument("edf_theo1: alpha must lie in -2 ... 2, got " + std::to_string(alpha));
    if (m < 2 || m > n_phase - 1)
        detail::throw_invalid_argument("edf_theo1: m must lie in 2 ... N_x - 1 = " + std::to_string(n_phase - 1) + ", got " +
                                       std::to_string(m));
    return detail::theo1_edf_fit(alpha, m, n_phase);
}

int theo_br_alpha(double ratio) {
    if (!(ratio > 0) || !std::isfinite(ratio))
        detail::throw_invalid_argument("theo_br_alpha: the ratio must be finite and > 0, got " + std::to_string(ratio));
    return detail::theo_br_alpha(ratio);
}

namespace detail {

// The Thêo kernels for the two scalars the library is used with, compiled once here (extern in the header).
template BasicCurve<float> theo_curve_of_phase<float>(TheoKind, const PhaseSeries<double>&, double, const TauGrid&, DataKind,
                                                      const IntervalOptions&, BiasCorrection);
template BasicCurve<double> theo_curve_of_phase<double>(TheoKind, const PhaseSeries<double>&, double, const TauGrid&, DataKind,
                                                        const IntervalOptions&, BiasCorrection);

}  // namespace detail

}  // namespace allan
