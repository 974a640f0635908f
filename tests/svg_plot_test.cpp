// Tests of report/svg_plot.hpp and report/analysis_plots.hpp: every document is read back by an XML
// parser (expat), and what it draws is checked against pixels computed here from the plot area's ranges.

#include <allan/models.hpp>
#include <allan/psd.hpp>
#include <allan/report/analysis_plots.hpp>
#include <allan/report/svg_plot.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include "support/matchers.hpp"
#include "support/scratch.hpp"
#include "support/svg_dom.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace allan::test;
using allan::report::LogLogPlot;
using allan::report::PlotSeries;
using allan::report::Stroke;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPixelTolerance = 0.006;  // the document writes pixels to 1/100 px

/// The text of each legend entry, in order.
std::vector<std::string> legend_texts(const Node& root) {
    std::vector<std::string> out;
    for (const Node* entry : with_class(root, "legend-entry"))
        for (const Node* t : elements(*entry, "text")) out.push_back(t->text);
    return out;
}

/// A document that parses; a failed parse fails the test and gives an empty root.
std::unique_ptr<Node> parse_svg(const std::string& svg) {
    Parsed p = parse_xml(svg);
    EXPECT_EQ(p.error, "") << svg.substr(0, 2000);
    return p.root ? std::move(p.root) : std::make_unique<Node>();
}

// ---------------------------------------------------------------------------------------------------------
// The pixel a data point must have, from the plot area's attributes: log10 mapping, y from the bottom.

struct Mapping {
    double x_min = 1, x_max = 10, y_min = 1, y_max = 10, left = 0, top = 0, width = 1, height = 1;
    double px(double x) const { return left + width * std::log10(x / x_min) / std::log10(x_max / x_min); }
    double py(double y) const { return top + height - height * std::log10(y / y_min) / std::log10(y_max / y_min); }
};

Mapping mapping_of(const Node& root) {
    const auto areas = with_class(root, "plot-area");
    EXPECT_EQ(areas.size(), 1u);
    if (areas.empty()) return {};
    const Node& a = *areas.front();
    return {a.number("data-x-min"), a.number("data-x-max"), a.number("data-y-min"), a.number("data-y-max"),
            a.number("data-x"),     a.number("data-y"),     a.number("data-width"), a.number("data-height")};
}

struct Pixel {
    double x, y;
};

std::vector<Pixel> polyline_points(const Node& polyline) {
    std::vector<Pixel> out;
    std::istringstream in(polyline.attr("points"));
    std::string pair;
    while (in >> pair) {
        const auto comma = pair.find(',');
        out.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
    }
    return out;
}

// ---------------------------------------------------------------------------------------------------------
// Charts for the tests.

PlotSeries line(const std::string& label, std::vector<double> x, std::vector<double> y, const std::string& css_class = "model") {
    PlotSeries s;
    s.label = label;
    s.colour = "#1f77b4";
    s.x = std::move(x);
    s.y = std::move(y);
    s.css_class = css_class;
    return s;
}

PlotSeries dots(const std::string& label, std::vector<double> x, std::vector<double> y) {
    PlotSeries s = line(label, std::move(x), std::move(y), "data");
    s.markers = true;
    return s;
}

LogLogPlot chart(std::vector<PlotSeries> series) {
    LogLogPlot p;
    p.title = "test chart";
    p.x_label = "cluster time \xCF\x84 [s]";
    p.y_label = "Allan deviation \xCF\x83(\xCF\x84) [mm]";
    p.series = std::move(series);
    return p;
}

const std::string kMinus = "\xE2\x88\x92", kTimes = "\xC3\x97";

std::string decade(int k) { return "10" + (k < 0 ? kMinus + std::to_string(-k) : std::to_string(k)); }

// ---------------------------------------------------------------------------------------------------------
// svg_plot.hpp

TEST(SvgPlot, IsAWellFormedSvgDocumentOfTheGivenSize) {
    LogLogPlot p = chart({dots("E", {1, 10, 100}, {1, 0.3, 0.1})});
    p.width = 640;
    p.height = 480;
    const std::string svg = allan::report::to_svg(p);
    EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>", 0), 0u);
    const auto root = parse_svg(svg);
    EXPECT_EQ(root->name, "svg");
    EXPECT_EQ(root->attr("xmlns"), "http://www.w3.org/2000/svg");
    EXPECT_EQ(root->attr("version"), "1.1");
    EXPECT_EQ(root->attr("width"), "640");
    EXPECT_EQ(root->attr("height"), "480");
    EXPECT_EQ(root->attr("viewBox"), "0 0 640 480");
    EXPECT_EQ(root->attr("font-family"), "sans-serif");
    EXPECT_EQ(texts_of(with_class(*root, "title")), std::vector<std::string>{"test chart"});
    EXPECT_EQ(texts_of(with_class(*root, "x-label")), std::vector<std::string>{"cluster time \xCF\x84 [s]"});
    EXPECT_EQ(texts_of(with_class(*root, "y-label")), std::vector<std::string>{"Allan deviation \xCF\x83(\xCF\x84) [mm]"});
}

TEST(SvgPlot, SmallDocumentsKeepAPlotBoxOfAtLeastHalfTheirSize) {
    for (const int size : {100, 150, 400}) {
        LogLogPlot p = chart({dots("E", {1, 10, 100}, {1, 0.3, 0.1})});
        p.width = size;
        p.height = size;
        const auto root = parse_svg(allan::report::to_svg(p));
        const Mapping m = mapping_of(*root);
        EXPECT_GE(m.width, size / 2.0) << size;
        EXPECT_GE(m.height, size / 2.0) << size;
        EXPECT_GE(m.left, 0);
        EXPECT_GE(m.top, 0);
        EXPECT_LE(m.left + m.width, size);
        EXPECT_LE(m.top + m.height, size);
    }
}

