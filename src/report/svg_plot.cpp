#include <allan/error.hpp>
#include <allan/io/output_file.hpp>
#include <allan/report/svg_plot.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

namespace allan::report {
namespace {

// ---------------------------------------------------------------------------------------------------------
// Constants of the drawing, in px unless said otherwise.

constexpr double kSmallest = 1e-300, kLargest = 1e300;  // a log axis stays where 10^k is a normal double
constexpr int kMinSize = 100;
constexpr double kMinDecadeFill = 0.5;  // data filling less of the whole-decade range get a sub-decade range
constexpr double kTickSlack = 1e-9;     // relative: a value this close to a tick counts as on it

struct Margins {
    double left, right, top, bottom;
};
constexpr Margins kMargins{80, 24, 40, 58};
constexpr double kMinBoxShare = 0.5;  // of the document's width and height left to the plot box, at least

constexpr double kTitleFont = 14, kLabelFont = 13, kTickFont = 12, kExponentFont = 9, kLegendFont = 12;
constexpr double kGlyphWidth = 0.6;  // mean advance of a sans-serif glyph [em], to size the legend box
constexpr double kMajorTick = 6, kMinorTick = 3, kTickLabelGap = 4;
constexpr double kMinXLabelGap = 44, kMinYLabelGap = 20;  // least spacing of decade labels
constexpr double kMinMinorTickDecade = 60;                // px per decade below which minor ticks are left out
constexpr long kMinSubDecadeLabels = 3;                    // fewer 1-2-5 labels than this: every tick labelled
constexpr double kMarkerRadius = 3, kCapHalfWidth = 3, kBarWidth = 1;
constexpr double kLegendPad = 8, kLegendRow = 18, kLegendSample = 28, kLegendGap = 6, kLegendInset = 10;  // at kLegendFont
constexpr double kMinLegendFont = 9, kLegendFontStep = 0.5;  // a legend that does not fit shrinks to this, at most
constexpr double kFitSlack = 1e-6;                           // a legend this much too large still fits (rounding)
constexpr double kEllipsisWidth = 1.0;                       // of "…" [em], more than kGlyphWidth: it is wide
constexpr std::size_t kMaxInsideEntries = 6;                 // more entries than this: the legend goes in a column
constexpr double kColumnGap = 8, kColumnEdge = 6;            // column legend: from the plot area, from the right edge
constexpr double kMinColumnBoxShare = 0.55;                  // of the document's width the column leaves the plot area
constexpr double kMinColumnGlyphs = 4;                       // characters a column must hold at kMinLegendFont
constexpr double kDash[2] = {4, 2.5}, kDot[2] = {1, 2};  // dash and gap, in stroke widths

constexpr const char* kInk = "#222222";
constexpr const char* kGridColour = "#dddddd";
constexpr const char* kMinus = "\xE2\x88\x92";        // U+2212, a typographic minus for exponents
constexpr const char* kTimes = "\xC3\x97";            // U+00D7
constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD
constexpr const char* kEllipsis = "\xE2\x80\xA6";     // U+2026

// ---------------------------------------------------------------------------------------------------------
// Text of numbers and of XML.

/// Pixel coordinates to 1/100 px, locale-free.
std::string px(double v) {
    ALLAN_ASSERT(std::isfinite(v));
    char buf[64];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
    std::string s(buf, r.ptr);
#else
    std::snprintf(buf, sizeof buf, "%.2f", v);
    std::string s(buf);
#endif
    return s == "-0.00" ? "0.00" : s;
}

/// Data values: the shortest text that reads back exactly.
std::string exact(double v) {
    ALLAN_ASSERT(std::isfinite(v));
    char buf[64];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
#else
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
#endif
}

/// Length of the valid UTF-8 sequence of a character XML allows at s[i], 0 if there is none.
std::size_t xml_char_length(std::string_view s, std::size_t i) {
    const auto byte = [&s](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned lead = byte(i);
    if (lead < 0x80) return lead >= 0x20 || lead == '\t' || lead == '\n' || lead == '\r' ? 1 : 0;
    std::size_t n = 0;
    unsigned cp = 0;
    if (lead >= 0xC2 && lead <= 0xDF) n = 2, cp = lead & 0x1Fu;
    else if (lead >= 0xE0 && lead <= 0xEF) n = 3, cp = lead & 0x0Fu;
    else if (lead >= 0xF0 && lead <= 0xF4) n = 4, cp = lead & 0x07u;
    else return 0;
    if (i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k) {
        if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
        cp = (cp << 6) | (byte(i + k) & 0x3Fu);
    }
    const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
    const bool excluded = (cp >= 0xD800 && cp <= 0xDFFF) || cp == 0xFFFE || cp == 0xFFFF || cp > 0x10FFFF;  // XML 1.0 §2.2
    return overlong || excluded ? 0 : n;
}

/// Text fit for XML content and attribute values: markup characters escaped, anything XML 1.0 does not
/// allow (invalid UTF-8, control characters) replaced by U+FFFD, so that any label gives a well-formed file.
std::string xml_escape(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size();) {
        switch (s[i]) {
            case '&': out += "&amp;"; ++i; continue;
            case '<': out += "&lt;"; ++i; continue;
            case '>': out += "&gt;"; ++i; continue;
            case '"': out += "&quot;"; ++i; continue;
            case '\'': out += "&apos;"; ++i; continue;
            default: break;
        }
        const std::size_t n = xml_char_length(s, i);
        if (n == 0) {
            out += kReplacement;
            ++i;
        } else {
            out.append(s, i, n);
            i += n;
        }
    }
    return out;
}

/// Characters of a UTF-8 text (its bytes that do not continue a sequence), to estimate its width.
double glyphs(std::string_view s) {
    return static_cast<double>(std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0u) != 0x80u; }));
}

