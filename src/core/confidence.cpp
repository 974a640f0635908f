// Definitions of <allan/confidence.hpp>.

#include <allan/confidence.hpp>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <string>

namespace allan {

ConfidenceInterval chi_square_interval(double dev, double edf, double confidence) {
    if (!(confidence > 0.0 && confidence < 1.0))
        detail::throw_invalid_argument("chi_square_interval: confidence = " + std::to_string(confidence) +
                                       " must lie in (0, 1)");
    if (!(edf > 0.0) || !std::isfinite(edf))
        detail::throw_invalid_argument("chi_square_interval: edf = " + std::to_string(edf) +
                                       " must be finite and > 0");
    if (!(dev >= 0.0) || !std::isfinite(dev))
        detail::throw_invalid_argument("chi_square_interval: dev = " + std::to_string(dev) +
                                       " must be finite and >= 0");
    // In double throughout (Boost promotes double to long double by default): 2.4 times faster, within 2 ulp
    // (4.4e-16 relative) of the promoted quantiles for edf 3 … 7e4; all-τ curves take one per point.
    using Policy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
    const boost::math::chi_squared_distribution<double, Policy> chi2(edf);
    const double tail = 0.5 * (1.0 - confidence);
    const double upper = boost::math::quantile(boost::math::complement(chi2, tail));  // χ²(edf, 1 − tail)
    const double lower = boost::math::quantile(chi2, tail);                           // χ²(edf, tail)
    return {dev * std::sqrt(edf / upper), dev * std::sqrt(edf / lower)};
}

}  // namespace allan
