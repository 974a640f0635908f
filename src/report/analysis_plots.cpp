#include <allan/error.hpp>
#include <allan/fit.hpp>
#include <allan/model_spec.hpp>
#include <allan/report/analysis_plots.hpp>
#include <allan/term_traits.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <locale>
#include <sstream>
#include <variant>

namespace allan::report {
namespace {

constexpr int kLabelDigits = 4;
constexpr double kModelWidth = 1.8, kComponentWidth = 1.1;
constexpr double kTau0Tolerance = 1e-9;  // relative: a curve made at another sample interval is refused

[[noreturn]] void fail(const char* where, const std::string& what) {
    detail::throw_invalid_argument(std::string(where) + ": " + what);
}

void check_tau0(double tau0, const char* where) {
    if (!(std::isfinite(tau0) && tau0 > 0)) fail(where, "tau0 must be finite and > 0 s");
}

/// The model curves assume the data's sample interval: a curve or PSD that records another one is an error.
void check_same_tau0(double recorded, double tau0, const std::string& axis, const char* where) {
    if (recorded > 0 && std::abs(recorded - tau0) > kTau0Tolerance * tau0)
        fail(where, "axis " + axis + ": its tau0 " + format_number(recorded) + " s differs from tau0 " +
                        format_number(tau0) + " s");
}

std::string with_unit(const std::string& quantity, const std::string& unit) {
    return unit.empty() ? quantity : quantity + " [" + unit + "]";
}

/// "mm²", or "(m/s)²" where the unit is a compound that the square must enclose; "1" for no unit.
std::string squared(const std::string& unit) {
    if (unit.empty()) return "1";
    const bool compound = unit.find_first_of("/* ") != std::string::npos || unit.find("\xC2\xB7") != std::string::npos;
    return (compound ? "(" + unit + ")" : unit) + "\xC2\xB2";
}

std::string significant(double v) {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os << std::setprecision(kLabelDigits) << v;
    return os.str();
}

/// Integer cluster sizes 1 … m_max, about model_points_per_decade per decade, m_max last.
std::vector<std::int64_t> cluster_sizes(std::int64_t m_max) {
    std::vector<std::int64_t> m;
    for (int k = 0;; ++k) {
        const auto v = static_cast<std::int64_t>(std::llround(std::pow(10.0, static_cast<double>(k) / model_points_per_decade)));
        if (v >= m_max) break;
        if (m.empty() || v > m.back()) m.push_back(v);
    }
    m.push_back(m_max);
    return m;
}

/// model_points_per_decade log-spaced frequencies from lo to hi [Hz], both ends included.
std::vector<double> frequencies(double lo, double hi) {
    const double decades = std::log10(hi / lo);
    const int n = std::max(1, static_cast<int>(std::ceil(model_points_per_decade * decades)));
    std::vector<double> f;
    for (int i = 0; i < n; ++i) f.push_back(lo * std::pow(10.0, decades * i / n));
    f.push_back(hi);
    return f;
}

PlotSeries data_series(const std::string& name, const std::string& colour) {
    PlotSeries s;
    s.label = name;
    s.colour = colour;
    s.markers = true;
    s.css_class = "data";
    return s;
}

PlotSeries model_series(const std::string& label, const std::string& colour, bool total) {
    PlotSeries s;
    s.label = label;
    s.colour = colour;
    s.stroke = total ? Stroke::solid : Stroke::dashed;
    s.width = total ? kModelWidth : kComponentWidth;
    s.css_class = total ? "model" : "component";
    return s;
}

Model one_term(const Term& t) { return Model{{t}}; }

// ---------------------------------------------------------------------------------------------------------
// Allan deviation.

PlotSeries allan_data(const AxisCurve& axis, const std::string& colour) {
    PlotSeries s = data_series(axis.name, colour);
    for (const CurvePoint& p : axis.curve) {
        s.x.push_back(p.tau);
        s.y.push_back(p.dev());
        s.y_lo.push_back(p.ci_lo);
        s.y_hi.push_back(p.ci_hi);
    }
    return s;
}

/// √ of the model's Allan variance at τ = m·τ0, in the exact sampled-series forms the fit uses.
PlotSeries allan_curve(const Model& model, const std::vector<std::int64_t>& m, double tau0, PlotSeries s) {
    for (const std::int64_t k : m) {
        const double tau = static_cast<double>(k) * tau0;
        s.x.push_back(tau);
        s.y.push_back(std::sqrt(avar_discrete(model, k, tau0)));
    }
    return s;
}

void add_allan_axis(LogLogPlot& plot, const AxisCurve& axis, const std::string& colour, double tau0) {
    plot.series.push_back(allan_data(axis, colour));
    if (!axis.model || axis.curve.empty()) return;
    std::int64_t m_max = 1;
    for (const CurvePoint& p : axis.curve) m_max = std::max(m_max, p.m);
    const std::vector<std::int64_t> m = cluster_sizes(m_max);
    plot.series.push_back(allan_curve(*axis.model, m, tau0, model_series(axis.name + ": model", colour, true)));
    for (const Term& t : axis.model->terms)
        plot.series.push_back(allan_curve(one_term(t), m, tau0, model_series(axis.name + ": " + term_label(t), colour, false)));
}

// ---------------------------------------------------------------------------------------------------------
// PSD.

PlotSeries psd_data(const AxisPsd& axis, const std::string& colour) {
    PlotSeries s = data_series(axis.name, colour);
    for (const PsdPoint& p : axis.psd.points) {
        s.x.push_back(p.f);
        s.y.push_back(p.psd);
        s.y_lo.push_back(p.ci_lo);
        s.y_hi.push_back(p.ci_hi);
    }
    return s;
}

PlotSeries psd_curve(const Model& model, const std::vector<double>& f, double tau0, PlotSeries s) {
    for (const double fk : f) {
        s.x.push_back(fk);
        s.y.push_back(psd(model, fk, tau0));
    }
    return s;
}

void add_psd_axis(LogLogPlot& plot, const AxisPsd& axis, const std::string& colour, double tau0) {
    plot.series.push_back(psd_data(axis, colour));
    if (!axis.model || axis.psd.points.empty()) return;
    const Model densities = continuous_spectrum(*axis.model);  // a ramp has no PSD, a sinusoid is a line
    if (densities.terms.empty()) return;
    const auto [lo, hi] = std::minmax_element(axis.psd.points.begin(), axis.psd.points.end(),
                                              [](const PsdPoint& a, const PsdPoint& b) { return a.f < b.f; });
    const std::vector<double> f = frequencies(lo->f, hi->f);
    plot.series.push_back(psd_curve(densities, f, tau0, model_series(axis.name + ": model", colour, true)));
    for (const Term& t : densities.terms)
        plot.series.push_back(psd_curve(one_term(t), f, tau0, model_series(axis.name + ": " + term_label(t), colour, false)));
}

}  // namespace

std::string term_label(const Term& term) {
    std::string s = term_name(term) + "(";
    bool first = true;
    for (const ConstParameterRef& p : parameters(term)) {
        if (p.info->optional && *p.value == p.info->default_value) continue;  // as to_string: gm2's default zeta
        s += std::string(first ? "" : ", ") + p.name + "=" + significant(*p.value);
        first = false;
    }
    return s + ")";
}

LogLogPlot allan_deviation_plot(const std::vector<AxisCurve>& axes, double tau0, const std::string& unit,
                                const std::string& title) {
    constexpr const char* where = "allan_deviation_plot";
    check_tau0(tau0, where);
    if (axes.empty()) fail(where, "no axes to plot");
    LogLogPlot plot;
    plot.title = title;
    plot.x_label = "cluster time \xCF\x84 [s]";
    plot.y_label = with_unit("Allan deviation \xCF\x83(\xCF\x84)", unit);
    for (std::size_t i = 0; i < axes.size(); ++i) {
        check_same_tau0(axes[i].curve.tau0, tau0, axes[i].name, where);
        add_allan_axis(plot, axes[i], palette_colour(i), tau0);
    }
    return plot;
}

LogLogPlot psd_plot(const std::vector<AxisPsd>& axes, double tau0, const std::string& unit, const std::string& title) {
    constexpr const char* where = "psd_plot";
    check_tau0(tau0, where);
    if (axes.empty()) fail(where, "no axes to plot");
    LogLogPlot plot;
    plot.title = title;
    plot.x_label = "frequency f [Hz]";
    plot.y_label = "PSD [" + squared(unit) + "/Hz]";
    for (std::size_t i = 0; i < axes.size(); ++i) {
        check_same_tau0(axes[i].psd.tau0, tau0, axes[i].name, where);
        add_psd_axis(plot, axes[i], palette_colour(i), tau0);
    }
    return plot;
}

}  // namespace allan::report