// ---------------------------------------------------------------------------------------------------------
// A minimal SVG writer: attribute values are always escaped.

using Attributes = std::initializer_list<std::pair<const char*, std::string>>;

class Document {
public:
    void open(const char* name, Attributes attributes) { tag(name, attributes, ">\n"); }
    void close(const char* name) { out_ += std::string("</") + name + ">\n"; }
    void empty(const char* name, Attributes attributes) { tag(name, attributes, "/>\n"); }
    /// An element whose content is `markup`, already valid XML (escaped text and tspans).
    void with_markup(const char* name, Attributes attributes, const std::string& markup) {
        tag(name, attributes, ">");
        out_ += markup;
        close(name);
    }
    void raw(const std::string& text) { out_ += text; }
    std::string take() { return std::move(out_); }

private:
    void tag(const char* name, Attributes attributes, const char* end) {
        out_ += '<';
        out_ += name;
        for (const auto& [key, value] : attributes) out_ += std::string(" ") + key + "=\"" + xml_escape(value) + '"';
        out_ += end;
    }
    std::string out_;
};

// ---------------------------------------------------------------------------------------------------------
// Checks.

[[noreturn]] void fail(const std::string& what) { detail::throw_invalid_argument("to_svg: " + what); }

std::string describe(const PlotSeries& s, std::size_t i) {
    return "series " + std::to_string(i + 1) + (s.label.empty() ? "" : " ('" + s.label + "')");
}

void check_sizes(const PlotSeries& s, std::size_t i) {
    const std::string n = std::to_string(s.x.size());
    if (s.y.size() != s.x.size()) fail(describe(s, i) + ": y has " + std::to_string(s.y.size()) + " values, x has " + n);
    const bool no_bars = s.y_lo.empty() && s.y_hi.empty();
    if (!no_bars && (s.y_lo.size() != s.x.size() || s.y_hi.size() != s.x.size()))
        fail(describe(s, i) + ": y_lo and y_hi have " + std::to_string(s.y_lo.size()) + " and " +
             std::to_string(s.y_hi.size()) + " values; both must be empty or have x's " + n);
    if (!(std::isfinite(s.width) && s.width > 0)) fail(describe(s, i) + ": the stroke width must be finite and > 0");
}

void check(const LogLogPlot& plot) {
    if (plot.width < kMinSize || plot.height < kMinSize)
        fail("the width and height must be at least " + std::to_string(kMinSize) + " px, got " + std::to_string(plot.width) +
             " x " + std::to_string(plot.height));
    for (std::size_t i = 0; i < plot.series.size(); ++i) check_sizes(plot.series[i], i);
}

// ---------------------------------------------------------------------------------------------------------
// What is drawable, and the axis ranges it spans.

bool drawable(double v) { return v >= kSmallest && v <= kLargest; }  // false for NaN, 0, negatives, ±inf

bool point_drawable(const PlotSeries& s, std::size_t i) { return drawable(s.x[i]) && drawable(s.y[i]); }

bool bar_drawable(const PlotSeries& s, std::size_t i) {
    return !s.y_lo.empty() && drawable(s.x[i]) && drawable(s.y_lo[i]) && drawable(s.y_hi[i]);
}

struct Extent {
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
    bool empty() const { return lo > hi; }
};

struct Extents {
    Extent x, y;
};