TEST(SvgPlot, DrawsOneGroupPerDrawableSeriesWithItsClassAndLabel) {
    PlotSeries unlabelled = line("", {1, 100}, {0.5, 0.05}, "component");
    PlotSeries nothing = line("all missing", {1, 2}, {kNaN, -1.0}, "model");
    const auto root = parse_svg(allan::report::to_svg(
        chart({dots("E", {1, 10, 100}, {1, 0.3, 0.1}), line("E: model", {1, 100}, {1, 0.1}), unlabelled, nothing})));
    const Node& area = *with_class(*root, "plot-area").at(0);
    std::vector<const Node*> series;
    for (const auto& c : area.children)
        if (c->name == "g") series.push_back(c.get());
    ASSERT_EQ(series.size(), 3u);  // the series with no drawable point is left out
    EXPECT_EQ(series[0]->attr("class"), "data");
    EXPECT_EQ(series[1]->attr("class"), "model");
    EXPECT_EQ(series[2]->attr("class"), "component");
    EXPECT_EQ(labels_of(series), (std::vector<std::string>{"E", "E: model", ""}));
    // The legend lists the labelled, drawn series only.
    EXPECT_EQ(legend_texts(*root), (std::vector<std::string>{"E", "E: model"}));
}

TEST(SvgPlot, ALineBreaksAtEveryValueALogAxisCannotShow) {
    // Runs: {1, 2}, {4, 5}, {7, 8}, {10}: broken by NaN, 0, a negative and a NaN x.
    const auto root = parse_svg(allan::report::to_svg(chart(
        {line("l", {1, 2, 3, 4, 5, 6, 7, 8, kNaN, 10}, {1, 2, kNaN, 4, 5, 0, 7, 8, 9, 10})})));
    const auto polylines = elements(group(*root, "model", "l"), "polyline");
    ASSERT_EQ(polylines.size(), 4u);
    const Mapping m = mapping_of(*root);
    const double xs[3][2] = {{1, 2}, {4, 5}, {7, 8}};
    for (int r = 0; r < 3; ++r) {
        const auto pts = polyline_points(*polylines[static_cast<std::size_t>(r)]);
        ASSERT_EQ(pts.size(), 2u);
        for (int k = 0; k < 2; ++k) {
            EXPECT_NEAR(pts[static_cast<std::size_t>(k)].x, m.px(xs[r][k]), kPixelTolerance);
            EXPECT_NEAR(pts[static_cast<std::size_t>(k)].y, m.py(xs[r][k]), kPixelTolerance);
        }
    }
    // A lone point is still drawn (a zero-length line with round caps: a dot).
    const auto lone = polyline_points(*polylines[3]);
    ASSERT_FALSE(lone.empty());
    for (const Pixel& p : lone) EXPECT_NEAR(p.x, m.px(10), kPixelTolerance);
    EXPECT_EQ(elements(*root, "circle").size(), 0u);
}

TEST(SvgPlot, MarkersAndBarsAreCounted) {
    PlotSeries d = dots("E", {1, 2, 4, 8, 16, 32}, {1, 0.8, kNaN, 0.5, 0.4, 0.3});
    d.y_lo = {0.9, 0.7, 0.6, kNaN, 0.35, 0.25};
    d.y_hi = {1.1, 0.9, 0.7, 0.6, kInf, 0.35};
    const auto root = parse_svg(allan::report::to_svg(chart({d})));
    const Node& g = group(*root, "data", "E");
    EXPECT_EQ(elements(g, "circle").size(), 5u);  // y NaN at x = 4: no marker
    EXPECT_EQ(elements(g, "polyline").size(), 0u);
    // Bars where lo and hi are both drawable (at x = 4 too: a bar needs no centre).
    const auto bars = with_class(g, "bar");
    EXPECT_EQ(bars.size(), 4u);
    // A bar runs from the pixel of lo to that of hi at the point's x.
    const Mapping m = mapping_of(*root);
    EXPECT_NE(bars[0]->attr("d").find("V"), std::string::npos);
    const std::string d0 = bars[0]->attr("d");
    double x = 0, lo = 0, hi = 0;
    ASSERT_EQ(std::sscanf(d0.c_str(), "M%lf %lfV%lf", &x, &lo, &hi), 3) << d0;
    EXPECT_NEAR(x, m.px(1), kPixelTolerance);
    EXPECT_NEAR(lo, m.py(0.9), kPixelTolerance);
    EXPECT_NEAR(hi, m.py(1.1), kPixelTolerance);
}

TEST(SvgPlot, MarkerCentresSitAtTheirLogMappedPixels) {
    const std::vector<double> x{0.02, 0.7, 3, 45, 610}, y{3e-3, 0.02, 0.9, 4, 0.05};
    const auto root = parse_svg(allan::report::to_svg(chart({dots("E", x, y)})));
    const Mapping m = mapping_of(*root);
    const auto circles = elements(group(*root, "data", "E"), "circle");
    ASSERT_EQ(circles.size(), x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_NEAR(circles[i]->number("cx"), m.px(x[i]), kPixelTolerance) << i;
        EXPECT_NEAR(circles[i]->number("cy"), m.py(y[i]), kPixelTolerance) << i;
    }
    // The plot area lies inside the document.
    EXPECT_GT(m.left, 0);
    EXPECT_GT(m.top, 0);
    EXPECT_LT(m.left + m.width, 800);
    EXPECT_LT(m.top + m.height, 600);
}

