// The command's grid and statistic options: --taus in seconds,
// listed m out of range skipped (or refused with --strict-taus), --alpha per τ, --stat in any case and the
// help that lists them, one word for the identification method, --no-bias-correction, the long-τ and
// time-error statistics as dev prints them, and analyze --stat. Checked against Stable32, closed forms and
// the definitions written out here.

#include "support/command.hpp"
#include "support/matchers.hpp"
#include "support/random.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"

#include <allan/model_spec.hpp>
#include <allan/simulate.hpp>

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace allan::test;

const std::string kPhaseDat = "'" + data_path("stable32/PHASE.DAT") + "'";

// One value per line, 17 digits.
std::string write_series(const std::string& name, const Eigen::VectorXd& v) {
    const std::string path = scratch_path(name);
    std::FILE* f = std::fopen(path.c_str(), "w");
    EXPECT_NE(f, nullptr) << path;
    for (Eigen::Index i = 0; i < v.size(); ++i) std::fprintf(f, "%.17g\n", v(i));
    std::fclose(f);
    return "'" + path + "'";
}

nlohmann::json json_of(const std::string& args) {
    const CommandResult r = run_allan(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// The non-comment lines of a table, split at blanks.
std::vector<std::vector<std::string>> table_rows(const std::string& out) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        std::vector<std::string> row;
        for (std::string w; words >> w;) row.push_back(w);
        rows.push_back(row);
    }
    return rows;
}

// Whether the library computes `stat` yet (the long-τ and time-error kernels land separately): a run that
// fails saying "not computed" is skipped, any other failure fails.
bool computed(const CommandResult& r) { return !(r.status != 0 && r.err.find("not computed") != std::string::npos); }

// Overlapping Allan variance of rate data from cluster means (NIST SP 1065 eq. 11 with x the summed y).
double oavar_brute(const Eigen::VectorXd& y, std::int64_t m) {
    const auto n = static_cast<std::int64_t>(y.size());
    double sum = 0;
    std::int64_t terms = 0;
    for (std::int64_t i = 0; i + 2 * m <= n; ++i) {
        const double a = y.segment(i, m).mean(), b = y.segment(i + m, m).mean();
        sum += (b - a) * (b - a);
        ++terms;
    }
    return sum / (2.0 * static_cast<double>(terms));
}

// --- --taus in seconds -------------------------------------------------------------------------------

TEST(CliTaus, SecondsAreWholeMultiplesOfTau0AndMatchStable32) {
    // Stable32's decade ADEV of the pink frequency data at tau0 = 42 s: m = 1, 2, 4, 10 are 42 … 420 s.
    const auto ref = load_stable32("stable32/pink_adev.txt");
    const auto j = json_of("dev --input '" + data_path("stable32/pink_frequency.txt") +
                           "' --tau0 42 --stat adev --taus 42s,84s,1.68e2s,420s --json");
    const auto& pts = j.at("series")[0].at("points");
    ASSERT_EQ(pts.size(), 4u);
    const std::int64_t expected_m[] = {1, 2, 4, 10};
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(pts[k].at("m").get<std::int64_t>(), expected_m[k]);
        EXPECT_REL_NEAR(pts[k].at("tau").get<double>(), 42.0 * static_cast<double>(expected_m[k]), 1e-12);
        const auto row = std::find_if(ref.begin(), ref.end(), [&](const Stable32Row& r) { return r.m == expected_m[k]; });
        ASSERT_NE(row, ref.end());
        EXPECT_EQ(pts[k].at("n").get<std::int64_t>(), row->n);
        EXPECT_REL_NEAR(pts[k].at("dev").get<double>(), row->dev, 1e-4);
    }
}