Extents extents_of(const LogLogPlot& plot) {
    Extents e;
    for (const PlotSeries& s : plot.series)
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            if (point_drawable(s, i)) e.x.add(s.x[i]), e.y.add(s.y[i]);
            if (bar_drawable(s, i)) e.x.add(s.x[i]), e.y.add(s.y_lo[i]), e.y.add(s.y_hi[i]);
        }
    return e;
}

double power_of_ten(int k) { return std::pow(10.0, static_cast<double>(k)); }

/// A tick value d·10^k, d = 1 … 9.
struct TickValue {
    int digit = 1, exponent = 0;
    double value() const { return digit * power_of_ten(exponent); }
    double decades() const { return exponent + std::log10(static_cast<double>(digit)); }
};

TickValue tick_at_or_below(double v) {
    int k = static_cast<int>(std::floor(std::log10(v)));
    double d = std::floor(v / power_of_ten(k) * (1 + kTickSlack));
    if (d < 1) --k, d = std::floor(v / power_of_ten(k) * (1 + kTickSlack));  // log10 rounded up to a whole k
    if (d > 9) ++k, d = 1;
    return {static_cast<int>(d), k};
}

TickValue tick_at_or_above(double v) {
    int k = static_cast<int>(std::floor(std::log10(v)));
    double d = std::ceil(v / power_of_ten(k) * (1 - kTickSlack));
    if (d < 1) d = 1;
    if (d > 9) ++k, d = 1;
    return {static_cast<int>(d), k};
}

TickValue tick_before(TickValue t) { return t.digit == 1 ? TickValue{9, t.exponent - 1} : TickValue{t.digit - 1, t.exponent}; }
TickValue tick_after(TickValue t) { return t.digit == 9 ? TickValue{1, t.exponent + 1} : TickValue{t.digit + 1, t.exponent}; }

/// One log axis: its ends in data units and in decades, and whether they are whole decades.
struct LogRange {
    double min = 1, max = 10;
    bool whole_decades = true;
    double log_min() const { return std::log10(min); }
    double log_max() const { return std::log10(max); }
};

/// Whole decades around the data, unless the data would fill less than kMinDecadeFill of them: then the
/// nearest ticks d·10^k outside the data (one tick further each way when all values sit on one tick).
LogRange range_of(const Extent& e) {
    const double a = std::log10(e.lo), b = std::log10(e.hi);
    const int k0 = static_cast<int>(std::floor(a + kTickSlack)), k1 = static_cast<int>(std::ceil(b - kTickSlack));
    if (k1 > k0 && (b - a >= 1 || b - a >= kMinDecadeFill * (k1 - k0))) return {power_of_ten(k0), power_of_ten(k1), true};
    TickValue lo = tick_at_or_below(e.lo), hi = tick_at_or_above(e.hi);
    if (hi.decades() - lo.decades() < kTickSlack) lo = tick_before(lo), hi = tick_after(hi);
    return {lo.value(), hi.value(), false};
}

// ---------------------------------------------------------------------------------------------------------
// Geometry: the plot box and the mapping of data to pixels.

struct Box {
    double x = 0, y = 0, width = 0, height = 0;
    bool contains(double px_x, double px_y) const { return px_x >= x && px_x <= x + width && px_y >= y && px_y <= y + height; }
};

struct Frame {
    double width = 0, height = 0;  // of the document
    Margins margins{};
    Box box;
    LogRange x, y;

    double to_px_x(double v) const { return box.x + box.width * (std::log10(v) - x.log_min()) / (x.log_max() - x.log_min()); }
    double to_px_y(double v) const {
        return box.y + box.height - box.height * (std::log10(v) - y.log_min()) / (y.log_max() - y.log_min());
    }
};

Frame frame_of(const LogLogPlot& plot) {
    const Extents e = extents_of(plot);
    if (e.x.empty()) fail("no drawable point (x and y finite and positive) in any series");
    Frame f;
    f.width = plot.width, f.height = plot.height;
    // The margins hold text of a fixed size: they shrink only where the plot box would be under half the document.
    const double sx = std::min(1.0, kMinBoxShare * f.width / (kMargins.left + kMargins.right));
    const double sy = std::min(1.0, kMinBoxShare * f.height / (kMargins.top + kMargins.bottom));
    f.margins = {kMargins.left * sx, kMargins.right * sx, kMargins.top * sy, kMargins.bottom * sy};
    f.box = {f.margins.left, f.margins.top, f.width - f.margins.left - f.margins.right,
             f.height - f.margins.top - f.margins.bottom};
    f.x = range_of(e.x);
    f.y = range_of(e.y);
    return f;
}

struct Point {
    double x, y;
};

struct Bar {
    double x, lo, hi;
};

