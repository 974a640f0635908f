// The consumer contract of docs/design.md §5, compiled (as C++20) against the installed headers and library.
// Usage: consumer PHASE.DAT — prints OADEV of PHASE.DAT at m = 1 and exits 0 if it is Stable32's 0.29223 from
// an Eigen vector, a std::vector, a std::span and a named CSV column alike, the installed Kalman export gives Φ = e^{−dt/Tc} for a
// GM term, the installed SVG writer writes a plot, to_json and write_csv give that point's value, and
// allan::version() is the package's version (ALLAN_PACKAGE_VERSION, from allanConfigVersion.cmake).

#include <allan/allan.hpp>
#include <allan/io/results.hpp>
#include <allan/io/text_series.hpp>
#include <allan/report/svg_plot.hpp>
#include <allan/version.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <sstream>
#include <string>
#include <vector>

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
    // The same series in a std::vector and a std::span: the same curve, bit for bit.
    const std::vector<double> samples(phase.data(), phase.data() + phase.size());
    const allan::Curve from_vector = allan::overlapping_avar(samples, 1.0, allan::TauGrid::octave(), allan::DataKind::phase);
    const allan::Curve from_span =
        allan::overlapping_avar(std::span<const double>(samples), 1.0, allan::TauGrid::octave(), allan::DataKind::phase);
    // The same series as the column "phase" of a CSV with a header line, read by its name.
    const std::string csv_path = std::string(argv[0]) + ".columns.csv";
    if (std::FILE* f = std::fopen(csv_path.c_str(), "w")) {
        std::fprintf(f, "t [s],phase [s]\n");
        for (std::size_t i = 0; i < samples.size(); ++i) std::fprintf(f, "%zu,%.17g\n", i, samples[i]);
        std::fclose(f);
    }
    const Eigen::VectorXd named = allan::io::read_text_series(csv_path, std::vector<std::string>{"phase"}).values[0];
    const allan::Curve from_name = allan::overlapping_avar(named, 1.0, allan::TauGrid::octave(), allan::DataKind::phase);
    const bool views = from_vector[0].avar == x[0].avar && from_span[0].avar == x[0].avar && from_name[0].avar == x[0].avar;
    // Written out: the JSON names the statistic; the CSV's first row is m = 1, tau = 1, and dev read back exactly.
    std::ostringstream csv;
    allan::io::write_csv(csv, x);
    std::istringstream rows(csv.str());
    std::string header, first;
    std::getline(rows, header);
    std::getline(rows, first);
    const std::string dev_field = first.substr(4, first.find(',', 4) - 4);  // after "1,1,"
    const bool written = allan::io::to_json(x, "PHASE.DAT").find("\"stat\":\"oadev\"") != std::string::npos &&
                         first.rfind("1,1,", 0) == 0 && std::strtod(dev_field.c_str(), nullptr) == x[0].dev();
    return std::abs(x[0].dev() - 2.9223e-01) < 1e-5 && x[0].n == 999 && exported && views && written ? 0 : 1;
}