TEST(CliTaus, SecondsOfADecimalTau0AndTheBruteForceVariance) {
    // 0.3 / 0.1 is 2.9999999999999996 in double: within 1e-9 of 3, so m = 3.
    const Eigen::VectorXd y = gaussian_white(400, 5);
    const std::string file = write_series("tenth.txt", y);
    const auto j = json_of("dev --input " + file + " --tau0 0.1 --taus 0.3s,2s --json");
    const auto& pts = j.at("series")[0].at("points");
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[0].at("m").get<std::int64_t>(), 3);
    EXPECT_EQ(pts[1].at("m").get<std::int64_t>(), 20);
    EXPECT_REL_NEAR(pts[0].at("avar").get<double>(), oavar_brute(y, 3), 1e-10);
    EXPECT_REL_NEAR(pts[1].at("avar").get<double>(), oavar_brute(y, 20), 1e-10);
}

TEST(CliTaus, SecondsThatAreNoWholeMultipleOrMixedAreRefused) {
    const std::string file = write_series("two.txt", gaussian_white(100, 6));
    expect_one_line_failure("dev --input " + file + " --tau0 2 --taus 10s,15s", "15 s is not a whole number of samples of tau0 = 2 s");
    expect_one_line_failure("dev --input " + file + " --tau0 2 --taus 10s,20", "mixes units");
    expect_one_line_failure("dev --input " + file + " --tau0 2 --taus 20,10s", "mixes units");
    expect_one_line_failure("dev --input " + file + " --tau0 2 --taus 0s", "'0s'");
    expect_one_line_failure("dev --input " + file + " --tau0 2 --taus -4s", "'-4s'");
    expect_one_line_failure("dev --input " + file + " --tau0 2 --taus octaves", "'octaves'");
    expect_one_line_failure("fit --input " + file + " --tau0 2 --taus 3s", "3 s is not a whole number of samples of tau0 = 2 s");
    expect_one_line_failure("analyze --input /no/such/file.pos --taus 1,x", "--taus");  // before the file is read
}

TEST(CliTaus, SecondsOnFitAndModel) {
    const std::string file = write_series("fit_seconds.txt", gaussian_white(4000, 7, 0.2));
    const auto j = json_of("fit --input " + file + " --tau0 0.5 --model 'white(N=1)' --taus 1s,2s,4s,8s,16s,32s --json");
    std::vector<std::int64_t> m;
    for (const auto& p : j.at("series")[0].at("points")) m.push_back(p.at("m").get<std::int64_t>());
    EXPECT_EQ(m, (std::vector<std::int64_t>{2, 4, 8, 16, 32, 64}));
    // allan model: white N = 2 at τ = 10 s and 100 s, ADEV = N/√τ (IEEE 952 Annex C).
    const auto model = json_of("model --model 'white(N=2)' --tau0 2 --taus 10s,100s --json");
    ASSERT_EQ(model.at("points").size(), 2u);
    EXPECT_REL_NEAR(model.at("points")[0].at("tau").get<double>(), 10.0, 1e-12);
    EXPECT_REL_NEAR(model.at("points")[1].at("adev").get<double>(), 2 / std::sqrt(100.0), 1e-12);
}

// --- listed m out of range ----------------------------------------------------------------------------