/// A series in pixels: its unbroken runs (lines), its markers and its bars.
struct Shape {
    std::vector<std::vector<Point>> runs;
    std::vector<Point> markers;
    std::vector<Bar> bars;
    bool empty() const { return runs.empty() && markers.empty() && bars.empty(); }
};

Shape shape_of(const PlotSeries& s, const Frame& f) {
    Shape shape;
    std::vector<Point> run;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (point_drawable(s, i)) {
            const Point p{f.to_px_x(s.x[i]), f.to_px_y(s.y[i])};
            (s.markers ? shape.markers : run).push_back(p);
        } else if (!run.empty()) {
            shape.runs.push_back(std::move(run));
            run.clear();
        }
        if (bar_drawable(s, i)) shape.bars.push_back({f.to_px_x(s.x[i]), f.to_px_y(s.y_lo[i]), f.to_px_y(s.y_hi[i])});
    }
    if (!run.empty()) shape.runs.push_back(std::move(run));
    return shape;
}

// ---------------------------------------------------------------------------------------------------------
// Ticks.

struct Tick {
    TickValue value;
    bool labelled = false;
};

bool is_mod(int k, int step) { return ((k % step) + step) % step == 0; }

/// The ticks inside a range: decades, and 2 … 9 · 10^k where a decade is wide enough to show them.
/// Whole-decade ranges label every decade, or every step-th where they would crowd; sub-decade ranges
/// label 1, 2 and 5 · 10^k, or every tick when that gives fewer than kMinSubDecadeLabels.
std::vector<Tick> ticks_of(const LogRange& r, double axis_px, double min_label_gap) {
    const double lo = r.log_min(), hi = r.log_max(), px_per_decade = axis_px / (hi - lo);
    const bool minor = px_per_decade >= kMinMinorTickDecade;
    const int step = r.whole_decades ? std::max(1, static_cast<int>(std::ceil(min_label_gap / px_per_decade))) : 1;
    std::vector<Tick> ticks;
    for (int k = static_cast<int>(std::floor(lo)); k <= static_cast<int>(std::ceil(hi)); ++k)
        for (int d = 1; d <= (minor ? 9 : 1); ++d) {
            const TickValue t{d, k};
            if (t.decades() < lo - kTickSlack || t.decades() > hi + kTickSlack) continue;
            const bool label = r.whole_decades ? d == 1 && is_mod(k, step) : d == 1 || d == 2 || d == 5;
            ticks.push_back({t, label});
        }
    if (!r.whole_decades && std::count_if(ticks.begin(), ticks.end(), [](const Tick& t) { return t.labelled; }) < kMinSubDecadeLabels)
        for (Tick& t : ticks) t.labelled = true;
    return ticks;
}

/// "10⁻³" or "2×10⁻³": the exponent a raised, smaller tspan (dy rather than baseline-shift, which not
/// every browser draws).
std::string tick_label(const TickValue& t) {
    std::string s = t.digit == 1 ? "" : std::to_string(t.digit) + kTimes;
    const std::string exponent = t.exponent < 0 ? kMinus + std::to_string(-t.exponent) : std::to_string(t.exponent);
    return s + "10<tspan dy=\"-0.6em\" font-size=\"" + px(kExponentFont) + "\">" + exponent + "</tspan>";
}

void write_grid(Document& doc, const Frame& f, const std::vector<Tick>& xt, const std::vector<Tick>& yt) {
    doc.open("g", {{"class", "grid"}, {"stroke", kGridColour}, {"stroke-width", "1"}});
    for (const Tick& t : xt)
        if (t.labelled) {
            const std::string x = px(f.to_px_x(t.value.value()));
            doc.empty("line", {{"x1", x}, {"y1", px(f.box.y)}, {"x2", x}, {"y2", px(f.box.y + f.box.height)}});
        }
    for (const Tick& t : yt)
        if (t.labelled) {
            const std::string y = px(f.to_px_y(t.value.value()));
            doc.empty("line", {{"x1", px(f.box.x)}, {"y1", y}, {"x2", px(f.box.x + f.box.width)}, {"y2", y}});
        }
    doc.close("g");
}

