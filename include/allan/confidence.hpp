#pragma once
/// @file
/// Chi-square confidence intervals of a deviation from its equivalent degrees of freedom (edf.hpp).

#include <allan/error.hpp>



namespace allan {

/// Bounds of a deviation, in the unit of the deviation: lo <= dev <= hi.
struct ConfidenceInterval {
    double lo;
    double hi;
};

/// Two-sided chi-square confidence interval of a deviation σ with `edf` equivalent degrees of freedom
/// (NIST SP 1065 §5.3, eq. 45): edf·σ²/χ²(edf, (1+p)/2) <= σ_true² <= edf·σ²/χ²(edf, (1−p)/2),
/// with p the confidence; the lower bound uses the upper quantile. Returned as deviations (square roots).
///
/// @param dev         the estimated deviation (any unit), finite and >= 0.
/// @param edf         equivalent degrees of freedom, > 0 (need not be an integer).
/// @param confidence  probability p in (0, 1) that the interval covers the true deviation;
///                    the default 0.683 is Stable32's "1-sigma" confidence factor.
/// @throws allan::invalid_argument for an out-of-range argument.
ConfidenceInterval chi_square_interval(double dev, double edf, double confidence = 0.683);

}  // namespace allan