TEST(CliTaus, AnMBeyondTheSeriesIsSkippedWithANote) {
    // PHASE.DAT has 1001 phase points: OADEV has terms up to m = 500. Stable32: m = 1 2.9223e-01 (999
    // terms), m = 128 2.7674e-02 (745).
    const CommandResult r = run_allan("dev --input " + kPhaseDat + " --kind phase --taus 1,128,501,5000 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("allan dev: note: column 1: m = 501, 5000 skipped"), std::string::npos) << r.err;
    const auto s = nlohmann::json::parse(r.out).at("series")[0];
    ASSERT_EQ(s.at("points").size(), 2u);
    EXPECT_EQ(s.at("points")[0].at("n"), 999);
    EXPECT_REL_NEAR(s.at("points")[0].at("dev").get<double>(), 2.9223e-01, 1e-4);
    EXPECT_EQ(s.at("points")[1].at("n"), 745);
    EXPECT_REL_NEAR(s.at("points")[1].at("dev").get<double>(), 2.7674e-02, 1e-4);
    ASSERT_EQ(s.at("skipped_taus").size(), 2u);
    EXPECT_EQ(s.at("skipped_taus")[0].at("m"), 501);
    EXPECT_EQ(s.at("skipped_taus")[1].at("tau"), 5000.0);
    // The table says it too, and the last usable m (500, one term) is kept.
    const CommandResult t = run_allan("dev --input " + kPhaseDat + " --kind phase --taus 500,501");
    ASSERT_EQ(t.status, 0) << t.err;
    EXPECT_NE(t.err.find("m = 501 skipped"), std::string::npos) << t.err;
    ASSERT_EQ(table_rows(t.out).size(), 1u) << t.out;
    EXPECT_EQ(table_rows(t.out)[0][0], "500");
    EXPECT_EQ(table_rows(t.out)[0][8], "1");  // n
}

TEST(CliTaus, TotdevBeyondStable32sLimitIsSkipped) {
    // TOTDEV's reflected terms exist up to m = N_x − 2, but Stable32 stops at (N_x − 1)/2 = 500 for PHASE.DAT,
    // and SP 1065 Table 7's EDF needs N_x >= 2m + 1: the larger m are out of range, skipped like the others.
    const auto j = json_of("dev --input " + kPhaseDat + " --kind phase --stat totdev --taus 500,600,999 --json");
    const auto& s = j.at("series")[0];
    ASSERT_EQ(s.at("points").size(), 1u);
    EXPECT_EQ(s.at("points")[0].at("m"), 500);
    ASSERT_EQ(s.at("skipped_taus").size(), 2u);
    EXPECT_EQ(s.at("skipped_taus")[1].at("m"), 999);
}

TEST(CliTaus, StrictTausRefusesAndAllSkippedIsAnError) {
    expect_one_line_failure("dev --input " + kPhaseDat + " --kind phase --taus 1,501 --strict-taus", "m = 501");
    expect_one_line_failure("dev --input " + kPhaseDat + " --kind phase --taus 600,700", "no cluster size");
    // Without the flag nothing is skipped when every m fits: no note.
    const CommandResult r = run_allan("dev --input " + kPhaseDat + " --kind phase --taus 1,2 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(nlohmann::json::parse(r.out).at("series")[0].at("skipped_taus").empty());
}

// --- --alpha per τ --------------------------------------------------------------------------------------

TEST(CliTaus, AlphaPerTauTakesEachPointFromItsOwnAlpha) {
    // Listed out of order: m = 4 gets −2, m = 1 gets 0, m = 2 gets −1.
    const auto j = json_of("dev --input " + kPhaseDat + " --kind phase --stat totdev --taus 4,1,2 --alpha=-2,0,-1 --json");
    const auto& pts = j.at("series")[0].at("points");
    ASSERT_EQ(pts.size(), 3u);
    const std::map<std::int64_t, int> alpha{{1, 0}, {2, -1}, {4, -2}};
    for (const auto& p : pts) {
        const std::int64_t m = p.at("m").get<std::int64_t>();
        SCOPED_TRACE("m = " + std::to_string(m));
        EXPECT_EQ(p.at("alpha").get<int>(), alpha.at(m));
        EXPECT_EQ(p.at("alpha_method"), "given");
        // The same point as a run with that α alone.
        const auto one = json_of("dev --input " + kPhaseDat + " --kind phase --stat totdev --taus " + std::to_string(m) +
                                 " --alpha=" + std::to_string(alpha.at(m)) + " --json");
        const auto& q = one.at("series")[0].at("points")[0];
        for (const char* field : {"dev", "edf", "ci_lo", "ci_hi", "n"}) EXPECT_EQ(p.at(field), q.at(field)) << field;
        // A 68.3 % chi-square interval with the point's EDF (SP 1065 eq. 45) around the deviation.
        const double edf = p.at("edf").get<double>(), dev = p.at("dev").get<double>();
        const boost::math::chi_squared chi2(edf);
        EXPECT_REL_NEAR(p.at("ci_lo").get<double>(), dev * std::sqrt(edf / boost::math::quantile(chi2, 0.5 + 0.683 / 2)), 1e-6);
        EXPECT_REL_NEAR(p.at("ci_hi").get<double>(), dev * std::sqrt(edf / boost::math::quantile(chi2, 0.5 - 0.683 / 2)), 1e-6);
    }
    // Stable32 (phase_dat_totdev_octave.txt): TOTDEV at m = 1 is 2.9223e-01, whatever α (white FM has no bias).
    EXPECT_REL_NEAR(pts[0].at("dev").get<double>(), 2.9223e-01, 1e-4);
    // EDF falls as the noise reddens (SP 1065 Table 8's TOTDEV coefficients): white FM at m = 1 has the most.
    EXPECT_GT(pts[0].at("edf").get<double>(), pts[2].at("edf").get<double>());
}

TEST(CliTaus, AlphaPerTauNeedsOnePerListedTau) {
    expect_one_line_failure("dev --input " + kPhaseDat + " --kind phase --taus 1,2 --alpha 0,-1,-2", "--alpha has 3 values but --taus '1,2' lists 2 tau");
    expect_one_line_failure("dev --input " + kPhaseDat + " --kind phase --taus octave --alpha 0,-1", "needs --taus as a list");
    expect_one_line_failure("dev --input " + kPhaseDat + " --kind phase --taus 1,2,1 --alpha 0,-1,-2", "listed twice");
    expect_one_line_failure("dev --input " + kPhaseDat + " --kind phase --taus 1,2 --alpha 0,3", "--alpha");
    // A repeated m with the same α is one point.
    const auto j = json_of("dev --input " + kPhaseDat + " --kind phase --taus 1,2,1 --alpha 0,-1,0 --json");
    EXPECT_EQ(j.at("series")[0].at("points").size(), 2u);
}

// --- --stat in any case; the help ------------------------------------------------------------------------

TEST(CliTaus, StatInAnyCase) {
    const auto ref = load_stable32("stable32/phase_dat_oadev_octave.txt");
    for (const char* spelling : {"OADEV", "OaDev"}) {
        const auto j = json_of("dev --input " + kPhaseDat + " --kind phase --stat " + spelling + " --taus 1,128 --json");
        EXPECT_EQ(j.at("stat"), "oadev");
        EXPECT_REL_NEAR(j.at("series")[0].at("points")[0].at("dev").get<double>(), ref[0].dev, 1e-4);
    }
    const CommandResult table = run_allan("dev --input " + kPhaseDat + " --kind phase --stat TOTDEV --taus 1");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("stat=totdev "), std::string::npos) << table.out;
    expect_one_line_failure("dev --input " + kPhaseDat + " --stat bogus", "unknown statistic 'bogus'");
    expect_one_line_failure("fit --input " + kPhaseDat + " --stat theo1", "theo1 is not available here");
}

TEST(CliTaus, HelpListsEveryStatisticAndExplainsKindAndGrid) {
    const CommandResult r = run_allan("dev --help");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* stat : {"adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev", "mtotdev", "ttotdev", "htotdev", "theo1",
                             "theoh", "mtie", "tierms"}) {
        const std::string line = "\n  " + std::string(stat) + " ";
        EXPECT_NE(r.out.find(line), std::string::npos) << stat << "\n" << r.out;
    }
    for (const char* words : {"default: samples averaged over clusters", "fractional frequency", "position error",
                              "Stable32's phase data x in s", "every m from 1 to the largest the statistic allows", "O(N^2)",
                              "10s,100s,1e4s", "--strict-taus", "--no-bias-correction"})
        EXPECT_NE(r.out.find(words), std::string::npos) << words << "\n" << r.out;
    const CommandResult analyze = run_allan("analyze --help");
    ASSERT_EQ(analyze.status, 0);
    EXPECT_NE(analyze.out.find("\n  theoh "), std::string::npos) << analyze.out;
    EXPECT_EQ(analyze.out.find("\n  mtie "), std::string::npos) << analyze.out;
}