void write_x_axis(Document& doc, const Frame& f, const std::vector<Tick>& ticks, const std::string& label) {
    const double base = f.box.y + f.box.height;
    doc.open("g", {{"class", "x-axis"}, {"stroke", kInk}, {"fill", kInk}});
    for (const Tick& t : ticks) {
        const double x = f.to_px_x(t.value.value());
        const double length = t.value.digit == 1 ? kMajorTick : kMinorTick;
        doc.empty("line", {{"x1", px(x)}, {"y1", px(base)}, {"x2", px(x)}, {"y2", px(base + length)}});
        if (t.labelled)
            doc.with_markup("text", {{"class", "x-tick-label"}, {"data-value", exact(t.value.value())}, {"x", px(x)},
                                     {"y", px(base + kMajorTick + kTickLabelGap + kTickFont)}, {"stroke", "none"},
                                     {"text-anchor", "middle"}, {"font-size", px(kTickFont)}},
                            tick_label(t.value));
    }
    doc.with_markup("text", {{"class", "x-label"}, {"x", px(f.box.x + f.box.width / 2)}, {"y", px(f.height - f.margins.bottom * 0.18)},
                             {"stroke", "none"}, {"text-anchor", "middle"}, {"font-size", px(kLabelFont)}},
                    xml_escape(label));
    doc.close("g");
}

void write_y_axis(Document& doc, const Frame& f, const std::vector<Tick>& ticks, const std::string& label) {
    const double base = f.box.x;
    doc.open("g", {{"class", "y-axis"}, {"stroke", kInk}, {"fill", kInk}});
    for (const Tick& t : ticks) {
        const double y = f.to_px_y(t.value.value());
        const double length = t.value.digit == 1 ? kMajorTick : kMinorTick;
        doc.empty("line", {{"x1", px(base - length)}, {"y1", px(y)}, {"x2", px(base)}, {"y2", px(y)}});
        if (t.labelled)
            doc.with_markup("text", {{"class", "y-tick-label"}, {"data-value", exact(t.value.value())},
                                     {"x", px(base - kMajorTick - kTickLabelGap)}, {"y", px(y)}, {"dy", "0.35em"},
                                     {"stroke", "none"}, {"text-anchor", "end"}, {"font-size", px(kTickFont)}},
                            tick_label(t.value));
    }
    const double x = f.margins.left * 0.2, y = f.box.y + f.box.height / 2;
    doc.with_markup("text", {{"class", "y-label"}, {"x", px(x)}, {"y", px(y)}, {"dy", "0.35em"}, {"stroke", "none"},
                             {"text-anchor", "middle"}, {"font-size", px(kLabelFont)},
                             {"transform", "rotate(-90 " + px(x) + " " + px(y) + ")"}},
                    xml_escape(label));
    doc.close("g");
}

// ---------------------------------------------------------------------------------------------------------
// Series.

std::string colour_of(const PlotSeries& s, std::size_t i) { return s.colour.empty() ? palette_colour(i) : s.colour; }

std::string dash_array(const PlotSeries& s) {
    const double* pattern = s.stroke == Stroke::dashed ? kDash : kDot;
    return s.stroke == Stroke::solid ? "none" : px(pattern[0] * s.width) + " " + px(pattern[1] * s.width);
}

std::string points_text(const std::vector<Point>& run) {
    std::string s;
    for (const Point& p : run) s += (s.empty() ? "" : " ") + px(p.x) + "," + px(p.y);
    // A lone point repeated: with round caps the zero-length line shows as a dot.
    return run.size() == 1 ? s + " " + s : s;
}

std::string bar_path(const Bar& b) {
    const std::string left = px(b.x - kCapHalfWidth), right = px(b.x + kCapHalfWidth);
    return "M" + px(b.x) + " " + px(b.lo) + "V" + px(b.hi) + "M" + left + " " + px(b.lo) + "H" + right + "M" + left + " " +
           px(b.hi) + "H" + right;
}

void write_series(Document& doc, const PlotSeries& s, const std::string& colour, const Shape& shape) {
    doc.open("g", {{"class", s.css_class.empty() ? "series" : s.css_class}, {"data-label", s.label}, {"stroke", colour},
                   {"fill", "none"}, {"stroke-width", px(s.width)}, {"stroke-linejoin", "round"},
                   {"stroke-linecap", "round"}});
    for (const std::vector<Point>& run : shape.runs)
        doc.empty("polyline", {{"points", points_text(run)}, {"stroke-dasharray", dash_array(s)}});
    for (const Bar& b : shape.bars) doc.empty("path", {{"class", "bar"}, {"d", bar_path(b)}, {"stroke-width", px(kBarWidth)}});
    for (const Point& p : shape.markers)
        doc.empty("circle", {{"cx", px(p.x)}, {"cy", px(p.y)}, {"r", px(kMarkerRadius)}, {"fill", colour}, {"stroke", "none"}});
    doc.close("g");
}

// ---------------------------------------------------------------------------------------------------------
// Legend: inside a corner of the plot area where it hides nothing, else in a column right of it.

struct LegendEntry {
    const PlotSeries* series;
    std::string colour;
    bool bars;
};

