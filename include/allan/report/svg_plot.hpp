#pragma once
/// @file
/// A log–log line chart written as a standalone SVG 1.1 document (compiled, target allan::io; std only):
/// the Allan-deviation and PSD plots of an analysis (analysis_plots.hpp) are made of it.
///
/// What is drawn, and what a reader (or a test) can rely on in the document:
///  - axis ranges from every drawable value (x, y, y_lo, y_hi) of every series, widened to whole decades;
///    when the data fill less than half of that, to the nearest ticks d·10^k (d = 1 … 9) instead;
///  - decade ticks labelled 10^k (the exponent a raised `<tspan>`, "10⁻³"), minor ticks at 2 … 9 · 10^k,
///    light grid lines at the labelled ticks; labels `<text class="x-tick-label" data-value="V">`
///    (and y-tick-label); in a sub-decade range 2 and 5 · 10^k are labelled too ("2×10^k"), or every
///    tick where that gives fewer than three labels;
///  - `<g class="plot-area" data-x-min data-x-max data-y-min data-y-max data-x data-y data-width
///    data-height>`: the ranges in data units and the pixel box (x, y from the top-left corner), so a
///    point maps to x_px = data-x + data-width·log(x/x_min)/log(x_max/x_min), y likewise from the bottom;
///  - per drawn series, inside the plot area, `<g class="CSS_CLASS" data-label="LABEL">` holding one
///    `<polyline>` per unbroken run of points (not for a markers series), one `<circle>` per point
///    (markers only) and one `<path class="bar">` per interval bar;
///  - a legend `<g class="legend" font-size="F">` with a `<rect class="legend-box">` and one
///    `<g class="legend-entry">` per labelled series shown. At most 6 entries go in a corner of the plot
///    area where they hide no point (vertex, marker or bar end), top-right first. Otherwise the legend is a
///    column right of the plot area, which narrows for it (data-width says by how much) but keeps 55 % of
///    the document's width; where that leaves too little room (documents under about 330 px wide), the
///    corner hiding the fewest points. A legend too large for its place shrinks from 12 px to 9 px; if that
///    is not enough its labels are cut with "…" (the whole label a `<title>` of its entry) and the rows
///    that do not fit are replaced by one `<g class="legend-more">` row "…";
///  - all text XML-escaped, invalid UTF-8 and control characters replaced by U+FFFD; every number finite.
/// A value is drawable when it is finite and in [1e-300, 1e300] (log axes: zero and negatives are not).

#include <cstddef>
#include <string>
#include <vector>

namespace allan::report {

/// Dash pattern of a line.
enum class Stroke { solid, dashed, dotted };

/// One series of a chart: a line through its points, or markers with optional interval bars.
struct PlotSeries {
    std::string label;               ///< legend text; empty: not in the legend
    std::string colour;              ///< CSS colour, e.g. "#1f77b4"; empty: palette_colour(series index)
    Stroke stroke = Stroke::solid;
    bool markers = false;            ///< each point a small filled circle (data), else a polyline only (curves)
    double width = 1.5;              ///< stroke width [px], finite and > 0
    std::vector<double> x, y;        ///< points; a value that is not drawable breaks the line there
    std::vector<double> y_lo, y_hi;  ///< interval bars: both empty, or both of x's size; a bar is drawn
                                     ///< where x, y_lo and y_hi are drawable
    std::string css_class;           ///< class attribute of the series' `<g>` ("data", "model", ...); empty: "series"
};

/// A chart with logarithmic x and y axes.
struct LogLogPlot {
    std::string title, x_label, y_label;  ///< labels carry units: "cluster time τ [s]"
    std::vector<PlotSeries> series;       ///< drawn in order, later ones on top
    int width = 800, height = 600;        ///< document size [px], each >= 100
};

/// The i-th colour of the palette (matplotlib's tab10: blue, orange, green, red, …), cycling.
const std::string& palette_colour(std::size_t i);

/// The chart as a complete SVG 1.1 document (UTF-8). Throws allan::invalid_argument for a width or height
/// below 100, a series whose y (or y_lo, y_hi) size differs from x's, a width not finite and > 0, or no
/// drawable point in the whole chart. A series with no drawable point or bar is left out (and its label).
std::string to_svg(const LogLogPlot& plot);

/// Charts side by side in one SVG 1.1 document (a two-panel figure: gyroscopes, accelerometers): each chart
/// as to_svg draws it, in a nested `<svg class="panel" x="X">` at its own size, left to right; the document is
/// as wide as their sum and as high as the highest. Throws what to_svg throws, and for no charts.
std::string to_svg(const std::vector<LogLogPlot>& panels);

/// Writes to_svg(plot) to `path`, through a temporary file in its folder renamed over it once complete (a
/// failure leaves the old file). Throws what to_svg throws (before touching the file), and
/// allan::invalid_argument("PATH: cannot open for writing: REASON") or ("PATH: cannot write: REASON").
void write_svg(const LogLogPlot& plot, const std::string& path);

/// Writes to_svg(panels) to `path`, as write_svg.
void write_svg(const std::vector<LogLogPlot>& panels, const std::string& path);

}  // namespace allan::report
