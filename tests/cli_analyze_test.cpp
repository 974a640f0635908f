// `allan analyze` on the bundled MADOCA solutions (examples/data): every axis analysed, intervals that
// bracket their values, fits that parse with a verdict of their points and a predictive check, a summary
// equal to statistics computed here from `allan errors`, plots that parse as XML with the expected curves,
// progress only on a terminal, one line for bad input.

#include "support/command.hpp"
#include "support/matchers.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"
#include "support/svg_dom.hpp"

#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/simulate.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace allan::test;

std::string madoca(const std::string& name) {
    return "'" + example_data_path("madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100." + name) + "'";
}
const std::string kSpp = madoca("pp.spp.pos");
const std::string kPpp = madoca("pp.pos");
// The mean of the PPP file's Q = 1 epochs (examples/data/madoca_malib_tsukuba_2024/README.md).
const std::string kPppReference = " --ref 36.0687420437,140.1283468910,112.6029";

// The SPP analysis with both plots, run once for the tests that read it.
class AnalyzeSpp : public testing::Test {
protected:
    static void SetUpTestSuite() {
        plot_ = new std::string(scratch_path("analyze_allan.svg"));
        psd_plot_ = new std::string(scratch_path("analyze_psd.svg"));
        result_ = new CommandResult(
            run_allan("analyze --input " + kSpp + " --bootstrap 20 --json --plot '" + *plot_ + "' --psd-plot '" + *psd_plot_ + "'"));
    }
    static void TearDownTestSuite() {
        delete result_;
        delete plot_;
        delete psd_plot_;
    }
    static nlohmann::json json() { return nlohmann::json::parse(result_->out); }

    static CommandResult* result_;
    static std::string* plot_;
    static std::string* psd_plot_;
};
CommandResult* AnalyzeSpp::result_ = nullptr;
std::string* AnalyzeSpp::plot_ = nullptr;
std::string* AnalyzeSpp::psd_plot_ = nullptr;

TEST_F(AnalyzeSpp, EveryAxisHasIntervalsAFitAndAPsd) {
    ASSERT_EQ(result_->status, 0) << result_->err;
    const nlohmann::json j = json();
    // stderr is not a terminal here: no progress lines, only a warning per axis whose model is off.
    std::string warnings;
    for (const auto& s : j.at("series"))
        if (!s.at("fit").at("verdict").at("acceptable").get<bool>())
            warnings += "allan analyze: warning: axis " + s.at("name").get<std::string>() + ": " +
                        s.at("fit").at("verdict").at("warning").get<std::string>() + "\n";
    EXPECT_EQ(result_->err, warnings);
    EXPECT_EQ(j.at("format"), "rtklib-llh");
    EXPECT_EQ(j.at("tau0"), 1.0);
    EXPECT_EQ(j.at("epochs"), 3600);
    EXPECT_EQ(j.at("gaps"), 0);
    EXPECT_EQ(j.at("unit"), "m");
    for (const char* key : {"input", "reference", "summary"}) EXPECT_TRUE(j.contains(key)) << key;
    const auto& series = j.at("series");
    ASSERT_EQ(series.size(), 3u);
    const char* names[] = {"E", "N", "U"};
    for (std::size_t k = 0; k < 3; ++k) {
        const auto& s = series[k];
        EXPECT_EQ(s.at("name"), names[k]);
        ASSERT_GE(s.at("points").size(), 20u);
        std::int64_t previous_m = 0;
        for (const auto& p : s.at("points")) {
            const double dev = p.at("dev"), lo = p.at("ci_lo"), hi = p.at("ci_hi");
            EXPECT_GT(p.at("m").get<std::int64_t>(), previous_m);
            previous_m = p.at("m");
            EXPECT_TRUE(lo <= dev && dev <= hi) << names[k] << " m = " << previous_m << ": " << lo << " " << dev << " " << hi;
            EXPECT_GT(lo, 0.0);
        }
        const auto& fit = s.at("fit");
        EXPECT_FALSE(fit.at("terms").empty());
        EXPECT_EQ(fit.at("uncertainty"), "bootstrap 20");
        const allan::Model model = allan::parse_model(fit.at("model").get<std::string>());
        EXPECT_EQ(model.terms.size(), fit.at("terms").size());
        for (const auto& t : fit.at("terms"))
            for (const auto& [name, sd] : t.at("sd").items()) {
                // An sd is a positive number, or null (unknown) with the parameter flagged and the reason given.
                if (sd.is_null()) {
                    EXPECT_FALSE(t.at("identifiable").at(name).get<bool>()) << names[k] << " " << name;
                    EXPECT_FALSE(t.at("note").at(name).get<std::string>().empty()) << names[k] << " " << name;
                } else {
                    EXPECT_TRUE(std::isfinite(sd.get<double>()) && sd.get<double>() > 0) << names[k] << " " << name;
                }
                EXPECT_GT(t.at("params").at(name).get<double>(), 0.0);
            }
        const auto& psd = s.at("psd");
        EXPECT_GT(psd.at("segments").get<int>(), 0);
        ASSERT_FALSE(psd.at("points").empty());
        for (const auto& q : psd.at("points")) EXPECT_TRUE(q.at("ci_lo") <= q.at("psd") && q.at("psd") <= q.at("ci_hi"));
    }
}