/// Sizes of a legend drawn at one font size: pad, row, sample and gap scale with the font.
struct LegendStyle {
    double font = kLegendFont, pad = kLegendPad, row = kLegendRow, sample = kLegendSample, gap = kLegendGap;
    double fixed_width() const { return 2 * pad + sample + gap; }  // all but the text
};

LegendStyle legend_style(double font) {
    const double s = font / kLegendFont;
    return {font, kLegendPad * s, kLegendRow * s, kLegendSample * s, kLegendGap * s};
}

double text_width(std::string_view s, double font) { return glyphs(s) * kGlyphWidth * font; }

/// `s` cut after whole characters, trailing spaces dropped, with "…" appended, so that its estimated width
/// stays within `max_px` (one character at least).
std::string shorten(const std::string& s, double max_px, double font) {
    if (text_width(s, font) <= max_px) return s;
    const auto keep = static_cast<std::size_t>(std::max(1.0, std::floor((max_px - kEllipsisWidth * font) / (kGlyphWidth * font))));
    std::size_t end = 0;
    for (std::size_t n = 0; end < s.size(); ++end)
        if ((static_cast<unsigned char>(s[end]) & 0xC0u) != 0x80u && n++ == keep) break;
    while (end > 1 && s[end - 1] == ' ') --end;
    return s.substr(0, end) + kEllipsis;
}

/// What a legend shows and its size: the first `texts.size()` entries (labels shortened where marked),
/// then a "…" row when `more`.
struct LegendLayout {
    LegendStyle style;
    std::vector<std::string> texts;
    std::vector<bool> shortened;
    bool more = false;
    double width = 0, height = 0;
};

LegendLayout layout_of(const std::vector<LegendEntry>& entries, const LegendStyle& style, std::size_t shown, double max_text) {
    LegendLayout l;
    l.style = style;
    l.more = shown < entries.size();
    double text = l.more ? text_width(kEllipsis, style.font) : 0;
    for (std::size_t i = 0; i < shown; ++i) {
        const std::string& label = entries[i].series->label;
        l.texts.push_back(shorten(label, max_text, style.font));
        l.shortened.push_back(l.texts.back() != label);
        text = std::max(text, text_width(l.texts.back(), style.font));
    }
    l.width = style.fixed_width() + text;
    l.height = 2 * style.pad + style.row * static_cast<double>(shown + (l.more ? 1 : 0));
    return l;
}

/// The legend at the largest font in [kMinLegendFont, kLegendFont] at which it fits `max_width` x `max_height`
/// whole; failing that, at kMinLegendFont with its labels shortened to the width and as many rows as fit
/// the height, the last of them "…".
LegendLayout fit_legend(const std::vector<LegendEntry>& entries, double max_width, double max_height) {
    const double n = static_cast<double>(entries.size());
    for (double font = kLegendFont; font >= kMinLegendFont; font -= kLegendFontStep) {
        const LegendStyle st = legend_style(font);
        double text = 0;
        for (const LegendEntry& e : entries) text = std::max(text, text_width(e.series->label, font));
        if (st.fixed_width() + text <= max_width + kFitSlack && 2 * st.pad + st.row * n <= max_height + kFitSlack)
            return layout_of(entries, st, entries.size(), std::numeric_limits<double>::infinity());
    }
    const LegendStyle st = legend_style(kMinLegendFont);
    const auto rows = static_cast<std::size_t>(std::max(1.0, std::floor((max_height - 2 * st.pad) / st.row)));
    return layout_of(entries, st, rows >= entries.size() ? entries.size() : rows - 1, max_width - st.fixed_width());
}

/// Points the legend would hide: every vertex, marker and bar end of every series.
int hidden_points(const Box& legend, const std::vector<Shape>& shapes) {
    int n = 0;
    for (const Shape& shape : shapes) {
        for (const auto& run : shape.runs)
            for (const Point& p : run) n += legend.contains(p.x, p.y);
        for (const Point& p : shape.markers) n += legend.contains(p.x, p.y);
        for (const Bar& b : shape.bars) n += legend.contains(b.x, b.lo) + legend.contains(b.x, b.hi);
    }
    return n;
}

struct Corner {
    Box box;
    int hidden;
};

/// The corner of the plot area (top-right first) where the legend hides the fewest points; kept inside the
/// document where the legend is wider or taller than the plot area.
Corner best_corner(double width, double height, const Frame& f, const std::vector<Shape>& shapes) {
    const double left = f.box.x + kLegendInset, right = f.box.x + f.box.width - kLegendInset - width;
    const double top = f.box.y + kLegendInset, bottom = f.box.y + f.box.height - kLegendInset - height;
    const std::array<Box, 4> corners{{{right, top, width, height}, {left, top, width, height},
                                      {right, bottom, width, height}, {left, bottom, width, height}}};
    Corner best{corners[0], std::numeric_limits<int>::max()};
    for (const Box& b : corners) {
        const int n = hidden_points(b, shapes);
        if (n < best.hidden) best = {b, n};
    }
    best.box.x = std::max(0.0, std::min(best.box.x, f.width - width));
    best.box.y = std::max(0.0, std::min(best.box.y, f.height - height));
    return best;
}