TEST(SvgPlot, RangesAreWholeDecadesAroundTheDataWithEveryDecadeLabelled) {
    const auto root = parse_svg(allan::report::to_svg(chart({dots("E", {0.3, 250}, {2e-3, 0.5})})));
    const Mapping m = mapping_of(*root);
    EXPECT_REL_NEAR(m.x_min, 0.1, 1e-12);
    EXPECT_REL_NEAR(m.x_max, 1000, 1e-12);
    EXPECT_REL_NEAR(m.y_min, 1e-3, 1e-12);
    EXPECT_REL_NEAR(m.y_max, 1, 1e-12);
    EXPECT_EQ(texts_of(with_class(*root, "x-tick-label")),
              (std::vector<std::string>{decade(-1), decade(0), decade(1), decade(2), decade(3)}));
    EXPECT_EQ(texts_of(with_class(*root, "y-tick-label")),
              (std::vector<std::string>{decade(-3), decade(-2), decade(-1), decade(0)}));
    // Each label sits at its decade, its exponent raised in a tspan.
    for (const Node* t : with_class(*root, "x-tick-label")) {
        EXPECT_NEAR(t->number("x"), m.px(t->number("data-value")), kPixelTolerance);
        ASSERT_EQ(t->children.size(), 1u);
        EXPECT_EQ(t->children[0]->name, "tspan");
    }
    // Minor ticks 2 … 9 per decade, unlabelled: 4 decades of x, 8 each, plus the 5 decades.
    const Node& x_axis = *with_class(*root, "x-axis").at(0);
    EXPECT_EQ(elements(x_axis, "line").size(), 4u * 8u + 5u);
    // A grid line at every decade.
    EXPECT_EQ(elements(*with_class(*root, "grid").at(0), "line").size(), 5u + 4u);
}

TEST(SvgPlot, IntervalBarsWidenTheRange) {
    PlotSeries d = dots("E", {1, 10}, {1, 5});
    d.y_lo = {0.5, 4};
    d.y_hi = {2, 50};
    const Mapping m = mapping_of(*parse_svg(allan::report::to_svg(chart({d}))));
    EXPECT_REL_NEAR(m.y_min, 0.1, 1e-12);
    EXPECT_REL_NEAR(m.y_max, 100, 1e-12);
}

TEST(SvgPlot, DataWithinAFractionOfADecadeGetTheNearestTicksInstead) {
    // 8 … 12 would fill 9 % of [1, 100]: the range is the ticks around the data, 8 … 20.
    const auto root = parse_svg(allan::report::to_svg(chart({dots("E", {1, 100}, {8, 12})})));
    const Mapping m = mapping_of(*root);
    EXPECT_REL_NEAR(m.y_min, 8, 1e-12);
    EXPECT_REL_NEAR(m.y_max, 20, 1e-12);
    // Only 10 and 20 are 1-2-5 ticks: too few labels, so every tick is labelled.
    EXPECT_EQ(texts_of(with_class(*root, "y-tick-label")),
              (std::vector<std::string>{"8" + kTimes + decade(0), "9" + kTimes + decade(0), decade(1), "2" + kTimes + decade(1)}));
    for (const Node* t : with_class(*root, "y-tick-label")) EXPECT_NEAR(t->number("y"), m.py(t->number("data-value")), kPixelTolerance);
    // 1.5 … 14: the ticks 1 … 20, labelled at 1, 2, 5, 10, 20.
    const auto wider = parse_svg(allan::report::to_svg(chart({dots("E", {1, 100}, {1.5, 14})})));
    EXPECT_EQ(texts_of(with_class(*wider, "y-tick-label")),
              (std::vector<std::string>{decade(0), "2" + kTimes + decade(0), "5" + kTimes + decade(0), decade(1), "2" + kTimes + decade(1)}));
    // All values on one tick: one tick either side.
    const Mapping one = mapping_of(*parse_svg(allan::report::to_svg(chart({dots("E", {1, 100}, {3, 3})}))));
    EXPECT_REL_NEAR(one.y_min, 2, 1e-12);
    EXPECT_REL_NEAR(one.y_max, 4, 1e-12);
    // Data filling more than half of one decade keep it: 2 … 8 in 1 … 10.
    const Mapping wide = mapping_of(*parse_svg(allan::report::to_svg(chart({dots("E", {1, 100}, {2, 8})}))));
    EXPECT_REL_NEAR(wide.y_min, 1, 1e-12);
    EXPECT_REL_NEAR(wide.y_max, 10, 1e-12);
}

TEST(SvgPlot, ManyDecadesAreLabelledSparselyAndStayReadable) {
    const auto root = parse_svg(allan::report::to_svg(chart({line("l", {1e-30, 1e30}, {1e-100, 1e100})})));
    const auto x = with_class(*root, "x-tick-label"), y = with_class(*root, "y-tick-label");
    EXPECT_GE(x.size(), 2u);
    EXPECT_GE(y.size(), 2u);
    const Mapping m = mapping_of(*root);
    for (std::size_t i = 1; i < x.size(); ++i) EXPECT_GE(x[i]->number("x") - x[i - 1]->number("x"), 40.0);
    for (std::size_t i = 1; i < y.size(); ++i) EXPECT_GE(y[i - 1]->number("y") - y[i]->number("y"), 18.0);
    EXPECT_REL_NEAR(m.y_min, 1e-100, 1e-12);
}

TEST(SvgPlot, TextIsEscaped) {
    LogLogPlot p = chart({dots("<&>", {1, 10}, {1, 2}), line("it's \"quoted\"", {1, 10}, {1, 2})});
    p.title = "a < b & c > d";
    p.x_label = "x <i>";
    const std::string svg = allan::report::to_svg(p);
    EXPECT_EQ(svg.find("<&>"), std::string::npos);
    EXPECT_EQ(svg.find("<i>"), std::string::npos);
    const auto root = parse_svg(svg);
    EXPECT_EQ(labels_of(with_class(*root, "data")), std::vector<std::string>{"<&>"});
    EXPECT_EQ(labels_of(with_class(*root, "model")), std::vector<std::string>{"it's \"quoted\""});
    EXPECT_EQ(legend_texts(*root), (std::vector<std::string>{"<&>", "it's \"quoted\""}));
    EXPECT_EQ(texts_of(with_class(*root, "title")), std::vector<std::string>{"a < b & c > d"});
    EXPECT_EQ(texts_of(with_class(*root, "x-label")), std::vector<std::string>{"x <i>"});
}

TEST(SvgPlot, TextXmlCannotHoldIsReplacedSoTheDocumentStaysWellFormed) {
    const std::string replacement = "\xEF\xBF\xBD";
    LogLogPlot p = chart({dots(std::string("bell\x07 bad\xC3 end\xFF"), {1, 10}, {1, 2})});
    p.title = std::string("nul\0here", 8);
    const auto root = parse_svg(allan::report::to_svg(p));
    EXPECT_EQ(labels_of(with_class(*root, "data")),
              std::vector<std::string>{"bell" + replacement + " bad" + replacement + " end" + replacement});
    EXPECT_EQ(texts_of(with_class(*root, "title")), std::vector<std::string>{"nul" + replacement + "here"});
}