TEST_F(AnalyzeSpp, EveryAxisHasAVerdictOfItsPoints) {
    // The verdict's counts from its points: outside = points whose 95 % interval excludes the model, the
    // worst ratio the one farthest from 1, acceptable exactly when there is no warning. (cli_test
    // recomputes the intervals and χ² themselves.) Points with fewer than 3 EDF are not judged (the fit leaves them out).
    ASSERT_EQ(result_->status, 0) << result_->err;
    const nlohmann::json j = json();
    for (const auto& s : j.at("series")) {
        const auto& fit = s.at("fit");
        const auto& v = fit.at("verdict");
        const auto& points = fit.at("points");
        ASSERT_EQ(points.size(), s.at("points").size());
        int outside = 0;
        double worst = 1;
        for (const auto& p : points) {
            const double ratio = p.at("ratio");
            EXPECT_REL_NEAR(ratio, p.at("model_dev").get<double>() / p.at("dev").get<double>(), 1e-12);
            if (p.at("edf").is_null() || p.at("edf").get<double>() < 3) continue;
            outside += !p.at("inside95").get<bool>();
            if (std::abs(std::log(ratio)) > std::abs(std::log(worst))) worst = ratio;
        }
        EXPECT_EQ(v.at("outside").get<int>(), outside) << s.at("name");
        EXPECT_REL_NEAR(v.at("worst_ratio").get<double>(), worst, 1e-12);
        EXPECT_GT(v.at("chi2").get<double>(), 0.0);
        EXPECT_GT(v.at("dof").get<int>(), 0);
        EXPECT_REL_NEAR(v.at("chi2_per_dof").get<double>(), v.at("chi2").get<double>() / v.at("dof").get<double>(), 1e-12);
        EXPECT_EQ(v.at("acceptable").get<bool>(), v.at("warning").get<std::string>().empty()) << v.at("warning");
        EXPECT_FALSE(fit.contains("check")) << "no --check given";
    }
}