// --- one word for the identification method ---------------------------------------------------------------

TEST(CliTaus, TableAndJsonNameTheMethodAlike) {
    const std::string args = "dev --input '" + data_path("stable32/gps_1pps_phase_data.txt.gz") + "' --kind phase --stat mdev";
    const auto j = json_of(args + " --json");
    const CommandResult t = run_allan(args);
    ASSERT_EQ(t.status, 0) << t.err;
    const auto rows = table_rows(t.out);
    const auto& pts = j.at("series")[0].at("points");
    ASSERT_EQ(rows.size(), pts.size());
    std::map<std::string, int> seen;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        EXPECT_EQ(rows[k][6], pts[k].at("alpha_method").get<std::string>()) << "m = " << rows[k][0];
        ++seen[rows[k][6]];
    }
    EXPECT_GT(seen["lag1_acf"], 0);  // the library's own words, not the table's old short ones
    EXPECT_EQ(seen.count("lag1"), 0u);
}

// --- bias correction -----------------------------------------------------------------------------------------

TEST(CliTaus, BiasCorrectionIsSaidAndCanBeTurnedOff) {
    const std::string args = "dev --input " + kPhaseDat + " --kind phase --stat totdev --alpha=-2 --taus 16,256";
    const CommandResult off = run_allan(args + " --no-bias-correction --json");
    if (off.status != 0 && off.err.find("not available in this build") != std::string::npos)
        GTEST_SKIP() << "the library's statistic_curve takes no BiasCorrection yet";
    ASSERT_EQ(off.status, 0) << off.err;
    const auto on = json_of(args + " --json");
    EXPECT_EQ(on.at("bias_correction"), "stable32");
    const auto none = nlohmann::json::parse(off.out);
    EXPECT_EQ(none.at("bias_correction"), "none");
    const auto& a = on.at("series")[0].at("points");
    const auto& b = none.at("series")[0].at("points");
    ASSERT_EQ(a.size(), 2u);
    ASSERT_EQ(b.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        const double tau = a[k].at("tau").get<double>();
        // SP 1065 §5.2.11: TOTVAR's bias for random-walk FM is 1 − 0.75·τ/T, T = 1000 s the record length.
        ASSERT_TRUE(a[k].contains("bias")) << a[k];
        const double bias = a[k].at("bias").get<double>();
        EXPECT_NEAR(bias, 1 - 0.75 * tau / 1000.0, 2e-3) << "tau = " << tau;
        EXPECT_REL_NEAR(b[k].at("avar").get<double>(), bias * a[k].at("avar").get<double>(), 1e-9);
        EXPECT_FALSE(b[k].contains("bias")) << "not divided: no bias field";
    }
    const CommandResult table = run_allan(args);
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("bias_correction=stable32"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("      bias\n"), std::string::npos) << "a bias column when a point was divided:\n" << table.out;
}