TEST(SvgPlot, NoNonFiniteNumberReachesTheDocument) {
    PlotSeries d = dots("a", {kNaN, 1, 2, kInf, 4, -kInf, 1e-320}, {1, kInf, 2, 3, 4, 5, 6});
    d.y_lo = {kNaN, kNaN, 1, 1, -1, 1, 1};
    d.y_hi = {kInf, kInf, 3, 3, 5, 1, 1};
    std::string svg = allan::report::to_svg(chart({d, line("b", {1, 2, 4}, {kNaN, 1, 1e-310})}));
    std::transform(svg.begin(), svg.end(), svg.begin(), [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
    EXPECT_EQ(svg.find("nan"), std::string::npos);
    EXPECT_EQ(svg.find("inf"), std::string::npos);
}

TEST(SvgPlot, LegendSitsWhereItHidesNoData) {
    // Points crowd the top-right and top-left corners: the legend goes to the bottom.
    std::vector<double> x, y;
    for (int i = 0; i <= 20; ++i) {
        const double t = std::pow(10.0, i / 10.0);  // 1 … 100
        x.push_back(t);
        y.push_back(i < 5 || i > 15 ? 70 : 10);
    }
    y.front() = 1;
    y.back() = 100;  // the y range 1 … 100, most points just below its top
    const auto root = parse_svg(allan::report::to_svg(chart({dots("crowded data", x, y)})));
    const Node& box = *with_class(*root, "legend-box").at(0);
    const double bx = box.number("x"), by = box.number("y"), bw = box.number("width"), bh = box.number("height");
    for (const Node* c : elements(group(*root, "data", "crowded data"), "circle")) {
        const bool inside = c->number("cx") >= bx && c->number("cx") <= bx + bw && c->number("cy") >= by && c->number("cy") <= by + bh;
        EXPECT_FALSE(inside) << c->number("cx") << ", " << c->number("cy");
    }
    const Mapping m = mapping_of(*root);
    EXPECT_GT(by, m.top + m.height / 2);  // in the lower half
    // A box of its size in the top-right corner (inset 10 px), where it would go first, hides points.
    const double tx = m.left + m.width - 10 - bw, ty = m.top + 10;
    int hidden = 0;
    for (const Node* c : elements(group(*root, "data", "crowded data"), "circle"))
        hidden += c->number("cx") >= tx && c->number("cx") <= tx + bw && c->number("cy") >= ty && c->number("cy") <= ty + bh;
    EXPECT_GT(hidden, 0);
    EXPECT_GE(bx, m.left);
    EXPECT_LE(bx + bw, m.left + m.width);
}

// ---------------------------------------------------------------------------------------------------------
// Legend placement: inside a free corner, or in a column right of the plot area.

struct Rect {
    double x = 0, y = 0, width = 0, height = 0;
    double right() const { return x + width; }
    double bottom() const { return y + height; }
};

Rect legend_rect(const Node& root) {
    const auto boxes = with_class(root, "legend-box");
    EXPECT_EQ(boxes.size(), 1u);
    if (boxes.empty()) return {};
    const Node& b = *boxes.front();
    return {b.number("x"), b.number("y"), b.number("width"), b.number("height")};
}

/// The analysis plots' legend: per axis markers with bars, a model and three terms with long labels.
std::vector<PlotSeries> fifteen_series() {
    std::vector<PlotSeries> out;
    const std::vector<double> x{1, 2, 4, 8, 16, 32, 64, 128, 256, 512};
    const char* names[] = {"E", "N", "U"};
    for (int a = 0; a < 3; ++a) {
        std::vector<double> y, lo, hi, model;
        for (double t : x) {
            const double v = (a + 1) * 0.1 / std::sqrt(t) + 0.002 * std::sqrt(t);
            y.push_back(v), lo.push_back(0.8 * v), hi.push_back(1.25 * v), model.push_back(1.05 * v);
        }
        const std::string name = names[a];
        PlotSeries d = dots(name, x, y);
        d.y_lo = lo;
        d.y_hi = hi;
        out.push_back(d);
        out.push_back(line(name + ": model", x, model));
        for (const char* term : {": gm(tc=175.4, sigma=0.009123)", ": white(N=0.5)", ": rw(K=0.02341)"}) {
            std::vector<double> part;
            for (double v : model) part.push_back(0.5 * v);
            out.push_back(line(name + term, x, part, "component"));
        }
    }
    return out;
}

/// Every coordinate the legend draws, checked against a rectangle; text by its anchor and its right end
/// estimated at 0.6 em a character (the writer's own estimate, which the column is sized from).
void expect_legend_within(const Node& root, const Rect& r, const std::string& what) {
    const auto legends = with_class(root, "legend");
    ASSERT_EQ(legends.size(), 1u);
    const Node& legend = *legends.front();
    const double font = legend.number("font-size");
    const auto inside = [&](double x, double y) { return x >= r.x - 0.01 && x <= r.right() + 0.01 && y >= r.y - 0.01 && y <= r.bottom() + 0.01; };
    for (const Node* n : find_all(legend, [](const Node&) { return true; })) {
        if (n->name == "rect") {
            EXPECT_TRUE(inside(n->number("x"), n->number("y"))) << what;
            EXPECT_TRUE(inside(n->number("x") + n->number("width"), n->number("y") + n->number("height"))) << what;
        } else if (n->name == "line") {
            EXPECT_TRUE(inside(n->number("x1"), n->number("y1")) && inside(n->number("x2"), n->number("y2"))) << what;
        } else if (n->name == "circle") {
            const double cx = n->number("cx"), cy = n->number("cy"), rad = n->number("r");
            EXPECT_TRUE(inside(cx - rad, cy - rad) && inside(cx + rad, cy + rad)) << what;
        } else if (n->name == "text") {
            double glyphs = 0;
            for (char c : n->text) glyphs += (static_cast<unsigned char>(c) & 0xC0u) != 0x80u;
            EXPECT_TRUE(inside(n->number("x"), n->number("y") - font / 2)) << what << ": " << n->text;
            EXPECT_TRUE(inside(n->number("x") + 0.6 * font * glyphs, n->number("y") + font / 2)) << what << ": " << n->text;
        }
    }
}

TEST(SvgPlot, ALegendOfFifteenEntriesGoesInAColumnRightOfThePlotArea) {
    const LogLogPlot p = chart(fifteen_series());
    const auto root = parse_svg(allan::report::to_svg(p));
    const Mapping m = mapping_of(*root);
    const Rect legend = legend_rect(*root);
    EXPECT_GT(legend.x, m.left + m.width);  // wholly right of the plot area …
    EXPECT_LE(legend.right(), 800);         // … and inside the document
    EXPECT_GE(legend.y, 0);
    EXPECT_LE(legend.bottom(), 600);
    expect_legend_within(*root, legend, "800 x 600");
    expect_legend_within(*root, {m.left + m.width, 0, 800 - m.left - m.width, 600}, "right of the plot area");
    EXPECT_GE(m.width, 0.55 * 800 - 0.01);  // the plot area keeps 55 % of the width
    // At 800 x 600 every entry is there, whole, and readable.
    std::vector<std::string> labels;
    for (const PlotSeries& s : p.series) labels.push_back(s.label);
    EXPECT_EQ(legend_texts(*root), labels);
    EXPECT_GE(with_class(*root, "legend").at(0)->number("font-size"), 11.0);
    EXPECT_TRUE(with_class(*root, "legend-more").empty());
    // The narrower plot area still maps the data: markers sit at their pixels inside it.
    const auto circles = elements(group(*root, "data", "U"), "circle");
    ASSERT_EQ(circles.size(), p.series[10].x.size());
    for (std::size_t i = 0; i < circles.size(); ++i) {
        EXPECT_NEAR(circles[i]->number("cx"), m.px(p.series[10].x[i]), kPixelTolerance) << i;
        EXPECT_NEAR(circles[i]->number("cy"), m.py(p.series[10].y[i]), kPixelTolerance) << i;
        EXPECT_LE(circles[i]->number("cx"), m.left + m.width + kPixelTolerance);
    }
}

TEST(SvgPlot, AFewEntriesGoInTheColumnWhenEveryCornerWouldHideData) {
    // A 41 x 41 grid of points, 1/20 decade apart, fills the plot area: no corner is free.
    std::vector<double> x, y;
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j) x.push_back(std::pow(10.0, i / 20.0)), y.push_back(std::pow(10.0, j / 20.0));
    const auto root = parse_svg(allan::report::to_svg(chart({dots("grid", x, y), line("diagonal", {1, 100}, {1, 100})})));
    const Mapping m = mapping_of(*root);
    const Rect legend = legend_rect(*root);
    EXPECT_GT(legend.x, m.left + m.width);
    EXPECT_LE(legend.right(), 800);
    EXPECT_EQ(legend_texts(*root), (std::vector<std::string>{"grid", "diagonal"}));
}

TEST(SvgPlot, TwoEntriesStayInsideAFreeCornerOfAnUnnarrowedPlotArea) {
    // Falling data leave the top-right corner free: the legend goes there, inset 10 px, as it always has.
    const std::vector<double> x{1, 3, 10, 30, 100}, y{100, 30, 10, 3, 1};
    const auto root = parse_svg(allan::report::to_svg(chart({dots("E", x, y), line("E: model", x, y)})));
    const Mapping m = mapping_of(*root);
    const Rect legend = legend_rect(*root);
    EXPECT_NEAR(legend.right(), m.left + m.width - 10, kPixelTolerance);
    EXPECT_NEAR(legend.y, m.top + 10, kPixelTolerance);
    expect_legend_within(*root, {m.left, m.top, m.width, m.height}, "inside the plot area");
    EXPECT_EQ(with_class(*root, "legend").at(0)->attr("font-size"), "12.00");
    // The plot area is the one a chart without a legend gets.
    PlotSeries unlabelled = dots("", x, y);
    const Mapping bare = mapping_of(*parse_svg(allan::report::to_svg(chart({unlabelled}))));
    EXPECT_EQ(m.width, bare.width);
    EXPECT_EQ(m.height, bare.height);
}

TEST(SvgPlot, AtFourHundredByThreeHundredNoPartOfAFifteenEntryLegendLeavesTheDocument) {
    LogLogPlot p = chart(fifteen_series());
    p.width = 400;
    p.height = 300;
    const auto root = parse_svg(allan::report::to_svg(p));
    EXPECT_EQ(root->attr("viewBox"), "0 0 400 300");
    const Mapping m = mapping_of(*root);
    const Rect legend = legend_rect(*root);
    expect_legend_within(*root, {0, 0, 400, 300}, "viewBox");
    expect_legend_within(*root, legend, "legend box");
    EXPECT_GT(legend.x, m.left + m.width);
    EXPECT_LE(legend.bottom(), m.top + m.height + kPixelTolerance);  // clear of the x axis' labels
    EXPECT_GE(with_class(*root, "legend").at(0)->number("font-size"), 9.0);
    // Rows that do not fit are left out for one "…" row; a shortened label ends in "…" and keeps its
    // whole text as a tooltip.
    const auto texts = legend_texts(*root);
    const auto more = with_class(*root, "legend-more");
    ASSERT_LE(more.size(), 1u);
    EXPECT_EQ(more.empty(), texts.size() == p.series.size());
    if (!more.empty()) {
        EXPECT_EQ(elements(*more[0], "text").at(0)->text, "\xE2\x80\xA6");
    }
    ASSERT_GE(texts.size(), 10u);
    const auto entries = with_class(*root, "legend-entry");
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const std::string& label = p.series[i].label;
        const std::string shown = elements(*entries[i], "text").at(0)->text;
        const auto titles = elements(*entries[i], "title");
        if (shown == label) {
            EXPECT_TRUE(titles.empty()) << label;
            continue;
        }
        const std::string ellipsis = "\xE2\x80\xA6", stem = shown.substr(0, shown.size() - ellipsis.size());
        EXPECT_EQ(shown.substr(stem.size()), ellipsis) << shown;
        EXPECT_EQ(label.rfind(stem, 0), 0u) << shown << " is not a start of " << label;
        ASSERT_EQ(titles.size(), 1u) << label;
        EXPECT_EQ(titles[0]->text, label);
    }
}