struct Legend {
    LegendLayout layout;
    Box box;
};

/// Where the legend goes. Inside the plot area when it has at most kMaxInsideEntries and a corner where it
/// hides no point; else in a column right of the plot area, which narrows (to no less than kMinColumnBoxShare
/// of the document's width) and so changes `f` and `shapes`. Where even that leaves no room for a legend of
/// a few characters, in the corner that hides the fewest points.
Legend place_legend(const std::vector<LegendEntry>& entries, const LogLogPlot& plot, Frame& f, std::vector<Shape>& shapes) {
    const LegendLayout inside = fit_legend(entries, f.box.width - 2 * kLegendInset, f.box.height - 2 * kLegendInset);
    const Corner corner = best_corner(inside.width, inside.height, f, shapes);
    if (entries.size() <= kMaxInsideEntries && corner.hidden == 0) return {inside, corner.box};
    const double max_width = f.width - kColumnEdge - kColumnGap - f.box.x - kMinColumnBoxShare * f.width;
    const LegendStyle smallest = legend_style(kMinLegendFont);
    if (max_width < smallest.fixed_width() + kMinColumnGlyphs * kGlyphWidth * kMinLegendFont) return {inside, corner.box};
    const LegendLayout column = fit_legend(entries, max_width, f.box.height);
    f.box.width = std::min(f.box.width, f.width - kColumnEdge - column.width - kColumnGap - f.box.x);
    for (std::size_t i = 0; i < plot.series.size(); ++i) shapes[i] = shape_of(plot.series[i], f);
    return {column, {f.box.x + f.box.width + kColumnGap, f.box.y, column.width, column.height}};
}

void write_legend_sample(Document& doc, const LegendEntry& e, const LegendStyle& st, double x, double y) {
    const PlotSeries& s = *e.series;
    const double mid = x + st.sample / 2;
    if (!s.markers) {
        doc.empty("line", {{"x1", px(x)}, {"y1", px(y)}, {"x2", px(x + st.sample)}, {"y2", px(y)}, {"stroke", e.colour},
                           {"stroke-width", px(s.width)}, {"stroke-dasharray", dash_array(s)}});
        return;
    }
    if (e.bars)
        doc.empty("path", {{"d", bar_path({mid, y + st.row * 0.35, y - st.row * 0.35})}, {"stroke", e.colour},
                           {"stroke-width", px(kBarWidth)}, {"fill", "none"}});
    doc.empty("circle", {{"cx", px(mid)}, {"cy", px(y)}, {"r", px(kMarkerRadius)}, {"fill", e.colour}});
}

void write_legend(Document& doc, const std::vector<LegendEntry>& entries, const Legend& legend) {
    const LegendLayout& l = legend.layout;
    const LegendStyle& st = l.style;
    const Box& box = legend.box;
    doc.open("g", {{"class", "legend"}, {"font-size", px(st.font)}});
    doc.empty("rect", {{"class", "legend-box"}, {"x", px(box.x)}, {"y", px(box.y)}, {"width", px(box.width)},
                       {"height", px(box.height)}, {"fill", "#ffffff"}, {"fill-opacity", "0.85"}, {"stroke", "#999999"},
                       {"stroke-width", "1"}});
    const double text_x = box.x + st.pad + st.sample + st.gap;
    double y = box.y + st.pad + st.row / 2;
    for (std::size_t i = 0; i < l.texts.size(); ++i) {
        doc.open("g", {{"class", "legend-entry"}});
        if (l.shortened[i]) doc.with_markup("title", {}, xml_escape(entries[i].series->label));  // the whole label, as a tooltip
        write_legend_sample(doc, entries[i], st, box.x + st.pad, y);
        doc.with_markup("text", {{"x", px(text_x)}, {"y", px(y)}, {"dy", "0.35em"}, {"fill", kInk}}, xml_escape(l.texts[i]));
        doc.close("g");
        y += st.row;
    }
    if (l.more) {
        std::string omitted;
        for (std::size_t i = l.texts.size(); i < entries.size(); ++i) omitted += (omitted.empty() ? "" : "\n") + entries[i].series->label;
        doc.open("g", {{"class", "legend-more"}});
        doc.with_markup("title", {}, xml_escape(omitted));
        doc.with_markup("text", {{"x", px(text_x)}, {"y", px(y)}, {"dy", "0.35em"}, {"fill", kInk}}, kEllipsis);
        doc.close("g");
    }
    doc.close("g");
}