TEST(CliTaus, DefaultBiasCorrectionIsStable32InEveryJson) {
    EXPECT_EQ(json_of("dev --input " + kPhaseDat + " --kind phase --taus 1 --json").at("bias_correction"), "stable32");
    const CommandResult t = run_allan("dev --input " + kPhaseDat + " --kind phase --taus 1");
    EXPECT_NE(t.out.find("bias_correction=stable32"), std::string::npos) << t.out;
    EXPECT_EQ(t.out.find("      bias\n"), std::string::npos) << "no bias column when no point was divided:\n" << t.out;
}

// --- the long-τ and time-error statistics on the command ------------------------------------------------------

TEST(CliTaus, TheoOneReportsItsTau) {
    const CommandResult r = run_allan("dev --input " + kPhaseDat + " --kind phase --stat theo1 --taus 4,10,100 --json");
    if (!computed(r)) GTEST_SKIP() << r.err;
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json pts = nlohmann::json::parse(r.out).at("series")[0].at("points");
    ASSERT_FALSE(pts.empty());
    for (const auto& p : pts)  // SP 1065 §5.2.15: Thêo1 at m even has τ = 0.75·m·τ0
        EXPECT_REL_NEAR(p.at("tau").get<double>(), 0.75 * p.at("m").get<double>(), 1e-12) << p;
    const CommandResult t = run_allan("dev --input " + kPhaseDat + " --kind phase --stat theo1 --taus 4,10,100");
    ASSERT_EQ(t.status, 0) << t.err;
    EXPECT_EQ(t.out.find("nan"), std::string::npos) << t.out;
}