TEST(SvgPlot, LegendEntriesShowTheirSeriesStyle) {
    PlotSeries dashed = line("dashed", {1, 10}, {1, 2});
    dashed.stroke = Stroke::dashed;
    PlotSeries dotted = line("dotted", {1, 10}, {2, 3});
    dotted.stroke = Stroke::dotted;
    const auto root = parse_svg(allan::report::to_svg(chart({dots("data", {1, 10}, {1, 2}), line("solid", {1, 10}, {1, 3}), dashed, dotted})));
    const auto entries = with_class(*root, "legend-entry");
    ASSERT_EQ(entries.size(), 4u);
    EXPECT_EQ(elements(*entries[0], "circle").size(), 1u);
    EXPECT_EQ(elements(*entries[0], "line").size(), 0u);
    std::vector<std::string> dashes;
    for (std::size_t i = 1; i < 4; ++i) {
        const auto l = elements(*entries[i], "line");
        ASSERT_EQ(l.size(), 1u);
        dashes.push_back(l[0]->attr("stroke-dasharray"));
    }
    EXPECT_EQ(dashes[0], "none");
    EXPECT_NE(dashes[1], "none");
    EXPECT_NE(dashes[2], "none");
    EXPECT_NE(dashes[1], dashes[2]);
    // The series' own line has the same dash pattern as its legend sample.
    EXPECT_EQ(elements(group(*root, "model", "dashed"), "polyline").at(0)->attr("stroke-dasharray"), dashes[1]);
}