// ---------------------------------------------------------------------------------------------------------

void write_header(Document& doc, const LogLogPlot& plot) {
    const std::string w = std::to_string(plot.width), h = std::to_string(plot.height);
    doc.raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    doc.open("svg", {{"xmlns", "http://www.w3.org/2000/svg"}, {"version", "1.1"}, {"width", w}, {"height", h},
                     {"viewBox", "0 0 " + w + " " + h}, {"font-family", "sans-serif"}, {"font-size", px(kTickFont)}});
    doc.with_markup("title", {}, xml_escape(plot.title));
    doc.empty("rect", {{"class", "background"}, {"x", "0"}, {"y", "0"}, {"width", w}, {"height", h}, {"fill", "#ffffff"}});
}

void write_plot_area(Document& doc, const LogLogPlot& plot, const Frame& f, const std::vector<Shape>& shapes) {
    doc.open("g", {{"class", "plot-area"}, {"data-x-min", exact(f.x.min)}, {"data-x-max", exact(f.x.max)},
                   {"data-y-min", exact(f.y.min)}, {"data-y-max", exact(f.y.max)}, {"data-x", exact(f.box.x)},
                   {"data-y", exact(f.box.y)}, {"data-width", exact(f.box.width)}, {"data-height", exact(f.box.height)}});
    for (std::size_t i = 0; i < plot.series.size(); ++i)
        if (!shapes[i].empty()) write_series(doc, plot.series[i], colour_of(plot.series[i], i), shapes[i]);
    doc.close("g");
    doc.empty("rect", {{"class", "frame"}, {"x", px(f.box.x)}, {"y", px(f.box.y)}, {"width", px(f.box.width)},
                       {"height", px(f.box.height)}, {"fill", "none"}, {"stroke", kInk}, {"stroke-width", "1"}});
}

}  // namespace

const std::string& palette_colour(std::size_t i) {
    static const std::array<std::string, 10> tab10{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
    return tab10[i % tab10.size()];
}

std::string to_svg(const LogLogPlot& plot) {
    check(plot);
    Frame f = frame_of(plot);
    std::vector<Shape> shapes;
    std::vector<LegendEntry> legend;
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        const PlotSeries& s = plot.series[i];
        shapes.push_back(shape_of(s, f));
        if (!s.label.empty() && !shapes.back().empty()) legend.push_back({&s, colour_of(s, i), !shapes.back().bars.empty()});
    }
    const std::optional<Legend> placed = legend.empty() ? std::nullopt : std::optional<Legend>(place_legend(legend, plot, f, shapes));
    const std::vector<Tick> xt = ticks_of(f.x, f.box.width, kMinXLabelGap), yt = ticks_of(f.y, f.box.height, kMinYLabelGap);
    Document doc;
    write_header(doc, plot);
    write_grid(doc, f, xt, yt);
    write_plot_area(doc, plot, f, shapes);
    write_x_axis(doc, f, xt, plot.x_label);
    write_y_axis(doc, f, yt, plot.y_label);
    doc.with_markup("text", {{"class", "title"}, {"x", px(f.width / 2)}, {"y", px(f.margins.top * 0.6)}, {"text-anchor", "middle"},
                             {"font-size", px(kTitleFont)}, {"font-weight", "bold"}, {"fill", kInk}},
                    xml_escape(plot.title));
    if (placed) write_legend(doc, legend, *placed);
    doc.close("svg");
    return doc.take();
}

std::string to_svg(const std::vector<LogLogPlot>& panels) {
    if (panels.empty()) fail("no panels");
    std::string inner;
    int width = 0, height = 0;
    for (const LogLogPlot& panel : panels) {
        std::string doc = to_svg(panel);
        doc.erase(0, doc.find("<svg"));  // the XML declaration belongs to the outer document only
        doc.replace(0, 4, "<svg class=\"panel\" x=\"" + std::to_string(width) + "\"");
        inner += doc;
        width += panel.width;
        height = std::max(height, panel.height);
    }
    const std::string w = std::to_string(width), h = std::to_string(height);
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w +
           "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\">\n" + inner + "</svg>\n";
}

void write_svg(const std::vector<LogLogPlot>& panels, const std::string& path) { io::write_output(path, to_svg(panels)); }

void write_svg(const LogLogPlot& plot, const std::string& path) {
    // to_svg first: a bad plot throws before the file is touched; the file is replaced only once written.
    io::write_output(path, to_svg(plot));
}

}  // namespace allan::report