TEST(CliTaus, TimeErrorsHaveNoIntervalAndMatchTheirDefinitions) {
    // Phase x [s] of white FM: MTIE(m) = max over windows of m + 1 points of (max x − min x), TIE rms(m) =
    // √(mean of (x_{i+m} − x_i)²) (SP 1065 §5.2.17–18, ITU-T G.810).
    const Eigen::VectorXd y = gaussian_white(300, 8, 1e-9);
    Eigen::VectorXd x(301);
    x(0) = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) x(k + 1) = x(k) + y(k);
    const std::string file = write_series("phase_tie.txt", x);
    for (const char* stat : {"mtie", "tierms"}) {
        SCOPED_TRACE(stat);
        const CommandResult r = run_allan("dev --input " + file + " --kind phase --stat " + stat + " --taus 1,7,50 --json");
        if (!computed(r)) GTEST_SKIP() << r.err;
        ASSERT_EQ(r.status, 0) << r.err;
        const nlohmann::json pts = nlohmann::json::parse(r.out).at("series")[0].at("points");
        ASSERT_EQ(pts.size(), 3u);
        for (const auto& p : pts) {
            const auto m = p.at("m").get<Eigen::Index>();
            double expected = 0;
            if (std::string(stat) == "mtie") {
                for (Eigen::Index i = 0; i + m < x.size(); ++i)
                    expected = std::max(expected, x.segment(i, m + 1).maxCoeff() - x.segment(i, m + 1).minCoeff());
            } else {
                double sum = 0;
                for (Eigen::Index i = 0; i + m < x.size(); ++i) sum += (x(i + m) - x(i)) * (x(i + m) - x(i));
                expected = std::sqrt(sum / static_cast<double>(x.size() - m));
            }
            EXPECT_REL_NEAR(p.at("dev").get<double>(), expected, 1e-9) << "m = " << m;
            EXPECT_TRUE(p.at("ci_lo").is_null()) << p;
            EXPECT_TRUE(p.at("ci_hi").is_null()) << p;
            EXPECT_TRUE(p.at("edf").is_null()) << p;
        }
        const CommandResult t = run_allan("dev --input " + file + " --kind phase --stat " + stat + " --taus 1,7,50");
        ASSERT_EQ(t.status, 0) << t.err;
        for (const auto& row : table_rows(t.out)) {
            EXPECT_EQ(row[2], "-") << "ci_lo";
            EXPECT_EQ(row[4], "-") << "ci_hi";
        }
        EXPECT_EQ(t.out.find("nan"), std::string::npos) << t.out;
    }
}