TEST(SvgPlot, AnEmptyColourTakesThePaletteColourOfItsIndex) {
    PlotSeries a = line("a", {1, 10}, {1, 2}), b = line("b", {1, 10}, {2, 3});
    a.colour.clear();
    b.colour.clear();
    const auto root = parse_svg(allan::report::to_svg(chart({a, b})));
    EXPECT_EQ(group(*root, "model", "a").attr("stroke"), "#1f77b4");
    EXPECT_EQ(group(*root, "model", "b").attr("stroke"), "#ff7f0e");
    EXPECT_EQ(allan::report::palette_colour(2), "#2ca02c");
    EXPECT_EQ(allan::report::palette_colour(10), "#1f77b4");
}

TEST(SvgPlot, InvalidChartsThrow) {
    const LogLogPlot good = chart({dots("E", {1, 10}, {1, 2})});
    LogLogPlot p = good;
    p.width = 99;
    EXPECT_THROW(allan::report::to_svg(p), allan::invalid_argument);
    p = good;
    p.height = 0;
    EXPECT_THROW(allan::report::to_svg(p), allan::invalid_argument);
    p = good;
    p.series[0].y.push_back(3);
    EXPECT_THROW(allan::report::to_svg(p), allan::invalid_argument);
    p = good;
    p.series[0].y_lo = {1};
    p.series[0].y_hi = {1};
    EXPECT_THROW(allan::report::to_svg(p), allan::invalid_argument);
    p = good;
    p.series[0].y_lo = {1, 1};  // y_hi missing
    EXPECT_THROW(allan::report::to_svg(p), allan::invalid_argument);
    p = good;
    p.series[0].width = kNaN;
    EXPECT_THROW(allan::report::to_svg(p), allan::invalid_argument);
    p = chart({line("none", {1, 2}, {kNaN, 0}), line("negative x", {-1, -2}, {1, 2})});
    EXPECT_THROW(allan::report::to_svg(p), allan::invalid_argument);
    EXPECT_THROW(allan::report::to_svg(chart({})), allan::invalid_argument);
    try {
        p = good;
        p.series[0].y = {1};
        allan::report::to_svg(p);
        FAIL() << "no exception";
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("series 1 ('E')"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(allan::report::to_svg(good));
}

TEST(SvgPlot, WriteSvgWritesTheDocument) {
    const LogLogPlot p = chart({dots("E", {1, 10}, {1, 2})});
    const std::string path = allan::test::scratch_path("svg_plot.svg");
    allan::report::write_svg(p, path);
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::remove(path.c_str());
    const auto root = parse_svg(text);
    EXPECT_EQ(root->name, "svg");
    EXPECT_EQ(labels_of(with_class(*root, "data")), std::vector<std::string>{"E"});
}

TEST(SvgPlot, WriteSvgToAnUnwritablePathThrowsNamingIt) {
    const std::string path = "/nonexistent-allan-folder/plot.svg";
    try {
        allan::report::write_svg(chart({dots("E", {1, 10}, {1, 2})}), path);
        FAIL() << "no exception";
    } catch (const allan::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot create a file in its folder", 0), 0u) << e.what();
    }
    // A bad chart throws before the file is made.
    const std::string scratch = allan::test::scratch_path("never_written.svg");
    EXPECT_THROW(allan::report::write_svg(chart({}), scratch), allan::invalid_argument);
    EXPECT_FALSE(std::ifstream(scratch).good());
}

// ---------------------------------------------------------------------------------------------------------
// analysis_plots.hpp

constexpr double kTau0 = 1.0;              // s
constexpr std::int64_t kSamples = 20000;
const allan::WhiteNoise kWhite{0.5};       // mm/√Hz
const allan::GaussMarkov kGm{20.0, 1.0};   // Tc 20 s, σ 1 mm

allan::Model truth() { return allan::Model{{kWhite, kGm}}; }

/// E, N, U curves of white + GM series (mm), each with the true model.
std::vector<allan::report::AxisCurve> enu_curves(bool with_model = true) {
    std::vector<allan::report::AxisCurve> axes;
    const char* names[] = {"E", "N", "U"};
    for (std::uint64_t i = 0; i < 3; ++i) {
        const Eigen::VectorXd y = allan::simulate(truth(), kTau0, kSamples, 11 + i);
        axes.push_back({names[i], allan::overlapping_avar(y, kTau0, allan::TauGrid::octave()),
                        with_model ? std::optional<allan::Model>(truth()) : std::nullopt});
    }
    return axes;
}

std::size_t finite_intervals(const allan::Curve& c) {
    return static_cast<std::size_t>(std::count_if(c.begin(), c.end(), [](const allan::CurvePoint& p) {
        return std::isfinite(p.ci_lo) && std::isfinite(p.ci_hi) && p.ci_lo > 0;
    }));
}

TEST(AllanDeviationPlot, DrawsDataModelAndEachTermPerAxisInTheAxisColour) {
    const auto axes = enu_curves();
    const auto root = parse_svg(allan::report::to_svg(allan::report::allan_deviation_plot(axes, kTau0, "mm", "ENU")));
    EXPECT_EQ(labels_of(with_class(*root, "data")), (std::vector<std::string>{"E", "N", "U"}));
    EXPECT_EQ(labels_of(with_class(*root, "model")), (std::vector<std::string>{"E: model", "N: model", "U: model"}));
    EXPECT_EQ(labels_of(with_class(*root, "component")),
              (std::vector<std::string>{"E: white(N=0.5)", "E: gm(tc=20, sigma=1)", "N: white(N=0.5)", "N: gm(tc=20, sigma=1)",
                                        "U: white(N=0.5)", "U: gm(tc=20, sigma=1)"}));
    const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c"};
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string& name = axes[i].name;
        const Node& data = group(*root, "data", name);
        EXPECT_EQ(data.attr("stroke"), colours[i]);
        EXPECT_EQ(group(*root, "model", name + ": model").attr("stroke"), colours[i]);
        EXPECT_EQ(group(*root, "component", name + ": gm(tc=20, sigma=1)").attr("stroke"), colours[i]);
        EXPECT_EQ(elements(data, "circle").size(), axes[i].curve.size());
        EXPECT_EQ(with_class(data, "bar").size(), finite_intervals(axes[i].curve));
        EXPECT_GT(finite_intervals(axes[i].curve), 0u);
        // The model solid, its terms dashed.
        EXPECT_EQ(elements(group(*root, "model", name + ": model"), "polyline").at(0)->attr("stroke-dasharray"), "none");
        EXPECT_NE(elements(group(*root, "component", name + ": white(N=0.5)"), "polyline").at(0)->attr("stroke-dasharray"), "none");
    }
    EXPECT_EQ(texts_of(with_class(*root, "x-label")), std::vector<std::string>{"cluster time \xCF\x84 [s]"});
    EXPECT_EQ(texts_of(with_class(*root, "y-label")), std::vector<std::string>{"Allan deviation \xCF\x83(\xCF\x84) [mm]"});
    EXPECT_EQ(texts_of(with_class(*root, "title")), std::vector<std::string>{"ENU"});
}

TEST(AllanDeviationPlot, ModelLinesFollowTheExactSampledCurvesToTheLargestTau) {
    const auto axes = enu_curves();
    const auto root = parse_svg(allan::report::to_svg(allan::report::allan_deviation_plot(axes, kTau0, "mm", "ENU")));
    const Mapping map = mapping_of(*root);
    const std::int64_t m_max = axes[0].curve.points.back().m;
    const auto model = polyline_points(*elements(group(*root, "model", "E: model"), "polyline").back());
    ASSERT_FALSE(model.empty());
    const double total = std::sqrt(allan::avar_discrete(kWhite, m_max, kTau0) + allan::avar_discrete(kGm, m_max, kTau0));
    EXPECT_NEAR(model.back().x, map.px(static_cast<double>(m_max) * kTau0), kPixelTolerance);
    EXPECT_NEAR(model.back().y, map.py(total), kPixelTolerance);
    // It starts at m = 1, where the sampled GM differs from the continuous form.
    const double first = std::sqrt(allan::avar_discrete(kWhite, 1, kTau0) + allan::avar_discrete(kGm, 1, kTau0));
    EXPECT_NEAR(model.front().x, map.px(kTau0), kPixelTolerance);
    EXPECT_NEAR(model.front().y, map.py(first), kPixelTolerance);
    const auto gm = polyline_points(*elements(group(*root, "component", "E: gm(tc=20, sigma=1)"), "polyline").back());
    ASSERT_FALSE(gm.empty());
    EXPECT_NEAR(gm.back().y, map.py(std::sqrt(allan::avar_discrete(kGm, m_max, kTau0))), kPixelTolerance);
}

TEST(AllanDeviationPlot, ModelIsSampledAtIntegerClusterSizesAboutFortyPerDecade) {
    const auto axes = enu_curves();
    const LogLogPlot plot = allan::report::allan_deviation_plot(axes, kTau0, "mm", "ENU");
    const auto model = std::find_if(plot.series.begin(), plot.series.end(), [](const PlotSeries& s) { return s.css_class == "model"; });
    ASSERT_NE(model, plot.series.end());
    const double m_max = static_cast<double>(axes[0].curve.points.back().m);
    ASSERT_GE(model->x.size(), 2u);
    EXPECT_EQ(model->x.front(), kTau0);
    EXPECT_EQ(model->x.back(), m_max * kTau0);
    const double step = std::pow(10.0, 1.0 / allan::report::model_points_per_decade);
    for (std::size_t i = 1; i < model->x.size(); ++i) {
        const double m = model->x[i] / kTau0;
        EXPECT_EQ(m, std::round(m));
        EXPECT_GT(model->x[i], model->x[i - 1]);
        if (m > 100) {
            EXPECT_LE(model->x[i] / model->x[i - 1], step * 1.01) << m;
        }
    }
}

TEST(AllanDeviationPlot, AxesWithoutAModelHaveDataOnly) {
    const auto root = parse_svg(allan::report::to_svg(allan::report::allan_deviation_plot(enu_curves(false), kTau0, "m", "")));
    EXPECT_EQ(with_class(*root, "data").size(), 3u);
    EXPECT_EQ(with_class(*root, "model").size(), 0u);
    EXPECT_EQ(with_class(*root, "component").size(), 0u);
    EXPECT_EQ(texts_of(with_class(*root, "y-label")), std::vector<std::string>{"Allan deviation \xCF\x83(\xCF\x84) [m]"});
}

TEST(AllanDeviationPlot, BadArgumentsThrow) {
    const auto axes = enu_curves();
    EXPECT_THROW(allan::report::allan_deviation_plot(axes, 0.0, "mm", ""), allan::invalid_argument);
    EXPECT_THROW(allan::report::allan_deviation_plot(axes, kNaN, "mm", ""), allan::invalid_argument);
    EXPECT_THROW(allan::report::allan_deviation_plot({}, kTau0, "mm", ""), allan::invalid_argument);
    EXPECT_THROW(allan::report::allan_deviation_plot(axes, 2 * kTau0, "mm", ""), allan::invalid_argument);  // curve at 1 s
}

TEST(TermLabel, IsTheSpecToFourSignificantDigits) {
    EXPECT_EQ(allan::report::term_label(allan::GaussMarkov{175.4321, 0.009123456}), "gm(tc=175.4, sigma=0.009123)");
    EXPECT_EQ(allan::report::term_label(allan::Sinusoid{2, 0.001}), "sine(A=2, f=0.001)");
    EXPECT_EQ(allan::report::term_label(allan::RateRamp{-1.5e-7}), "ramp(R=-1.5e-07)");
}

allan::report::AxisPsd simulated_psd(const std::string& name, const allan::Model& model, std::uint64_t seed) {
    const Eigen::VectorXd y = allan::simulate(truth(), kTau0, kSamples, seed);
    return {name, allan::welch_psd(y, kTau0), model};
}

TEST(PsdPlot, LeavesOutTermsWithoutADensityAndDrawsTheRest) {
    allan::Model with_ramp = truth();
    with_ramp.terms.push_back(allan::RateRamp{1e-3});
    with_ramp.terms.push_back(allan::Sinusoid{0.1, 0.01});
    const std::vector<allan::report::AxisPsd> axes{simulated_psd("E", with_ramp, 5), simulated_psd("N", truth(), 6)};
    LogLogPlot plot;
    ASSERT_NO_THROW(plot = allan::report::psd_plot(axes, kTau0, "mm", "PSD"));
    const auto root = parse_svg(allan::report::to_svg(plot));
    EXPECT_EQ(labels_of(with_class(*root, "data")), (std::vector<std::string>{"E", "N"}));
    EXPECT_EQ(labels_of(with_class(*root, "model")), (std::vector<std::string>{"E: model", "N: model"}));
    EXPECT_EQ(labels_of(with_class(*root, "component")),
              (std::vector<std::string>{"E: white(N=0.5)", "E: gm(tc=20, sigma=1)", "N: white(N=0.5)", "N: gm(tc=20, sigma=1)"}));
    EXPECT_EQ(elements(group(*root, "data", "E"), "circle").size(), axes[0].psd.points.size());
    EXPECT_EQ(with_class(group(*root, "data", "E"), "bar").size(), axes[0].psd.points.size());
    // The total at the highest frequency: 2N² + 4σ²Tc/(1 + (2πfTc)²) (docs/design.md §2), the ramp and the
    // sine left out.
    const Mapping map = mapping_of(*root);
    const double f = axes[0].psd.points.back().f, w = 2 * 3.141592653589793 * f * kGm.tc;
    const double expected = 2 * kWhite.N * kWhite.N + 4 * kGm.sigma * kGm.sigma * kGm.tc / (1 + w * w);
    const auto model = polyline_points(*elements(group(*root, "model", "E: model"), "polyline").back());
    ASSERT_FALSE(model.empty());
    EXPECT_NEAR(model.back().x, map.px(f), kPixelTolerance);
    EXPECT_NEAR(model.back().y, map.py(expected), kPixelTolerance);
    EXPECT_NEAR(model.front().x, map.px(axes[0].psd.points.front().f), kPixelTolerance);
    EXPECT_EQ(texts_of(with_class(*root, "x-label")), std::vector<std::string>{"frequency f [Hz]"});
    EXPECT_EQ(texts_of(with_class(*root, "y-label")), std::vector<std::string>{"PSD [mm\xC2\xB2/Hz]"});
}

TEST(PsdPlot, AModelOfOnlyARampDrawsTheDataAlone) {
    const std::vector<allan::report::AxisPsd> axes{simulated_psd("U", allan::Model{{allan::RateRamp{1e-3}}}, 7)};
    const auto root = parse_svg(allan::report::to_svg(allan::report::psd_plot(axes, kTau0, "m/s", "")));
    EXPECT_EQ(with_class(*root, "data").size(), 1u);
    EXPECT_EQ(with_class(*root, "model").size(), 0u);
    EXPECT_EQ(texts_of(with_class(*root, "y-label")), std::vector<std::string>{"PSD [(m/s)\xC2\xB2/Hz]"});
}

TEST(PsdPlot, QuantizationUsesTheSampleInterval) {
    const std::vector<allan::report::AxisPsd> axes{simulated_psd("E", allan::Model{{allan::Quantization{0.2}}}, 8)};
    const LogLogPlot plot = allan::report::psd_plot(axes, kTau0, "mm", "");
    const auto model = std::find_if(plot.series.begin(), plot.series.end(), [](const PlotSeries& s) { return s.css_class == "model"; });
    ASSERT_NE(model, plot.series.end());
    const double f = model->x.back(), w = 2 * 3.141592653589793 * f;
    EXPECT_REL_NEAR(model->y.back(), 2 * 0.2 * 0.2 * kTau0 * w * w, 1e-12);  // 2Q²τ0(2πf)², IEEE 952 Annex C
    EXPECT_THROW(allan::report::psd_plot(axes, 0.5, "mm", ""), allan::invalid_argument);  // PSD made at 1 s
}

}  // namespace
