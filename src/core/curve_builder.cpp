// Definitions of <allan/detail/curve_builder.hpp>.

#include <allan/detail/curve_builder.hpp>

namespace allan {

std::int64_t largest_cluster_size(Statistic stat, std::int64_t points) {
    switch (stat) {
        case Statistic::adev:
        case Statistic::oadev:
        case Statistic::totdev: return (points - 1) / 2;
        case Statistic::mdev:
        case Statistic::tdev:
        case Statistic::mtotdev:
        case Statistic::ttotdev: return points / 3;
        case Statistic::hdev:
        case Statistic::ohdev:
        case Statistic::htotdev: return (points - 1) / 3;
        default: return 0;  // Thêo1, MTIE, TIE rms: their own grids
    }
}

namespace detail {

bool hadamard_family(Statistic stat) {
    return stat == Statistic::hdev || stat == Statistic::ohdev || stat == Statistic::htotdev;
}

bool modified_family(Statistic stat) {
    return stat == Statistic::mdev || stat == Statistic::tdev || stat == Statistic::mtotdev || stat == Statistic::ttotdev;
}

bool windowed_total(Statistic stat) {
    return stat == Statistic::mtotdev || stat == Statistic::ttotdev || stat == Statistic::htotdev;
}

bool total_family(Statistic stat) { return stat == Statistic::totdev || windowed_total(stat); }

double stable32_bias(Statistic stat, int alpha, std::int64_t m, std::int64_t points) {
    if (stat == Statistic::totdev) return totvar_bias(alpha, m, points);
    if (stat == Statistic::htotdev) return htotvar_bias(alpha, m);
    return 1.0;
}

double edf_of(Statistic stat, int alpha, std::int64_t m, std::int64_t points) {
    switch (stat) {
        case Statistic::adev: return edf_greenhall(alpha, 2, m, points, false, false);
        case Statistic::oadev: return edf_greenhall(alpha, 2, m, points, true, false);
        case Statistic::mdev:
        case Statistic::tdev: return edf_greenhall(alpha, 2, m, points, true, true);
        case Statistic::hdev: return edf_greenhall(alpha, 3, m, points, false, false);
        case Statistic::ohdev: return edf_greenhall(alpha, 3, m, points, true, false);
        case Statistic::totdev: return edf_totdev(alpha, m, points);
        case Statistic::mtotdev:
        case Statistic::ttotdev: return edf_mtotdev(alpha, m, points);
        case Statistic::htotdev: return edf_htotdev(alpha, m, points);
        default: return 0;
    }
}

double squared_terms(Statistic stat, std::int64_t n, std::int64_t m) {
    const bool window = windowed_total(stat) && !(stat == Statistic::htotdev && m == 1);  // HTOT is OHDEV at m = 1
    return static_cast<double>(n) * (window ? 6.0 * static_cast<double>(m) : 1.0);
}

// The curve kernels for the two scalars the library is used with, compiled once here (extern in the header).
template BasicCurve<float> curve_of_phase<float>(Statistic, const PhaseSeries<double>&, const Lag1WhileSumming<double>&, double,
                                                 const TauGrid&, DataKind, const IntervalOptions&, const GapOptions&, BiasCorrection);
template BasicCurve<double> curve_of_phase<double>(Statistic, const PhaseSeries<double>&, const Lag1WhileSumming<double>&, double,
                                                   const TauGrid&, DataKind, const IntervalOptions&, const GapOptions&, BiasCorrection);

}  // namespace detail

}  // namespace allan
