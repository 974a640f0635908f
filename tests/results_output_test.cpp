// allan::io::to_json and write_csv (io/results.hpp): the JSON parses and its fields are the curve's and the
// fit's values under the command's names (docs/design.md §4); the CSV's numbers read back exactly (17
// significant digits) and a missing value is an empty field.

#include <allan/allan.hpp>
#include <allan/io/results.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace {

allan::Curve white_curve() {
    const Eigen::VectorXd y = allan::simulate(allan::WhiteNoise{0.5}, 0.1, 20000, 3);
    return allan::overlapping_avar(y, 0.1, allan::TauGrid::octave());
}

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> out(1);
    for (char c : line) {
        if (c == sep)
            out.emplace_back();
        else
            out.back().push_back(c);
    }
    return out;
}

TEST(ResultsOutput, CurveJsonHasTheCommandsFieldsAndTheCurvesValues) {
    const allan::Curve c = white_curve();
    const nlohmann::json j = nlohmann::json::parse(allan::io::to_json(c, "E"));
    EXPECT_EQ(j["name"], "E");
    EXPECT_EQ(j["stat"], "oadev");
    EXPECT_EQ(j["kind"], "rate");
    EXPECT_EQ(j["tau0"].get<double>(), 0.1);
    EXPECT_EQ(j["samples"].get<std::int64_t>(), 20000);
    ASSERT_EQ(j["points"].size(), c.size());
    for (std::size_t k = 0; k < c.size(); ++k) {
        const nlohmann::json& p = j["points"][k];
        EXPECT_EQ(p["m"].get<std::int64_t>(), c[k].m);
        EXPECT_EQ(p["avar"].get<double>(), c[k].avar);
        EXPECT_EQ(p["dev"].get<double>(), c[k].dev());
        EXPECT_EQ(p["n"].get<std::int64_t>(), c[k].n);
        EXPECT_EQ(p["ci_lo"].get<double>(), c[k].ci_lo);
        EXPECT_EQ(p["alpha"].get<int>(), c[k].alpha);
    }
}

TEST(ResultsOutput, CurveCsvReadsBackExactlyWithEmptyFieldsForMissingValues) {
    allan::Curve c = white_curve();
    c.points.back().ci_lo = std::numeric_limits<double>::quiet_NaN();  // a point without an interval
    std::ostringstream out;
    allan::io::write_csv(out, c);
    std::istringstream in(out.str());
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "m,tau,dev,avar,n,alpha,alpha_method,edf,ci_lo,ci_hi,eq2_error");
    std::size_t k = 0;
    while (std::getline(in, line)) {
        ASSERT_LT(k, c.size());
        const std::vector<std::string> f = split(line, ',');
        ASSERT_EQ(f.size(), 11u) << line;
        EXPECT_EQ(std::stoll(f[0]), c[k].m);
        EXPECT_EQ(std::strtod(f[1].c_str(), nullptr), c[k].tau);
        EXPECT_EQ(std::strtod(f[3].c_str(), nullptr), c[k].avar);
        EXPECT_EQ(std::strtod(f[7].c_str(), nullptr), c[k].edf);
        if (std::isnan(c[k].ci_lo))
            EXPECT_EQ(f[8], "");
        else
            EXPECT_EQ(std::strtod(f[8].c_str(), nullptr), c[k].ci_lo);
        ++k;
    }
    EXPECT_EQ(k, c.size());
}

TEST(ResultsOutput, FitJsonAndCsvCarryTheModelAndItsValueAtEachPoint) {
    const allan::Curve c = white_curve();
    const allan::FitResult fit = allan::fit(c, allan::Model{{allan::WhiteNoise{1.0}}});
    const nlohmann::json j = nlohmann::json::parse(allan::io::to_json(fit, c, "U"));
    EXPECT_EQ(j["name"], "U");
    ASSERT_EQ(j["terms"].size(), 1u);
    EXPECT_EQ(j["terms"][0]["type"], "white");
    const double N = std::get<allan::WhiteNoise>(fit.model.terms[0]).N;
    ASSERT_EQ(j["points"].size(), c.size());
    std::ostringstream out;
    allan::io::write_csv(out, fit, c);
    std::istringstream in(out.str());
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "m,tau,dev,edf,model_dev,ratio,inside95");
    for (std::size_t k = 0; k < c.size(); ++k) {
        ASSERT_TRUE(std::getline(in, line));
        const std::vector<std::string> f = split(line, ',');
        ASSERT_EQ(f.size(), 7u) << line;
        // A white model's Allan deviation is N/√τ (IEEE Std 952, Annex C): the model column is that.
        EXPECT_NEAR(std::strtod(f[4].c_str(), nullptr), N / std::sqrt(c[k].tau), 1e-12 * N / std::sqrt(c[k].tau));
        EXPECT_EQ(std::strtod(f[4].c_str(), nullptr), j["points"][k]["model_dev"].get<double>());
    }
}

TEST(ResultsOutput, PsdJsonHasOnePointPerAveragedBin) {
    const Eigen::VectorXd y = allan::simulate(allan::WhiteNoise{0.5}, 0.1, 8192, 4);
    const allan::Psd p = allan::welch_psd(y, 0.1);
    const nlohmann::json j = nlohmann::json::parse(allan::io::to_json(p));
    ASSERT_EQ(j.size(), p.points.size());
    for (std::size_t k = 0; k < p.points.size(); ++k) {
        EXPECT_EQ(j[k]["f"].get<double>(), p.points[k].f);
        EXPECT_EQ(j[k]["psd"].get<double>(), p.points[k].psd);
    }
}

}  // namespace