TEST_F(AnalyzeSpp, PointsAreThoseOfAllanDev) {
    // The README's `allan analyze` JSON (kept by docs/design.md §4): the points of `analyze` are `allan dev`'s,
    // field for field, on the same grid.
    ASSERT_EQ(result_->status, 0) << result_->err;
    const CommandResult dev = run_allan("dev --input " + kSpp + " --taus per-decade:10 --json");
    ASSERT_EQ(dev.status, 0) << dev.err;
    const auto d = nlohmann::json::parse(dev.out).at("series");
    const auto a = json().at("series");
    ASSERT_EQ(d.size(), a.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].at("points"), d[k].at("points")) << a[k].at("name");
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST_F(AnalyzeSpp, SummaryEqualsStatisticsOfTheErrorSeries) {
    // The statistics computed here, from the E/N/U series `allan errors` prints, with the textbook
    // definitions: sample std (n − 1), CEP50 = median horizontal error, 2DRMS = 2·√mean(e² + n²).
    ASSERT_EQ(result_->status, 0) << result_->err;
    const CommandResult errors = run_allan("errors --input " + kSpp + " --json");
    ASSERT_EQ(errors.status, 0) << errors.err;
    const auto e = nlohmann::json::parse(errors.out);
    const auto summary = json().at("summary");
    const char* axes[][2] = {{"E", "e"}, {"N", "n"}, {"U", "u"}};
    for (const auto& axis : axes) {
        const std::vector<double> v = e.at(axis[1]).get<std::vector<double>>();
        double sum = 0, sum2 = 0, max_abs = 0;
        for (double x : v) sum += x, sum2 += x * x, max_abs = std::max(max_abs, std::abs(x));
        const double n = static_cast<double>(v.size()), mean = sum / n;
        double centred = 0;
        for (double x : v) centred += (x - mean) * (x - mean);
        const auto& s = summary.at(axis[0]);
        EXPECT_NEAR(s.at("mean").get<double>(), mean, 1e-12) << axis[0];
        EXPECT_REL_NEAR(s.at("std").get<double>(), std::sqrt(centred / (n - 1)), 1e-12) << axis[0];
        EXPECT_REL_NEAR(s.at("rms").get<double>(), std::sqrt(sum2 / n), 1e-12) << axis[0];
        EXPECT_EQ(s.at("max").get<double>(), max_abs) << axis[0];
    }
    const std::vector<double> east = e.at("e").get<std::vector<double>>(), north = e.at("n").get<std::vector<double>>();
    std::vector<double> horizontal;
    double h2 = 0;
    for (std::size_t i = 0; i < east.size(); ++i) {
        horizontal.push_back(std::hypot(east[i], north[i]));
        h2 += east[i] * east[i] + north[i] * north[i];
    }
    EXPECT_REL_NEAR(summary.at("cep50").get<double>(), median(horizontal), 1e-12);
    EXPECT_REL_NEAR(summary.at("drms2").get<double>(), 2 * std::sqrt(h2 / static_cast<double>(east.size())), 1e-12);
}

