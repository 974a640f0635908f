// The consumer contract of docs/design.md §5, compiled against the installed headers and library.
// Usage: consumer PHASE.DAT — prints OADEV of PHASE.DAT at m = 1 and exits 0 if it is Stable32's 0.29223,
// the installed Kalman export gives Φ = e^{−dt/Tc} for a GM term, the installed SVG writer writes a plot, and
// allan::version() is the package's version (ALLAN_PACKAGE_VERSION, from allanConfigVersion.cmake).

#include <allan/allan.hpp>
#include <allan/io/text_series.hpp>
#include <allan/report/svg_plot.hpp>
#include <allan/version.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    if (std::strcmp(allan::version(), ALLAN_PACKAGE_VERSION) != 0) {
        std::printf("allan::version() is %s, the package %s\n", allan::version(), ALLAN_PACKAGE_VERSION);
        return 1;
    }
    Eigen::VectorXd y = Eigen::VectorXd::Ones(16);
    allan::Curve c = allan::overlapping_avar(y, /*tau0 [s]*/ 1.0, allan::TauGrid::octave());
    for (const allan::CurvePoint& p : c) {
        if (p.m < 1 || p.tau <= 0 || p.n < 1 || p.dev() != 0.0 || p.avar != 0.0) return 1;
    }
    allan::Curve d = allan::avar(y, 1.0, allan::TauGrid::octave());
    const Eigen::VectorXd phase = allan::io::read_text_series(argv[1]).values[0];
    allan::Curve x = allan::overlapping_avar(phase, 1.0, allan::TauGrid::octave(), allan::DataKind::phase);
    std::printf("oadev(1) = %.5e over %lld terms; %zu adev points\n", x[0].dev(), static_cast<long long>(x[0].n), d.size());
    const allan::StateSpaceModel ss = allan::to_state_space(allan::Model{{allan::GaussMarkov::from_sigma(100.0, 1.0)}}, 1.0);
    allan::report::PlotSeries oadev;
    oadev.label = "OADEV";
    oadev.markers = true;
    oadev.x = {1, 2, 4};
    oadev.y = {1, 0.7, 0.5};
    allan::report::LogLogPlot plot;
    plot.series.push_back(oadev);
    const std::string svg = allan::report::to_svg(plot);
    const bool exported = std::abs(ss.Phi(0, 0) - std::exp(-0.01)) < 1e-15 && svg.find("<svg") != std::string::npos;
    return std::abs(x[0].dev() - 2.9223e-01) < 1e-5 && x[0].n == 999 && exported ? 0 : 1;
}
