// Compiled, never run, with the strictest warnings a consumer may use (-Wall -Wextra -Wpedantic -Wshadow
// -Wconversion -Wsign-conversion, as errors) and the headers on a plain -I: every public header, and the
// templates a consumer instantiates, for double and float, rate and phase data, with and without gaps.
#include <allan/allan.hpp>
#include <allan/io/binary_series.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/io/text_series.hpp>
#include <allan/report/analysis_plots.hpp>
#include <allan/report/svg_plot.hpp>

#include <cstdio>

namespace {

template <class Vector>
std::size_t every_statistic(const Vector& y) {
    std::size_t points = 0;
    for (allan::Statistic stat : allan::all_statistics)
        for (allan::DataKind kind : {allan::DataKind::rate, allan::DataKind::phase})
            for (const allan::GapOptions& gaps : {allan::GapOptions::strict(), allan::GapOptions::tolerant(0.9)})
                points += allan::statistic_curve(stat, y, 1.0, allan::TauGrid::octave(), kind, allan::IntervalOptions{}, gaps).size();
    points += allan::overlapping_avar(y, 0.5, allan::TauGrid::all()).size();
    points += allan::avar(y.head(y.size() / 2), 0.5, allan::TauGrid::decade()).size();
    points += static_cast<std::size_t>(allan::identify_noise(y, 4).alpha + 2);
    return points;
}

}  // namespace

int main(int argc, char** argv) {
    const Eigen::VectorXd y = allan::simulate(allan::Model{{allan::WhiteNoise{1.0}}}, 1.0, 4096, 1);
    const Eigen::VectorXf f = y.cast<float>();
    std::size_t points = every_statistic(y) + every_statistic(f);

    allan::OnlineAllan online(1.0);
    online.push(y);
    online.push(f);
    online.push(0.5);
    points += online.curve().size();

    Eigen::VectorXd gappy = y;
    gappy(7) = std::numeric_limits<double>::quiet_NaN();
    points += static_cast<std::size_t>(allan::fill_linear(gappy));
    points += static_cast<std::size_t>(allan::detect_resolution(y).levels);

    const allan::Curve c = allan::overlapping_avar(y, 1.0, allan::TauGrid::octave());
    allan::FitOptions options;
    options.bootstrap = 0;
    const allan::FitResult fit = allan::fit_auto(c, options);
    const allan::StateSpaceModel states = allan::to_state_space(fit.model, 1.0);
    const allan::Psd psd = allan::welch_psd(y, 1.0);
    const allan::Psd psd_float = allan::welch_psd(f, 1.0);
    points += psd.points.size() + psd_float.points.size() + static_cast<std::size_t>(states.Phi.rows());

    if (argc > 1) {
        const allan::io::TextSeries text = allan::io::read_text_series(argv[1]);
        points += text.values.size();
    }
    std::printf("%zu\n", points);
    return 0;
}
