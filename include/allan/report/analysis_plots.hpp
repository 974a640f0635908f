#pragma once
/// @file
/// The two plots of an analysis (compiled, target allan::io), as charts for svg_plot.hpp: the Allan
/// deviation of each axis with its fitted model (Niu et al. 2013, Figs. 4, 5 and 8), and the PSD of each
/// axis with the model's PSD (Figs. 6 and 9). One colour per axis (palette_colour: E, N, U blue, orange,
/// green); data as markers with interval bars, the model's total solid, each of its terms dashed.
///
/// Series classes (the css_class of each PlotSeries): "data", "model" (the total), "component" (a term).
/// Labels: "E" for the data, "E: model" for the total, "E: gm(tc=175.4, sigma=9.1)" for a term (its SPEC,
/// model_spec.hpp, with 4 significant digits).
///
/// Values are drawn as given: the caller passes curves, PSDs and models already in `unit`.

#include <allan/curve.hpp>
#include <allan/models.hpp>
#include <allan/psd.hpp>
#include <allan/report/svg_plot.hpp>

#include <optional>
#include <string>
#include <vector>

namespace allan::report {

/// One axis of an Allan-deviation plot: its name ("E", "N", "U" or any), its curve (dev in the unit, with
/// ci_lo/ci_hi where computed) and, optionally, the model fitted to it.
struct AxisCurve {
    std::string name;
    Curve curve;
    std::optional<Model> model;
};

/// One axis of a PSD plot: its name, its Welch estimate (psd.hpp) and, optionally, its model.
struct AxisPsd {
    std::string name;
    Psd psd;
    std::optional<Model> model;
};

/// Cluster sizes per decade at which the model curves are evaluated.
inline constexpr int model_points_per_decade = 40;

/// 4 significant digits of a term's SPEC, for a legend: "gm(tc=175.4, sigma=0.009123)".
std::string term_label(const Term& term);

/// Allan deviation σ(τ) [unit] against τ [s] per axis: the curve's dev() as markers with bars ci_lo … ci_hi
/// where finite; the model total √(model avar) solid, evaluated at every integer m of a log grid of
/// model_points_per_decade from m = 1 to the curve's largest m (and at that m), with the exact sampled-series
/// forms the fit uses (detail::fitting::model_avar, sample interval tau0 [s]); each term the same, dashed.
/// x "cluster time τ [s]", y "Allan deviation σ(τ) [unit]". Throws allan::invalid_argument for no axes
/// or tau0 not finite and > 0, and what the models throw for a term's invalid parameter.
LogLogPlot allan_deviation_plot(const std::vector<AxisCurve>& axes, double tau0, const std::string& unit,
                                const std::string& title);

/// PSD [unit²/Hz] against f [Hz] per axis: the frequency-averaged estimate (Psd::points) as markers with bars
/// ci_lo … ci_hi; the model's PSD (allan::psd with tau0 [s]) solid on a log grid of model_points_per_decade
/// between the lowest and highest averaged frequency; each term with a density dashed. Ramps (no PSD) and
/// sinusoids (a line, no density) are left out of the total and of the terms. x "frequency f [Hz]",
/// y "PSD [unit²/Hz]". Throws as allan_deviation_plot.
LogLogPlot psd_plot(const std::vector<AxisPsd>& axes, double tau0, const std::string& unit, const std::string& title);

}  // namespace allan::report
