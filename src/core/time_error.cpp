// The MTIE and TIE rms kernels of <allan/time_error.hpp> for the two scalars the library is used with,
// compiled once here (extern in the header).

#include <allan/time_error.hpp>

namespace allan::detail {

template BasicCurve<float> time_error_curve_of_phase<float>(Statistic, const PhaseSeries<double>&, double, const TauGrid&, DataKind);
template BasicCurve<double> time_error_curve_of_phase<double>(Statistic, const PhaseSeries<double>&, double, const TauGrid&, DataKind);

}  // namespace allan::detail