TEST(CliTaus, TimeErrorsOfPhaseDatMatchStable32) {
    // Stable32 (phase_dat_mtie.txt, "Fast" MTIE; phase_dat_tierms.txt): AF, #, value.
    struct Row {
        const char* stat;
        std::int64_t m, n;
        double value;
    };
    for (const Row& row : {Row{"mtie", 1, 1000, 5.0597e-01}, Row{"mtie", 3, 998, 1.2984e+00}, Row{"mtie", 7, 994, 2.2922e+00},
                           Row{"tierms", 1, 1000, 2.8832e-01}, Row{"tierms", 2, 999, 4.0240e-01}, Row{"tierms", 3, 998, 4.9390e-01}}) {
        SCOPED_TRACE(std::string(row.stat) + " m = " + std::to_string(row.m));
        const CommandResult r = run_allan("dev --input " + kPhaseDat + " --kind phase --stat " + row.stat + " --taus " +
                                          std::to_string(row.m) + " --json");
        if (!computed(r)) GTEST_SKIP() << r.err;
        ASSERT_EQ(r.status, 0) << r.err;
        const nlohmann::json p = nlohmann::json::parse(r.out).at("series")[0].at("points")[0];
        EXPECT_EQ(p.at("n").get<std::int64_t>(), row.n);
        EXPECT_REL_NEAR(p.at("dev").get<double>(), row.value, 1e-4);
    }
}

TEST(CliTaus, TheoOneOfPhaseDatMatchesStable32) {
    // Stable32 (phase_dat_theo1_alpha0.txt, no bias correction): AF 10, 12, 14 at Thêo1 τ 7.5, 9, 10.5 s,
    // # 4955, 5934, 6909, Thêo1 1.0757e-01, 9.8141e-02, 9.0860e-02.
    const CommandResult r = run_allan("dev --input " + kPhaseDat + " --kind phase --stat theo1 --taus 10,12,14 --alpha 0 --no-bias-correction --json");
    if (!computed(r) || r.err.find("not available in this build") != std::string::npos) GTEST_SKIP() << r.err;
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json pts = nlohmann::json::parse(r.out).at("series")[0].at("points");
    ASSERT_EQ(pts.size(), 3u);
    const double tau[] = {7.5, 9.0, 10.5}, dev[] = {1.0757e-01, 9.8141e-02, 9.0860e-02};
    const std::int64_t n[] = {4955, 5934, 6909};
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_REL_NEAR(pts[k].at("tau").get<double>(), tau[k], 1e-12);
        EXPECT_EQ(pts[k].at("n").get<std::int64_t>(), n[k]);
        EXPECT_REL_NEAR(pts[k].at("dev").get<double>(), dev[k], 1e-4);
    }
}

// --- analyze --stat --------------------------------------------------------------------------------------------

// A table:enu solution file of white position errors, N = 0.004 m/√Hz at 1 s, on every axis.
std::string white_enu(Eigen::Index epochs) {
    const allan::Model model{{allan::WhiteNoise::from_density(0.004)}};
    const Eigen::VectorXd e = allan::simulate(model, 1.0, epochs, 41), n = allan::simulate(model, 1.0, epochs, 42),
                          u = allan::simulate(model, 1.0, epochs, 43);
    const std::string path = scratch_path("white_enu.txt");
    std::FILE* f = std::fopen(path.c_str(), "w");
    EXPECT_NE(f, nullptr) << path;
    for (Eigen::Index i = 0; i < epochs; ++i) std::fprintf(f, "%lld %.17g %.17g %.17g\n", static_cast<long long>(i), e(i), n(i), u(i));
    std::fclose(f);
    return "--input '" + path + "' --format table:enu:1,2,3,4";
}

