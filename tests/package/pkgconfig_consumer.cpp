// Built with only `pkg-config --cflags --libs allan` (no CMake): reads PHASE.DAT with allan::io and exits 0 if
// its OADEV at m = 1 is Stable32's 2.9223e-01 over 999 terms.
// Usage: pkgconfig_consumer PHASE.DAT

#include <allan/io/text_series.hpp>
#include <allan/variance.hpp>
#include <allan/version.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    const Eigen::VectorXd phase = allan::io::read_text_series(argv[1]).values[0];
    const allan::Curve x = allan::overlapping_avar(phase, 1.0, allan::TauGrid::octave(), allan::DataKind::phase);
    std::printf("allan %s: oadev(1) = %.5e over %lld terms\n", allan::version(), x[0].dev(), static_cast<long long>(x[0].n));
    return std::abs(x[0].dev() - 2.9223e-01) < 1e-5 && x[0].n == 999 ? 0 : 1;
}