TEST_F(AnalyzeSpp, PlotsParseAndHoldEachAxisItsModelAndItsTerms) {
    ASSERT_EQ(result_->status, 0) << result_->err;
    const auto series = json().at("series");
    std::size_t terms = 0;
    for (const auto& s : series) terms += s.at("fit").at("terms").size();

    const Parsed allan_plot = parse_xml(slurp(*plot_));
    ASSERT_EQ(allan_plot.error, "") << *plot_;
    const Node& root = *allan_plot.root;
    EXPECT_EQ(root.name, "svg");
    EXPECT_EQ(labels_of(with_class(root, "data")), (std::vector<std::string>{"E", "N", "U"}));
    EXPECT_EQ(with_class(root, "model").size(), 3u);
    EXPECT_EQ(with_class(root, "component").size(), terms);
    EXPECT_NE(root.text.find("Allan deviation"), std::string::npos);
    EXPECT_NE(root.text.find("[m]"), std::string::npos);
    const auto data = with_class(root, "data");
    for (std::size_t k = 0; k < data.size() && k < series.size(); ++k)  // one marker per Allan point
        EXPECT_EQ(elements(*data[k], "circle").size(), series[k].at("points").size()) << series[k].at("name");

    const Parsed psd_plot = parse_xml(slurp(*psd_plot_));
    ASSERT_EQ(psd_plot.error, "") << *psd_plot_;
    EXPECT_EQ(labels_of(with_class(*psd_plot.root, "data")), (std::vector<std::string>{"E", "N", "U"}));
    EXPECT_EQ(with_class(*psd_plot.root, "model").size(), 3u);
    EXPECT_NE(psd_plot.root->text.find("Hz"), std::string::npos);
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

TEST(AnalyzeCli, PredictiveCheckPerAxis) {
    // 20 series of each axis's model: an envelope per τ, [min, max] of their deviations (Hyndman–Fan 6 at
    // K = 20), which holds the model's own deviation √E[avar] unless all 20 fall on one side of it.
    const CommandResult r = run_allan("analyze --input " + kSpp + " --bootstrap 0 --check 20 --seed 3 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);  // kept alive: the loop holds references into it
    for (const auto& s : j.at("series")) {
        const auto& check = s.at("fit").at("check");
        const auto& points = s.at("fit").at("points");
        EXPECT_EQ(check.at("replicas"), 20);
        EXPECT_EQ(check.at("gaps"), s.at("gaps"));
        ASSERT_EQ(check.at("points").size(), points.size());
        int outside = 0;
        for (std::size_t k = 0; k < points.size(); ++k) {
            const auto& c = check.at("points")[k];
            const double lo = c.at("lo"), hi = c.at("hi"), model = points[k].at("model_dev"), dev = points[k].at("dev");
            EXPECT_TRUE(lo <= model && model <= hi) << s.at("name") << " tau = " << c.at("tau") << ": " << lo << " " << model << " " << hi;
            EXPECT_EQ(c.at("inside").get<bool>(), lo <= dev && dev <= hi);
            outside += !c.at("inside").get<bool>();
        }
        EXPECT_EQ(check.at("outside").get<int>(), outside) << s.at("name");
    }
}

TEST(AnalyzeCli, PppTableIsInMillimetres) {
    // PPP-AR errors are centimetre-level: the table shows mm, with every axis, its terms, its verdict and
    // its predictive check.
    const CommandResult r = run_allan("analyze --input " + kPpp + kPppReference + " --quality 1 --bootstrap 0 --check 20");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const std::string& line : lines_of(r.err)) EXPECT_EQ(line.rfind("allan analyze: warning: axis ", 0), 0u) << line;
    EXPECT_NE(r.out.find("accuracy [mm]"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Allan deviation [mm]"), std::string::npos);
    EXPECT_NE(r.out.find("CEP50"), std::string::npos);
    for (const char* axis : {"\n  E  ", "\n  N  ", "\n  U  "}) EXPECT_NE(r.out.find(axis), std::string::npos) << axis;
    EXPECT_NE(r.out.find("model [mm]: "), std::string::npos);
    for (const char* axis : {"E", "N", "U"}) {
        EXPECT_NE(r.out.find("\n  " + std::string(axis) + "     verdict: chi2/dof "), std::string::npos) << axis << "\n" << r.out;
        EXPECT_NE(r.out.find("\n  " + std::string(axis) + "     predictive check (20 series): data inside the simulated 95 % envelope at "),
                  std::string::npos)
            << axis;
    }
}

// What the command writes to a pseudo-terminal (script(1)) as its stderr, stdout discarded.
std::string stderr_on_a_terminal(const std::string& args) {
    const std::string log = scratch_path("tty.log");
    const std::string inner = std::string("'") + ALLAN_EXECUTABLE + "' " + args + " >/dev/null";
    const int status = std::system(("script -qec \"" + inner + "\" '" + log + "' >/dev/null 2>&1").c_str());
    EXPECT_EQ(status, 0) << args;
    return slurp(log);
}

TEST(AnalyzeCli, ProgressOnlyOnATerminal) {
    // On a terminal stderr shows progress, erased at the end; through a file it shows nothing (AnalyzeSpp
    // checks that its stderr holds only the verdicts' warnings).
    const std::string analyze = stderr_on_a_terminal("analyze --input " + kSpp + " --bootstrap 3");
    EXPECT_NE(analyze.find("allan analyze: U: bootstrap 3/3"), std::string::npos) << analyze;
    // Each update starts by erasing the line; an erase after the last one is the final clear (before the
    // verdicts' warnings, which stay).
    std::size_t last = analyze.rfind("allan analyze: ");
    while (last != std::string::npos && last > 0 && analyze.compare(last, 24, "allan analyze: warning: ") == 0)
        last = analyze.rfind("allan analyze: ", last - 1);
    EXPECT_NE(analyze.find("\r\033[K", last), std::string::npos) << "the last line is erased";
    const std::string fit = stderr_on_a_terminal("fit --input " + kSpp + " --model 'gm(tc=8, sigma=0.1) + rw(K=0.02)' --bootstrap 2");
    EXPECT_NE(fit.find("allan fit: U: bootstrap 2/2"), std::string::npos) << fit;
}

// A table:enu solution file (time, e, n, u) of white + GM errors at 1 s, without the epochs `missing` names.
std::string enu_table(const std::string& name, Eigen::Index epochs, const std::function<bool(Eigen::Index)>& missing) {
    const allan::Model model{{allan::WhiteNoise::from_density(0.004), allan::GaussMarkov::from_sigma(120.0, 0.01)}};
    const Eigen::VectorXd e = allan::simulate(model, 1.0, epochs, 31), n = allan::simulate(model, 1.0, epochs, 32),
                          u = allan::simulate(model, 1.0, epochs, 33);
    const std::string path = scratch_path(name);
    std::FILE* f = std::fopen(path.c_str(), "w");
    EXPECT_NE(f, nullptr) << path;
    for (Eigen::Index i = 0; i < epochs; ++i)
        if (!missing(i)) std::fprintf(f, "%lld %.17g %.17g %.17g\n", static_cast<long long>(i), e(i), n(i), u(i));
    std::fclose(f);
    return "--input '" + path + "' --format table:enu:1,2,3,4";
}

TEST(AnalyzeCli, ShortGapsGiveAFilledPsdAndExitZero) {
    // A Garmin log's gap pattern: 3 epochs missing every 900 of 22 000 (0.4 %). Each axis's PSD uses segments of
    // 4096 (largest power of two <= 22000/4) at stride 2048: 9 of them cover [0, 20480), each holding 4 or 5
    // gaps of 3 (<= 40, 1 % of a segment), all filled; the filled count is the missing epochs in that span.
    const auto missing = [](Eigen::Index i) { return i % 900 >= 450 && i % 900 < 453; };
    const std::string input = enu_table("garmin_like.txt", 22000, missing);
    const CommandResult r = run_allan("analyze " + input + " --bootstrap 0 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("no PSD"), std::string::npos) << r.err;
    const Eigen::Index covered = ((22000 - 4096) / 2048) * 2048 + 4096;
    std::int64_t filled = 0, gaps = 0;
    for (Eigen::Index i = 0; i < 22000; ++i) {
        filled += missing(i) && i < covered;
        gaps += missing(i);
    }
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("gaps").get<std::int64_t>(), gaps);
    for (const auto& s : j.at("series")) {
        EXPECT_FALSE(s.at("points").empty()) << s.at("name");
        EXPECT_FALSE(s.at("fit").contains("error")) << s.at("fit");
        const auto& psd = s.at("psd");
        ASSERT_FALSE(psd.contains("error")) << psd.at("error");
        EXPECT_EQ(psd.at("segment_length"), 4096);
        EXPECT_EQ(psd.at("requested_length"), 4096);
        EXPECT_EQ(psd.at("segments"), 9);
        EXPECT_EQ(psd.at("skipped"), 0);
        EXPECT_EQ(psd.at("filled").get<std::int64_t>(), filled);
        EXPECT_EQ(psd.at("filled_segments"), 9);
        ASSERT_FALSE(psd.at("points").empty());
        for (const auto& q : psd.at("points")) EXPECT_TRUE(q.contains("model_psd"));
    }
    // The table says what the PSD filled.
    const CommandResult table = run_allan("analyze " + input + " --bootstrap 0");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("9 segments of 4096 samples (0 skipped for gaps), " + std::to_string(filled) +
                             " missing samples filled by linear interpolation in 9 segments"),
              std::string::npos)
        << table.out;
}

TEST(AnalyzeCli, APsdThatCannotBeComputedIsReportedAndTheRestCompletes) {
    // Every 5th epoch missing: no run of 8 valid samples, so no Welch segment (of 8 or more) can be used,
    // while the Allan deviation still has its smallest cluster sizes (runs of 4 valid epochs).
    const auto missing = [](Eigen::Index i) { return i % 5 == 2; };
    const std::string input = enu_table("sieve.txt", 3000, missing);
    const std::string psd_plot = scratch_path("sieve_psd.svg"), plot = scratch_path("sieve_allan.svg");
    std::remove(psd_plot.c_str());
    const CommandResult r = run_allan("analyze " + input + " --bootstrap 0 --json --plot '" + plot + "' --psd-plot '" + psd_plot + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string reason = "every segment of 512 down to 8 samples has more gaps than can be filled";
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const auto& s : j.at("series")) {
        const std::string name = s.at("name");
        EXPECT_FALSE(s.at("points").empty()) << name;
        EXPECT_FALSE(s.contains("error")) << name;
        EXPECT_EQ(s.at("psd").size(), 1u) << s.at("psd");
        EXPECT_EQ(s.at("psd").at("error").get<std::string>().rfind("psd: " + reason, 0), 0u) << s.at("psd");
        EXPECT_NE(r.err.find("allan analyze: warning: axis " + name + ": no PSD: " + reason), std::string::npos) << r.err;
        // So few Allan points may leave no fit: then that part too is only its reason, with its warning.
        const auto& fit = s.at("fit");
        if (fit.contains("error")) {
            EXPECT_EQ(fit.size(), 1u) << fit;
            EXPECT_NE(r.err.find("allan analyze: warning: axis " + name + ": no fit: "), std::string::npos) << r.err;
        } else {
            EXPECT_FALSE(fit.at("terms").empty()) << fit;
        }
    }
    // The Allan plot is written; the PSD plot, with no axis to show, is not, and the JSON names only the one.
    EXPECT_EQ(j.at("plot"), plot);
    EXPECT_FALSE(j.contains("psd_plot"));
    EXPECT_EQ(parse_xml(slurp(plot)).error, "");
    EXPECT_EQ(std::fopen(psd_plot.c_str(), "r"), nullptr);
    EXPECT_NE(r.err.find("allan analyze: warning: no axis has a PSD: " + psd_plot + " not written"), std::string::npos) << r.err;
    for (const std::string& line : lines_of(r.err)) EXPECT_EQ(line.rfind("allan analyze: warning: ", 0), 0u) << line;
    // The table shows the Allan deviation and says why there is no PSD.
    const CommandResult table = run_allan("analyze " + input + " --bootstrap 0");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("Allan deviation [mm]"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("\n  E     not computed: " + reason), std::string::npos) << table.out;
}

TEST(AnalyzeCli, BadArgumentsFailWithOneLine) {
    expect_one_line_failure("analyze", "--input");
    expect_one_line_failure("analyze --input /no/such/file.pos", "/no/such/file.pos");
    expect_one_line_failure("analyze --input " + kSpp + " --model 'white(N=1) + gm(tc=5'", "column");
    expect_one_line_failure("analyze --input " + kSpp + " --ci 1.5", "--ci");
    expect_one_line_failure("analyze --input " + kSpp + " --taus per-decade:0", "per-decade");
    expect_one_line_failure("analyze --input " + kSpp + " --bootstrap -1", "--bootstrap");
    expect_one_line_failure("analyze --input " + kSpp + " --check 5", "--check 5: predictive check: 5 replicas are too few (at least 20");
    expect_one_line_failure("analyze --input " + kSpp + " --check -2", "--check");
    expect_one_line_failure("analyze --input " + kSpp + " --unit furlong", "--unit");
    expect_one_line_failure("analyze --input " + kSpp + " --bootstrap 0 --plot /no/such/dir/a.svg", "/no/such/dir/a.svg");
    expect_one_line_failure("analyze --input " + kSpp + " --ref 36.1,140.1", "ref");
}

}  // namespace

namespace {

// An e/n/u-baseline file names its base in a "% ref pos" line, and the header echoes it; without that line
// the errors are still about the mean (--ref mean, the default), and the header says the file gives no
// position instead of printing "lat nan deg".
TEST(CliAnalyze, HeaderOfAnEnuBaselineFileWithAndWithoutItsBase) {
    const std::string demo = slurp(data_path("gnss/rtklib_demo1_out.pos"));
    std::string without;
    std::istringstream lines(demo);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("% ref pos", 0) != 0) without += line + "\n";
    ASSERT_LT(without.size(), demo.size());
    const std::string path = scratch_path("enu_without_base.pos");
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(without.c_str(), f);
    std::fclose(f);
    for (const char* ref : {"", " --ref mean"}) {
        const CommandResult with_base = run_allan("analyze --input '" + data_path("gnss/rtklib_demo1_out.pos") + "'" + ref + " --bootstrap 0");
        ASSERT_EQ(with_base.status, 0) << with_base.err;
        EXPECT_NE(with_base.out.find("errors about the mean position:\n#   lat 40.08"), std::string::npos) << with_base.out;
        const CommandResult bare = run_allan("analyze --input '" + path + "'" + ref + " --bootstrap 0");
        ASSERT_EQ(bare.status, 0) << bare.err;
        EXPECT_NE(bare.out.find("errors about the mean position:\n#   (e/n/u baselines: the file gives no geodetic position)"),
                  std::string::npos) << bare.out;
        EXPECT_EQ(bare.out.find("nan"), std::string::npos) << bare.out;
    }
}

}  // namespace