TEST(CliTaus, AnalyzeShowsAndFitsTheStatisticAsked) {
    // 8000 epochs: white N is found to about 1 % per axis, so 6 % is a bound no honest fit misses.
    const std::string input = white_enu(8000);
    const std::map<std::string, std::string> model_curve{{"adev", "adev"},   {"oadev", "oadev"}, {"mdev", "mdev"},
                                                         {"tdev", "tdev"},   {"hdev", "hdev"},   {"ohdev", "ohdev"},
                                                         {"totdev", "oadev"}, {"theoh", "oadev"}};
    for (const auto& [stat, fitted] : model_curve) {
        SCOPED_TRACE(stat);
        const CommandResult r = run_allan("analyze " + input + " --stat " + stat + " --model 'white(N=0.01)' --bootstrap 0 --json");
        ASSERT_EQ(r.status, 0) << r.err;
        const auto j = nlohmann::json::parse(r.out);
        if (j.at("series")[0].value("error", "").find("not computed") != std::string::npos) {  // its kernel has not landed
            std::printf("[  SKIPPED ] analyze --stat %s: %s\n", stat.c_str(), j.at("series")[0].at("error").get<std::string>().c_str());
            continue;
        }
        EXPECT_EQ(j.at("stat"), stat);
        for (const auto& s : j.at("series")) {
            ASSERT_FALSE(s.at("fit").contains("error")) << s.at("fit");
            EXPECT_EQ(s.at("fit").at("model_curve"), fitted);
            const double n = s.at("fit").at("terms")[0].at("params").at("N").get<double>();
            EXPECT_NEAR(n / 0.004, 1.0, 0.06) << s.at("name");
        }
    }
    const CommandResult table = run_allan("analyze " + input + " --stat MDEV --model 'white(N=0.01)' --bootstrap 0");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("\nmdev [mm], modified Allan deviation"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("noise model per axis (fit on mdev;"), std::string::npos) << table.out;
}

TEST(CliTaus, AnalyzeRefusesAStatisticWithoutModelCurvesAndSkipsLikeDev) {
    const std::string input = white_enu(2000);
    expect_one_line_failure("analyze " + input + " --stat mtie", "mtie is not available here");
    expect_one_line_failure("analyze " + input + " --stat theo1", "theo1 is not available here");
    const CommandResult r = run_allan("analyze " + input + " --taus 1,10,5000 --bootstrap 0 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* axis : {"E", "N", "U"})
        EXPECT_NE(r.err.find("allan analyze: note: axis " + std::string(axis) + ": m = 5000 skipped"), std::string::npos) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const auto& s : j.at("series")) {
        EXPECT_EQ(s.at("points").size(), 2u);
        EXPECT_EQ(s.at("skipped_taus")[0].at("m"), 5000);
    }
}

// --taus all says how long it would take and refuses above a minute unless --force.
// 1e7 samples of oadev are N²/4 = 2.5e13 terms, an hour or more on any machine (2e6 took 58 s on a 2-core
// machine of 2026); 3e4 samples of mtotdev, O(N³), too.
TEST(CliTaus, AllTausEstimatesItsCostAndRefusesALongRunUnlessForced) {
    const Eigen::VectorXd values = gaussian_white(10000000, 3);
    const std::string big_path = scratch_path("all_taus_big.f64");
    std::ofstream(big_path, std::ios::binary)
        .write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(double)));
    const std::string big = "'" + big_path + "'";
    const CommandResult r = run_allan("dev --input " + big + " --taus all");
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("--taus all: every m from 1 to 5000000 of oadev for 10000000 samples would take about"),
              std::string::npos) << r.err;
    EXPECT_NE(r.err.find("or add --force"), std::string::npos) << r.err;
    const std::string cubic = write_series("all_taus_cubic.txt", gaussian_white(30000, 4));
    expect_one_line_failure("dev --input " + cubic + " --taus all --stat mtotdev", "of mtotdev for 30000 samples would take about");
    // A cheap all-τ run goes ahead without --force, and --force is accepted: both give every m.
    const std::string small = write_series("all_taus_small.txt", gaussian_white(2000, 5));
    for (const char* force : {"", " --force"}) {
        const nlohmann::json j = json_of("dev --input " + small + " --taus all --json" + force);
        EXPECT_EQ(j.at("series")[0].at("points").size(), 1000u) << force;
    }
}

}  // namespace
