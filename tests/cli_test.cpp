// The allan command, run as a user runs it: its JSON against Stable32, its table, and one clear line on
// stderr with a non-zero status for bad arguments and bad files.

#include "support/command.hpp"
#include "support/matchers.hpp"
#include "support/nmea_sentence.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"
#include "support/ubx_frame.hpp"

#include <allan/io/text_series.hpp>
#include <allan/model_spec.hpp>
#include <allan/simulate.hpp>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using namespace allan::test;

TEST(CliDev, JsonMatchesStable32PhaseDat) {
    const CommandResult r = run_allan("dev --input '" + data_path("stable32/PHASE.DAT") + "' --kind phase --taus 1,2,4,8,16,32,64,128 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("stat"), "oadev");
    EXPECT_EQ(j.at("kind"), "phase");
    EXPECT_EQ(j.at("tau0"), 1.0);
    ASSERT_EQ(j.at("series").size(), 1u);
    const auto& s = j.at("series")[0];
    EXPECT_EQ(s.at("name"), "1");
    EXPECT_EQ(s.at("samples"), 1001);
    const auto ref = load_stable32("stable32/phase_dat_oadev_octave.txt");
    ASSERT_EQ(s.at("points").size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
        const auto& p = s.at("points")[i];
        EXPECT_EQ(p.at("m").get<std::int64_t>(), ref[i].m);
        EXPECT_EQ(p.at("n").get<std::int64_t>(), ref[i].n);
        EXPECT_REL_NEAR(p.at("tau").get<double>(), ref[i].tau, 1e-12);
        EXPECT_REL_NEAR(p.at("dev").get<double>(), ref[i].dev, 1e-4);
    }
}

TEST(CliDev, EveryStatisticWithStable32IntervalsOnPhaseDat) {
    for (const char* stat : {"adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev"}) {
        SCOPED_TRACE(stat);
        const auto ref = load_stable32(std::string("stable32/phase_dat_") + stat + "_octave.txt");
        std::string taus;
        for (const auto& row : ref) taus += (taus.empty() ? "" : ",") + std::to_string(row.m);
        // Stable32 computed these intervals with α fixed at 0.
        const CommandResult r = run_allan("dev --input '" + data_path("stable32/PHASE.DAT") + "' --kind phase --stat " +
                                          stat + " --alpha 0 --taus " + taus + " --json");
        ASSERT_EQ(r.status, 0) << r.err;
        const auto j = nlohmann::json::parse(r.out);
        EXPECT_EQ(j.at("stat"), stat);
        EXPECT_EQ(j.at("confidence"), 0.683);
        const auto& pts = j.at("series")[0].at("points");
        ASSERT_EQ(pts.size(), ref.size());
        for (std::size_t i = 0; i < ref.size(); ++i) {
            EXPECT_EQ(pts[i].at("n").get<std::int64_t>(), ref[i].n);
            EXPECT_EQ(pts[i].at("alpha").get<int>(), 0);
            EXPECT_GT(pts[i].at("edf").get<double>(), 0.0);
            EXPECT_REL_NEAR(pts[i].at("dev").get<double>(), ref[i].dev, 1e-4);
            // TOTDEV at m = 1: SP 1065 Table 7 gives 1.5·N_x degrees of freedom, more than its n terms allow;
            // the interval is the one of EDF = n (deviation_test.cpp checks it), so only m >= 2 is Stable32's.
            if (std::string(stat) == "totdev" && ref[i].m == 1) {
                EXPECT_EQ(pts[i].at("edf").get<double>(), static_cast<double>(ref[i].n));
                continue;
            }
            EXPECT_REL_NEAR(pts[i].at("ci_lo").get<double>(), ref[i].lo, 1e-3);
            EXPECT_REL_NEAR(pts[i].at("ci_hi").get<double>(), ref[i].hi, 1e-3);
        }
    }
}

TEST(CliDev, IdentifiedNoiseOnGpsMatchesStable32) {
    const auto ref = load_stable32("stable32/stable32_MDEV_octave.txt");
    const CommandResult r = run_allan("dev --input '" + data_path("stable32/gps_1pps_phase_data.txt.gz") +
                                      "' --kind phase --stat mdev --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& pts = j.at("series")[0].at("points");
    ASSERT_GE(pts.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
        EXPECT_EQ(pts[i].at("alpha").get<int>(), ref[i].alpha) << "m = " << ref[i].m;
        EXPECT_REL_NEAR(pts[i].at("ci_lo").get<double>(), ref[i].lo, 1e-2);
        EXPECT_REL_NEAR(pts[i].at("ci_hi").get<double>(), ref[i].hi, 1e-2);
    }
}

TEST(CliDev, NonOverlappingDecadeOnFrequencyDataWithTau0) {
    const auto ref = load_stable32("stable32/pink_adev.txt");
    const CommandResult r = run_allan("dev --input '" + data_path("stable32/pink_frequency.txt") +
                            "' --tau0 42 --stat adev --taus decade --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto pts = nlohmann::json::parse(r.out).at("series")[0].at("points");
    ASSERT_GT(pts.size(), 5u);
    for (const auto& p : pts) {
        const auto m = p.at("m").get<std::int64_t>();
        EXPECT_REL_NEAR(p.at("tau").get<double>(), 42.0 * static_cast<double>(m), 1e-12);
        for (const auto& row : ref)
            if (row.m == m) {
                EXPECT_REL_NEAR(p.at("dev").get<double>(), row.dev, 1e-4);
                EXPECT_EQ(p.at("n").get<std::int64_t>(), row.n);
            }
    }
}

TEST(CliDev, SeveralColumnsAndTheTable) {
    const std::string file = scratch_path("cols.txt");
    std::ofstream(file) << "# t a b\n0 1 10\n1 3 10\n2 2 13\n3 5 12\n4 4 16\n";
    const CommandResult j = run_allan("dev --input '" + file + "' --columns 2,3 --json");
    ASSERT_EQ(j.status, 0) << j.err;
    const auto series = nlohmann::json::parse(j.out).at("series");
    ASSERT_EQ(series.size(), 2u);
    EXPECT_EQ(series[1].at("name"), "3");
    // Column 2 at m = 1: differences 2, −1, 3, −1 → AVAR = (4 + 1 + 9 + 1)/(2·4) = 15/8.
    EXPECT_REL_NEAR(series[0].at("points")[0].at("avar").get<double>(), 15.0 / 8.0, 1e-14);
    const CommandResult t = run_allan("dev --input '" + file + "' --column 2");
    ASSERT_EQ(t.status, 0) << t.err;
    EXPECT_NE(t.out.find("# series 2: 5 samples, 0 missing"), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("1.369306e+00"), std::string::npos) << t.out;  // √(15/8)
}

// --- allan model and allan simulate ----------------------------------------------------------------

TEST(CliModel, JsonGivesTheClosedFormsPerTerm) {
    // white N = 2: ADEV = N/√τ; rw K = 0.3: ADEV = K√(τ/3) (IEEE 952 Annex C).
    const CommandResult r = run_allan("model --model 'white(N=2) + rw(K=0.3)' --taus 1,4,300 --tau-max 1000 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("model"), "white(N=2) + rw(K=0.3)");
    const auto& pts = j.at("points");
    ASSERT_EQ(pts.size(), 3u);
    for (const auto& p : pts) {
        const double tau = p.at("tau").get<double>();
        const double white = 2 / std::sqrt(tau), rw = 0.3 * std::sqrt(tau / 3);
        EXPECT_REL_NEAR(p.at("terms")[0].at("adev").get<double>(), white, 1e-12);
        EXPECT_REL_NEAR(p.at("terms")[1].at("adev").get<double>(), rw, 1e-12);
        EXPECT_REL_NEAR(p.at("adev").get<double>(), std::sqrt(white * white + rw * rw), 1e-12);
        EXPECT_REL_NEAR(p.at("avar").get<double>(), white * white + rw * rw, 1e-12);
    }
}

TEST(CliModel, DiscreteFlickerIsTheSimulatorsProcess) {
    // m = 1 of Kasdin & Walter's sampled flicker: σ² = 2B²/π exactly (∫₀^{π/2} sin x dx = 1).
    const CommandResult r = run_allan("model --model 'flicker(B=2)' --discrete --tau0 1 --taus 1 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_REL_NEAR(nlohmann::json::parse(r.out).at("points")[0].at("avar").get<double>(), 8.0 / 3.141592653589793, 1e-9);
}

TEST(CliModel, DiscreteRandomWalkAtTheSampleInterval) {
    // Sampled random walk: AVAR = K²τ0(2m² + 1)/(6m) (docs/design.md §3); at m = 1, K²τ0/2 rather than K²τ0/3.
    const CommandResult r = run_allan("model --model 'rw(K=0.3)' --tau0 2 --discrete --taus 1 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_REL_NEAR(nlohmann::json::parse(r.out).at("points")[0].at("avar").get<double>(), 0.09 * 2 * 3 / 6, 1e-12);
}

TEST(CliSimulate, SeriesFollowsTheModelThroughAllanDev) {
    const std::string file = scratch_path("sim.txt");
    const std::string spec = "'white(N=0.5) + gm(tc=20, sigma=1)'";
    const CommandResult s = run_allan("simulate --model " + spec + " --tau0 1 --n 20000 --seed 7 --output '" + file + "'");
    ASSERT_EQ(s.status, 0) << s.err;
    EXPECT_EQ(s.out, "");
    const CommandResult again = run_allan("simulate --model " + spec + " --tau0 1 --n 20000 --seed 7");
    EXPECT_EQ(again.out, slurp(file));  // the same seed gives the same digits
    EXPECT_NE(run_allan("simulate --model " + spec + " --tau0 1 --n 20000 --seed 8").out, again.out);
    const CommandResult dev = run_allan("dev --input '" + file + "' --taus 1,4,16,64,256 --ci 0.999 --json");
    const CommandResult model = run_allan("model --model " + spec + " --tau0 1 --discrete --taus 1,4,16,64,256 --json");
    ASSERT_EQ(dev.status, 0) << dev.err;
    ASSERT_EQ(model.status, 0) << model.err;
    const auto d = nlohmann::json::parse(dev.out), m = nlohmann::json::parse(model.out);
    const auto& dp = d.at("series")[0].at("points");
    const auto& mp = m.at("points");
    ASSERT_EQ(dp.size(), mp.size());
    for (std::size_t i = 0; i < dp.size(); ++i) {
        const double truth = mp[i].at("adev").get<double>();
        EXPECT_LE(dp[i].at("ci_lo").get<double>(), truth) << "tau " << mp[i].at("tau");
        EXPECT_GE(dp[i].at("ci_hi").get<double>(), truth) << "tau " << mp[i].at("tau");
    }
    // 17 significant digits per line: every value reads back to the library's double exactly.
    const Eigen::VectorXd y = allan::simulate(allan::parse_model("white(N=0.5) + gm(tc=20, sigma=1)"), 1.0, 20000, 7);
    std::istringstream lines(again.out);
    std::string line;
    for (Eigen::Index k = 0; k < 100 && std::getline(lines, line); ++k) EXPECT_EQ(std::strtod(line.c_str(), nullptr), y(k));
}

TEST(CliSimulate, TextHas17DigitsReadsBackBitwiseAndIsTheSameForAnyThreadCount) {
    // More than one wave of 32 blocks of 2^16 values, so the formatting and writing overlap.
    const std::string one = scratch_path("sim_threads1.txt"), three = scratch_path("sim_threads3.txt");
    const std::string spec = "'white(N=3.9e-3) + rw(K=1e-5) + gm(tc=175.4, sigma=9.1e-3) + flicker(B=1e-3)'";
    const std::int64_t n = (std::int64_t(1) << 21) + 54321;
    const std::string args = " --tau0 1 --n " + std::to_string(n) + " --seed 5 --output ";
    ASSERT_EQ(run_allan("--threads 1 simulate --model " + spec + args + "'" + one + "'").status, 0);
    ASSERT_EQ(run_allan("--threads 3 simulate --model " + spec + args + "'" + three + "'").status, 0);
    const std::string text = slurp(one);
    EXPECT_EQ(slurp(three) == text, true) << "the bytes differ between 1 and 3 threads";
    // Read back by the library's reader: the very doubles allan::simulate makes.
    const Eigen::VectorXd y = allan::simulate(allan::parse_model(spec.substr(1, spec.size() - 2)), 1.0, n, 5);
    const allan::io::TextSeries back = allan::io::read_text_series(one);
    ASSERT_EQ(back.rows, n);
    std::int64_t differ = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) differ += !(back.values[0](k) == y(k));
    EXPECT_EQ(differ, 0) << "values that do not read back bitwise";
    // 17 significant digits, printf's %.17g, line by line (the first 5000).
    std::istringstream lines(text);
    std::string line;
    for (int k = 0; k < 5000 && std::getline(lines, line); ++k) {
        char expected[40];
        std::snprintf(expected, sizeof expected, "%.17g", y(k));
        EXPECT_EQ(line, expected) << "line " << k;
    }
}

std::string gnss(const std::string& name) { return "'" + data_path("gnss/" + name) + "'"; }
std::string madoca(const std::string& name) {
    return "'" + allan::test::example_data_path("madoca_malib_tsukuba_2024/" + name) + "'";
}

// --- allan psd ------------------------------------------------------------------------------------------

TEST(CliPsd, JsonOfWhiteNoiseAtItsLevel) {
    // White N = 0.1 at τ0 = 0.5 s: one-sided level 2N² = 0.02 u²/Hz at every frequency.
    const std::string file = scratch_path("psd_white.txt");
    ASSERT_EQ(run_allan("simulate --model 'white(N=0.1)' --tau0 0.5 --n 65536 --seed 9 --output '" + file + "'").status, 0);
    const CommandResult r = run_allan("psd --input '" + file + "' --tau0 0.5 --bins-per-decade 5 --model 'white(N=0.1)' --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& s = j.at("series")[0];
    EXPECT_EQ(s.at("segments"), 7);
    double weighted = 0, count = 0;
    for (const auto& p : s.at("points")) {
        EXPECT_REL_NEAR(p.at("model_psd").get<double>(), 0.02, 1e-12);  // 2·0.1² in floating point
        EXPECT_LT(p.at("ci_lo").get<double>(), p.at("ci_hi").get<double>());
        weighted += p.at("psd").get<double>() * p.at("n").get<double>();
        count += p.at("n").get<double>();
        EXPECT_GT(p.at("f").get<double>(), 0.0);
    }
    EXPECT_NEAR(weighted / count, 0.02, 0.02 * 0.02);  // 8192 estimates × 7 segments: under 1 % standard error
}

TEST(CliPsd, GapsAreFilledAndCountedAndTooShortSaysWhatItNeeds) {
    // 4096 white samples with 5 missing (`nan` lines): L = 1024 (4096/4), 7 segments at stride 512; each gap
    // is one sample (<= 10, 1 % of L), so every segment is used and each missing sample is filled once.
    const Eigen::VectorXd y = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 4096, 41);
    const std::string file = scratch_path("psd_gaps.txt");
    {
        std::ofstream out(file);
        out.precision(17);
        for (Eigen::Index i = 0; i < y.size(); ++i) {
            if (i == 10 || i == 600 || i == 1500 || i == 2999 || i == 4000) out << "nan\n";
            else out << y(i) << "\n";
        }
    }
    const CommandResult r = run_allan("psd --input '" + file + "' --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const auto& s = j.at("series")[0];
    EXPECT_EQ(s.at("segment_length"), 1024);
    EXPECT_EQ(s.at("segments"), 7);
    EXPECT_EQ(s.at("skipped"), 0);
    EXPECT_EQ(s.at("filled"), 5);  // 600, 1500 and 2999 lie in two segments each, and count once
    EXPECT_EQ(s.at("filled_segments"), 6);  // all but [1536, 2560)
    const CommandResult table = run_allan("psd --input '" + file + "'");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("# series 1: 7 segments of 1024 samples (0 skipped for gaps), 5 missing samples filled by linear "
                             "interpolation in 6 segments, tau0 1 s"),
              std::string::npos)
        << table.out;
    // --max-fill 0 skips the segments with a gap instead: [0,1024), [512,1536), [1024,2048), [2048,3072),
    // [2560,3584) and [3072,4096) hold one; only [1536,2560) is clean, 1 of 7 < 4, so the segments shorten.
    const CommandResult strict = run_allan("psd --input '" + file + "' --max-fill 0");
    ASSERT_EQ(strict.status, 0) << strict.err;
    EXPECT_NE(strict.out.find(", shortened from 1024 for gaps"), std::string::npos) << strict.out;
    EXPECT_EQ(strict.out.find("filled"), std::string::npos) << strict.out;

    const std::string three = scratch_path("psd_three.txt");
    std::ofstream(three) << "1.0\n2.5\n0.5\n";
    expect_one_line_failure("psd --input '" + three + "'", "psd needs at least 8 samples, got 3");
    expect_one_line_failure("psd --input '" + file + "' --max-fill 1", "--max-fill must lie in [0, 1)");
}

// --- allan fit ------------------------------------------------------------------------------------------

TEST(CliFit, EveryOfferedStatisticWithItsModelCurve) {
    // The command fits each --stat it offers with that statistic's model curve (fit_test checks the values):
    // white N = 1 comes back near 1 from mdev, tdev, hdev and ohdev curves, and from totdev and theoh fitted
    // as the Allan variance they estimate; a statistic without model curves is refused in one line.
    const std::string file = scratch_path("fit_stat.txt");
    ASSERT_EQ(run_allan("simulate --model 'white(N=1)' --tau0 1 --n 50000 --seed 21 --output '" + file + "'").status, 0);
    const std::pair<const char*, const char*> fitted_as[] = {{"adev", "adev"}, {"oadev", "oadev"}, {"mdev", "mdev"},   {"tdev", "tdev"},
                                                             {"hdev", "hdev"}, {"ohdev", "ohdev"}, {"totdev", "oadev"}, {"theoh", "oadev"}};
    for (const auto& [stat, curve] : fitted_as) {
        const CommandResult r = run_allan("fit --input '" + file + "' --stat " + stat + " --model 'white(N=3)' --json");
        ASSERT_EQ(r.status, 0) << stat << ": " << r.err;
        const auto j = nlohmann::json::parse(r.out);
        EXPECT_EQ(j.at("stat"), stat);
        EXPECT_EQ(j.at("series")[0].at("model_curve"), curve) << stat;
        EXPECT_NEAR(j.at("series")[0].at("terms")[0].at("params").at("N").get<double>(), 1.0, 0.03) << stat;
    }
    expect_one_line_failure("fit --input '" + file + "' --stat mtie --model 'white(N=3)'", "mtie");
}

TEST(CliFit, JsonOfAFixedStructureAndRepeatability) {
    // Two simulated white + GM series; the fit of the true structure lands near the truth in both, and
    // the repeatability block gives mean and std per parameter over the two.
    const std::string spec = "'white(N=0.01) + gm(tc=50, sigma=0.02)'";
    const std::string a = scratch_path("fit_a.txt"), b = scratch_path("fit_b.txt");
    ASSERT_EQ(run_allan("simulate --model " + spec + " --tau0 1 --n 40000 --seed 11 --output '" + a + "'").status, 0);
    ASSERT_EQ(run_allan("simulate --model " + spec + " --tau0 1 --n 40000 --seed 12 --output '" + b + "'").status, 0);
    const CommandResult r = run_allan("fit --input '" + a + "' --input '" + b + "' --model 'white(N=0.02) + gm(tc=20, sigma=0.01)' --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j.at("series").size(), 2u);
    for (const auto& s : j.at("series")) {
        EXPECT_NO_THROW(allan::parse_model(s.at("model").get<std::string>()));
        ASSERT_EQ(s.at("terms").size(), 2u);
        for (const auto& t : s.at("terms")) {
            if (t.at("type") == "white") {
                EXPECT_NEAR(t.at("params").at("N").get<double>(), 0.01, 0.001);
            }
            if (t.at("type") == "gm") {
                EXPECT_NEAR(t.at("params").at("tc").get<double>(), 50, 25);
                EXPECT_GT(t.at("sd").at("sigma").get<double>(), 0.0);
            }
        }
        EXPECT_GT(s.at("cost").get<double>(), 0.0);
        EXPECT_FALSE(s.at("points").empty());
    }
    ASSERT_EQ(j.at("repeatability").size(), 3u);  // N, tc, sigma
    EXPECT_EQ(j.at("repeatability")[0].at("series"), 2);
}

TEST(CliFit, AutoOnASolutionFileFitsEachAxis) {
    const CommandResult r = run_allan("fit --input " + gnss("rtklib_demo1_out.pos") + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j.at("series").size(), 3u);
    EXPECT_EQ(j.at("series")[1].at("name"), "N");
}

// The verdict of a fit's JSON recomputed from its points (dev, model_dev, edf) with the textbook formulas:
// the 95 % interval dev·√(ν/χ²_ν(0.975)) … dev·√(ν/χ²_ν(0.025)) (NIST SP 1065 eq. 45) and the residual
// (ln(dev²/model_dev²) − ψ(ν/2) + ln(ν/2))/√ψ′(ν/2) of the log-domain objective. Points with
// fewer than 3 EDF, which the fit leaves out (FitOptions::min_edf), are listed but not judged.
void expect_verdict_of_its_points(const nlohmann::json& fit) {
    const auto& v = fit.at("verdict");
    const auto& points = fit.at("points");
    std::size_t parameters = 0;
    for (const auto& t : fit.at("terms")) parameters += t.at("params").size();
    int with_edf = 0, outside = 0;
    double chi2 = 0, worst = 1, worst_tau = 0, worst_outside = 1;
    for (const auto& p : points) {
        const double dev = p.at("dev"), model = p.at("model_dev"), ratio = p.at("ratio");
        EXPECT_REL_NEAR(ratio, model / dev, 1e-12);
        if (p.at("edf").is_null() || p.at("edf").get<double>() < 3) {
            EXPECT_TRUE(p.at("inside95").get<bool>());
            continue;
        }
        if (std::abs(std::log(ratio)) > std::abs(std::log(worst))) worst = ratio, worst_tau = p.at("tau");
        const double nu = p.at("edf");
        ++with_edf;
        const boost::math::chi_squared law(nu);
        const double lo = dev * std::sqrt(nu / boost::math::quantile(law, 0.975)), hi = dev * std::sqrt(nu / boost::math::quantile(law, 0.025));
        const bool inside = lo <= model && model <= hi;
        if (std::abs(model / lo - 1) > 1e-9 && std::abs(model / hi - 1) > 1e-9) {  // not on a bound
            EXPECT_EQ(p.at("inside95").get<bool>(), inside) << "tau = " << p.at("tau") << ": " << lo << " " << model << " " << hi;
        }
        if (!p.at("inside95").get<bool>()) {
            ++outside;
            if (std::abs(std::log(ratio)) > std::abs(std::log(worst_outside))) worst_outside = ratio;
        }
        const double r = (2 * std::log(dev / model) - boost::math::digamma(nu / 2) + std::log(nu / 2)) / std::sqrt(boost::math::trigamma(nu / 2));
        chi2 += r * r;
    }
    EXPECT_EQ(v.at("outside").get<int>(), outside);
    EXPECT_EQ(v.at("dof").get<int>(), with_edf - static_cast<int>(parameters));
    EXPECT_REL_NEAR(v.at("chi2").get<double>(), chi2, 1e-9);
    EXPECT_REL_NEAR(v.at("chi2_per_dof").get<double>(), chi2 / (with_edf - static_cast<double>(parameters)), 1e-9);
    EXPECT_REL_NEAR(v.at("worst_ratio").get<double>(), worst, 1e-12);
    EXPECT_EQ(v.at("worst_tau").get<double>(), worst_tau);
    // Not acceptable: outside at more than 10 % of the points, or one outside by more than a factor 2.
    const bool acceptable = !(outside > 0.1 * with_edf) && std::abs(std::log(worst_outside)) <= std::log(2.0);
    EXPECT_EQ(v.at("acceptable").get<bool>(), acceptable);
    EXPECT_EQ(v.at("warning").get<std::string>().empty(), acceptable) << v.at("warning");
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

const std::string kWhiteGm = "'white(N=0.01) + gm(tc=50, sigma=0.02)'";

// A white + GM series of 40000 samples at 1 s, written once.
std::string white_gm_series() {
    const std::string path = scratch_path("verdict_white_gm.txt");
    static const bool written = run_allan("simulate --model " + kWhiteGm + " --tau0 1 --n 40000 --seed 31 --output '" + path + "'").status == 0;
    EXPECT_TRUE(written);
    return "'" + path + "'";
}

TEST(CliFit, VerdictAndPredictiveCheckOfTheTrueStructure) {
    const CommandResult r = run_allan("fit --input " + white_gm_series() + " --model " + kWhiteGm + " --check 30 --seed 7 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto s = nlohmann::json::parse(r.out).at("series").at(0);
    expect_verdict_of_its_points(s);
    for (const auto& t : s.at("terms"))
        for (const auto& [name, value] : t.at("params").items()) {
            EXPECT_TRUE(t.at("identifiable").at(name).is_boolean()) << name;
            EXPECT_TRUE(t.at("note").at(name).is_string()) << name;
        }
    // The envelope of 30 series of the fitted model is [min, max] of their deviations (Hyndman–Fan 6 at
    // K = 30); the model's own deviation √E[avar] lies inside it unless all 30 fall on one side of it
    // (probability < 1e-4 per point even at one EDF, where √E[avar] is the 68th percentile).
    const auto& check = s.at("check");
    EXPECT_EQ(check.at("replicas"), 30);
    EXPECT_EQ(check.at("seed").get<std::uint64_t>(), 7 + (std::uint64_t{1} << 32));
    EXPECT_EQ(check.at("gaps"), 0);
    const auto& points = s.at("points");
    ASSERT_EQ(check.at("points").size(), points.size());
    int outside = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const auto& c = check.at("points")[k];
        const double lo = c.at("lo"), hi = c.at("hi"), dev = points[k].at("dev"), model = points[k].at("model_dev");
        EXPECT_EQ(c.at("tau"), points[k].at("tau"));
        EXPECT_TRUE(lo <= model && model <= hi) << "tau = " << c.at("tau") << ": " << lo << " " << model << " " << hi;
        EXPECT_EQ(c.at("inside").get<bool>(), lo <= dev && dev <= hi);
        outside += !c.at("inside").get<bool>();
    }
    EXPECT_EQ(check.at("outside").get<int>(), outside);

    // The table says the same in two lines after the parameters.
    const CommandResult table = run_allan("fit --input " + white_gm_series() + " --model " + kWhiteGm + " --check 30 --seed 7");
    ASSERT_EQ(table.status, 0) << table.err;
    const auto& v = s.at("verdict");
    const auto with_edf = std::count_if(points.begin(), points.end(), [](const nlohmann::json& p) { return !p.at("edf").is_null() && p.at("edf").get<double>() >= 3; });
    const double worst_tau = v.at("worst_tau");  // τ from 1000 s on in whole seconds, else 4 digits
    char expected[200];
    std::snprintf(expected, sizeof expected,
                  worst_tau >= 1000 ? "#   verdict: chi2/dof %.3g, worst model/data %.3g at tau = %.0f s, %d of %zu points outside the 95 %% interval"
                                    : "#   verdict: chi2/dof %.3g, worst model/data %.3g at tau = %.4g s, %d of %zu points outside the 95 %% interval",
                  v.at("chi2_per_dof").get<double>(), v.at("worst_ratio").get<double>(), worst_tau, v.at("outside").get<int>(),
                  static_cast<std::size_t>(with_edf));
    const std::vector<std::string> lines = lines_of(table.out);
    EXPECT_NE(std::find(lines.begin(), lines.end(), expected), lines.end()) << table.out;
    const std::string check_line = "#   predictive check (30 series): data inside the simulated 95 % envelope at " +
                                   std::to_string(points.size() - static_cast<std::size_t>(outside)) + " of " + std::to_string(points.size()) + " tau";
    EXPECT_NE(std::find(lines.begin(), lines.end(), check_line), lines.end()) << table.out;
}

TEST(CliFit, WarnsOnStderrWhenTheModelCannotFollowTheData) {
    // White noise alone cannot follow the GM hump: outside the data's intervals at many τ.
    const CommandResult r = run_allan("fit --input " + white_gm_series() + " --model 'white(N=0.01)' --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto s = nlohmann::json::parse(r.out).at("series").at(0);
    expect_verdict_of_its_points(s);
    const auto& v = s.at("verdict");
    ASSERT_FALSE(v.at("acceptable").get<bool>());
    EXPECT_EQ(r.err, "allan fit: warning: series " + s.at("name").get<std::string>() + ": " + v.at("warning").get<std::string>() + "\n");
    EXPECT_EQ(v.at("warning").get<std::string>().rfind("model outside the data's 95 % interval at tau = ", 0), 0u) << v.at("warning");
    // The table run warns alike.
    const CommandResult table = run_allan("fit --input " + white_gm_series() + " --model 'white(N=0.01)'");
    EXPECT_EQ(table.err, r.err);
}

TEST(CliFit, FlagsAParameterTheDataDoNotDetermine) {
    // White noise fitted with white + random walk: K is not determined (its sd exceeds it, or is unknown).
    // The bootstrap's sd says so for every seed tried (8 of 8); the Gauss–Newton sd, which treats the
    // correlated points as independent, understates it and calls K determined for about 2 seeds in 3.
    const std::string path = scratch_path("verdict_white.txt");
    ASSERT_EQ(run_allan("simulate --model 'white(N=1)' --tau0 1 --n 20000 --seed 5 --output '" + path + "'").status, 0);
    const CommandResult r = run_allan("fit --input '" + path + "' --model 'white(N=1) + rw(K=1e-3)' --bootstrap 40 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto terms = nlohmann::json::parse(r.out).at("series").at(0).at("terms");
    bool flagged = false;
    for (const auto& t : terms)
        for (const auto& [name, id] : t.at("identifiable").items()) {
            const auto& sd = t.at("sd").at(name);
            EXPECT_TRUE(sd.is_null() || sd.get<double>() >= 0) << name;
            if (id.get<bool>()) continue;
            flagged = true;
            EXPECT_FALSE(t.at("note").at(name).get<std::string>().empty()) << name;
        }
    EXPECT_TRUE(flagged) << terms;
    const CommandResult table = run_allan("fit --input '" + path + "' --model 'white(N=1) + rw(K=1e-3)' --bootstrap 40");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("  (not identifiable"), std::string::npos) << table.out;
}

// --- allan errors, and allan dev on solution files ---------------------------------------------------


TEST(CliFit, NoRepeatabilityAcrossDifferentStructures) {
    // MADOCA PPP-AR, all epochs: auto gives each axis its own structure, and a mean over "the first
    // parameter" of a random walk and of a Gauss–Markov term would mean nothing.
    const CommandResult r = run_allan("fit --input " + madoca("MALIB_OSS_data_obsnav_240822-1100.pp.pos") + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    std::vector<std::string> structures;
    for (const auto& s : j.at("series")) {
        std::string types;
        for (const auto& t : s.at("terms")) types += t.at("type").get<std::string>() + " ";
        structures.push_back(types);
    }
    ASSERT_EQ(structures.size(), 3u);
    ASSERT_TRUE(structures[0] != structures[1] || structures[1] != structures[2]) << "the axes share a structure";
    EXPECT_FALSE(j.contains("repeatability")) << j.at("repeatability");
}

TEST(CliErrors, RtklibBaselineJsonAboutTheMean) {
    const CommandResult r = run_allan("errors --input " + gnss("rtklib_demo1_out.pos") + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("format"), "rtklib-enu");
    EXPECT_EQ(j.at("epochs"), 4230);  // 17:24:57–18:35:26 at 1 Hz, none missing
    EXPECT_EQ(j.at("gaps"), 0);
    EXPECT_EQ(j.at("tau0"), 1.0);
    ASSERT_EQ(j.at("e").size(), 4230u);
    double mean_u = 0;
    for (const auto& v : j.at("u")) mean_u += v.get<double>() / 4230;
    EXPECT_NEAR(mean_u, 0.0, 1e-6);  // about the mean position
    for (const char* k : {"lat", "lon", "h", "x", "y", "z"}) EXPECT_TRUE(j.at("reference").contains(k)) << k;
}

TEST(CliErrors, PppAboutTheMeanOfItsFixedEpochs) {
    // MALIB PPP-AR: the mean of its 2836 Q = 1 epochs is 36.0687420437 N, 140.1283468910 E, 112.6029 m
    // (computed from the file beforehand, 1e-10° = 0.01 mm, 0.1 mm in h). About that point, the Q = 1 errors average to zero.
    const CommandResult r = run_allan("errors --input " + madoca("MALIB_OSS_data_obsnav_240822-1100.pp.pos") +
                                      " --ref 36.0687420437,140.1283468910,112.6029 --quality 1 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("epochs"), 2836);
    EXPECT_EQ(j.at("filtered"), 758);
    EXPECT_EQ(j.at("gaps").get<std::int64_t>() + 2836, static_cast<std::int64_t>(j.at("e").size()));
    EXPECT_NEAR(j.at("statistics").at("e").at("mean").get<double>(), 0.0, 1e-4);
    EXPECT_NEAR(j.at("statistics").at("n").at("mean").get<double>(), 0.0, 1e-4);
    EXPECT_NEAR(j.at("statistics").at("u").at("mean").get<double>(), 0.0, 2e-4);
    EXPECT_EQ(j.at("e")[0], nullptr);  // the first epoch is Q = 6: filtered, a gap
}

TEST(CliErrors, NmeaAboutTheGsiDailyCoordinates) {
    // CLAS PPP-RTK of GEONET 0627 on 2019-08-27 about that day's GSI F3 coordinates (36.103633693 N,
    // 140.08631873 E, 69.750035 m): a fixed PPP-RTK solution is within decimetres of them.
    const CommandResult r = run_allan("errors --input " + gnss("ref_L6.nmea.gz") + " --ref-file " + gnss("960627.19.pos") + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("format"), "nmea");
    EXPECT_NEAR(j.at("reference").at("lat").get<double>(), 36.103633693, 1e-12);
    EXPECT_NEAR(j.at("reference").at("h").get<double>(), 69.750035, 1e-6);  // GSI's F3 file prints 6 decimals
    EXPECT_EQ(j.at("epochs"), 3580);
    const auto& st = j.at("statistics");
    EXPECT_LT(std::abs(st.at("e").at("mean").get<double>()), 0.2);
    EXPECT_LT(std::abs(st.at("u").at("mean").get<double>()), 0.3);
    EXPECT_GT(st.at("drms2").get<double>(), 0.0);
}

TEST(CliDev, SolutionFileGivesTheSameCurvesAsItsErrorTable) {
    // Two routes to the same numbers: allan dev on the solution file, and allan dev on the t e n u table
    // that allan errors writes (printed to 1e-6 m).
    const std::string table = scratch_path("errors.txt");
    const CommandResult e = run_allan("errors --input " + gnss("rtklib_demo1_out.pos") + " --output '" + table + "'");
    ASSERT_EQ(e.status, 0) << e.err;
    EXPECT_NE(slurp(table).find("# horizontal: CEP50"), std::string::npos);
    const CommandResult direct = run_allan("dev --input " + gnss("rtklib_demo1_out.pos") + " --taus 1,16,256 --json");
    const CommandResult via = run_allan("dev --input '" + table + "' --columns 2,3,4 --taus 1,16,256 --json");
    ASSERT_EQ(direct.status, 0) << direct.err;
    ASSERT_EQ(via.status, 0) << via.err;
    const auto d = nlohmann::json::parse(direct.out), v = nlohmann::json::parse(via.out);
    ASSERT_EQ(d.at("series").size(), 3u);
    EXPECT_EQ(d.at("series")[2].at("name"), "U");
    for (std::size_t s = 0; s < 3; ++s)
        for (std::size_t i = 0; i < 3; ++i)
            EXPECT_REL_NEAR(d.at("series")[s].at("points")[i].at("dev").get<double>(),
                            v.at("series")[s].at("points")[i].at("dev").get<double>(), 1e-4);
}

TEST(CliErrors, BadInputsNameTheFileAndLine) {
    const std::string good = slurp(data_path("gnss/rtklib_demo1_out.pos"));
    auto write = [](const std::string& name, const std::string& text) {
        const std::string path = scratch_path(name);
        std::ofstream(path, std::ios::binary) << text;
        return path;
    };
    // The first data row of demo1 is line 26 (25 header lines).
    const std::size_t row = good.find("\n2015/12/14 17:24:58") + 1;
    const std::string truncated = good.substr(0, row + 40) + "\n" + good.substr(good.find('\n', row) + 1);
    const std::string garbled = good.substr(0, row + 30) + "x" + good.substr(row + 31);
    std::string backwards = good;
    backwards.replace(backwards.find("2015/12/14 17:25:00"), 19, "2015/12/14 17:24:50");
    const std::string binary = std::string("\x7f" "ELF\0\0\x01", 7) + good;
    const std::string t = write("trunc.pos", truncated), g = write("garbled.pos", garbled), b = write("back.pos", backwards),
                      z = write("empty.pos", ""), x = write("binary.pos", binary);
    expect_one_line_failure("errors --input '" + t + "'", t + ":");
    expect_one_line_failure("errors --input '" + g + "'", g + ":");
    expect_one_line_failure("errors --input '" + b + "'", "backwards");
    expect_one_line_failure("errors --input '" + z + "'", z);
    expect_one_line_failure("errors --input '" + x + "'", x);
    expect_one_line_failure("errors --input /nonexistent/solution.pos", "/nonexistent/solution.pos");
    expect_one_line_failure("errors --input " + gnss("rtklib_demo1_out.pos") + " --ref 1,2", "--ref");
    expect_one_line_failure("errors --input " + gnss("rtklib_demo1_out.pos") + " --ref-ecef 1,2,x", "--ref-ecef");
    expect_one_line_failure("errors --input " + gnss("rtklib_demo1_out.pos") + " --format gpx", "gpx");
}

TEST(CliErrors, ReceiverLogsSayWhatWasSkippedAndNoted) {
    // A u-blox log: NAV-TIMEGPS + NAV-PVT each second, with NMEA between the frames; read as UBX, with the
    // skip counts and the note in the header and in the JSON.
    std::string ubx;
    for (std::uint32_t k = 0; k < 4; ++k) {
        const std::uint32_t itow = 100000 + 1000 * k;
        ubx += ubx_frame(0x01, 0x20, UbxPayload(16).u4(0, itow).i2(8, 2200).u1(11, 0x07).bytes()) +
               ubx_frame(0x01, 0x07, UbxPayload(92).u4(0, itow).u1(20, 3).u1(21, 0x81).i4(24, 1400863187).i4(28, 361036337)
                                         .i4(32, 69750 + static_cast<std::int32_t>(k)).bytes()) +
               nmea_line("GNGGA,000000.00,3606.2180,N,14005.1791,E,4,12,0.8,32.0,M,38.0,M,,") + nmea_line("GNGSA,A,3");
    }
    const std::string path = scratch_path("receiver.ubx");
    std::ofstream(path, std::ios::binary) << ubx;
    const CommandResult t = run_allan("errors --input '" + path + "'");
    ASSERT_EQ(t.status, 0) << t.err;
    EXPECT_NE(t.out.find("(ubx-nav-pvt, GPST)"), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("\n# skipped: 8 NMEA sentences\n"), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("\n# note: the file also holds 4 NMEA GGA/GNS sentence(s)"), std::string::npos) << t.out;
    const CommandResult j = run_allan("errors --input '" + path + "' --json");
    ASSERT_EQ(j.status, 0) << j.err;
    const auto json = nlohmann::json::parse(j.out);
    EXPECT_EQ(json.at("epochs"), 4);
    EXPECT_EQ(json.at("skip_counts").at("NMEA sentences"), 8);
    EXPECT_EQ(json.at("notes").size(), 1u);
    // The command's --date dates a GGA-only log.
    std::string gga;
    for (int k = 0; k < 3; ++k)
        gga += nmea_line("GPGGA,12000" + std::to_string(k) + ".00,3606.2180,N,14005.1791,E,1,08,1.0,30.0,M,,M,,");
    const std::string log = scratch_path("gga_only.nmea");
    std::ofstream(log, std::ios::binary) << "# no RMC, no ZDA\n" + gga;
    expect_one_line_failure("errors --input '" + log + "'", "--date");
    const CommandResult d = run_allan("errors --input '" + log + "' --date 2020-02-02");
    ASSERT_EQ(d.status, 0) << d.err;
    EXPECT_NE(d.out.find("# skipped: 1 comment line\n# note: the geoid separation"), std::string::npos) << d.out;
    expect_one_line_failure("errors --input '" + log + "' --date 2020-02-30", "--date");
}

TEST(CliErrors, ContradictedFormatAndReferenceBelowTheSurfaceAreRefused) {
    const std::string llh = madoca("MALIB_OSS_data_obsnav_240822-1100.pp.pos");
    expect_one_line_failure("errors --input " + llh + " --format rtklib-xyz", "format rtklib-xyz was named, but the column titles say latitude");
    expect_one_line_failure("errors --input " + llh + " --ref-ecef 0,0,0", "more than 100 km below the Earth's surface");
    expect_one_line_failure("errors --input " + llh + " --ref 36,140,-200000", "more than 100 km below");
}

TEST(CliDev, BadArgumentsFailWithOneLine) {
    const std::string phase = "'" + data_path("stable32/PHASE.DAT") + "'";
    expect_one_line_failure("", "subcommand");
    expect_one_line_failure("dev", "--input");
    expect_one_line_failure("dev --input " + phase + " --stat xdev", "xdev");
    expect_one_line_failure("dev --input " + phase + " --kind frequency", "frequency");
    expect_one_line_failure("dev --input " + phase + " --taus per-decade:0", "per-decade");
    expect_one_line_failure("dev --input " + phase + " --tau0 -1", "tau0");
    expect_one_line_failure("dev --input " + phase + " --taus 1,999 --strict-taus", "m = 999");
    expect_one_line_failure("dev --input " + phase + " --column 2", "PHASE.DAT:3:");
    expect_one_line_failure("dev --input /nonexistent.txt", "/nonexistent.txt: cannot open");
    expect_one_line_failure("frobnicate", "frobnicate");
    expect_one_line_failure("dev --input " + phase + " --ci 1.5", "--ci");
    expect_one_line_failure("dev --input " + phase + " --alpha -3", "--alpha");
    expect_one_line_failure("model", "--model");
    expect_one_line_failure("fit --input " + phase + " --kind phase --model 'sine(A=1, f=0.1)'", "sine");
    expect_one_line_failure("fit --input " + phase + " --bootstrap -1", "--bootstrap");
    expect_one_line_failure("fit --input " + phase + " --check -1", "--check");
    expect_one_line_failure("fit --input " + phase + " --check 5", "--check 5: predictive check: 5 replicas are too few (at least 20");
    expect_one_line_failure("psd --input " + phase + " --segment 4", "segment");
    expect_one_line_failure("model --model 'white(N=1) + gm(tc 5, sigma=2)'", "column 20");
    expect_one_line_failure("model --model 'white(N=1)' --discrete", "--tau0");
    expect_one_line_failure("simulate --model 'white(N=1)' --tau0 1 --n 0 --seed 1", "count");
    expect_one_line_failure("simulate --model 'white(N=1)' --tau0 -1 --n 5 --seed 1", "tau0");
    expect_one_line_failure("simulate --model 'white(N=1)' --tau0 1 --n 5", "--seed");
    expect_one_line_failure("simulate --model 'white(N=1)' --tau0 1 --n 5 --seed 1 --output /nonexistent/dir/x",
                            "/nonexistent/dir/x");
}

TEST(CliDev, BadFileNamesLineAndColumn) {
    const std::string file = scratch_path("bad.txt");
    std::ofstream(file) << "1.0\n2.0\n3.O\n";
    expect_one_line_failure("dev --input '" + file + "'", file + ":3:1: not a number: '3.O'");
}

// --- allan kalman ---------------------------------------------------------------------------------------

TEST(CliKalman, JsonOfGaussMarkovRandomWalkAndWhite) {
    const double dt = 0.5, tc = 175.4, sigma = 9.1e-3, K = 2e-4, N = 3.9e-3;
    const CommandResult r = run_allan("kalman --model 'gm(tc=175.4, sigma=9.1e-3) + rw(K=2e-4) + white(N=3.9e-3)' --dt 0.5 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("dt").get<double>(), dt);
    ASSERT_EQ(j.at("states").size(), 2u);
    EXPECT_EQ(j.at("states")[0].at("type"), "gm");
    EXPECT_EQ(j.at("states")[0].at("tc").get<double>(), tc);
    EXPECT_EQ(j.at("states")[0].at("sigma").get<double>(), sigma);
    EXPECT_EQ(j.at("states")[1].at("type"), "rw");
    EXPECT_EQ(j.at("states")[1].at("K").get<double>(), K);
    const auto& Phi = j.at("Phi");
    ASSERT_EQ(Phi.size(), 2u);
    EXPECT_REL_NEAR(Phi[0][0].get<double>(), std::exp(-dt / tc), 1e-15);
    EXPECT_EQ(Phi[0][1].get<double>(), 0.0);
    EXPECT_EQ(Phi[1][1].get<double>(), 1.0);
    EXPECT_REL_NEAR(j.at("Qd")[0][0].get<double>(), sigma * sigma * (1 - std::exp(-2 * dt / tc)), 1e-12);
    EXPECT_REL_NEAR(j.at("Qd")[1][1].get<double>(), K * K * dt, 1e-15);
    EXPECT_EQ(j.at("H"), nlohmann::json::parse("[[1.0, 1.0]]"));
    ASSERT_EQ(j.at("R").size(), 1u);
    EXPECT_REL_NEAR(j.at("R")[0][0].get<double>(), N * N / dt, 1e-15);
    EXPECT_REL_NEAR(j.at("P0")[0][0].get<double>(), sigma * sigma, 1e-15);
    EXPECT_EQ(j.at("P0")[1][1].get<double>(), 0.0);
    EXPECT_FALSE(j.contains("band"));
}

TEST(CliKalman, FlickerBankReportsItsBand) {
    const CommandResult r = run_allan("kalman --model 'flicker(B=1e-3)' --dt 1 --band 1,1000 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("band"), nlohmann::json::parse("[1.0, 1000.0]"));
    EXPECT_LE(j.at("band_worst_error").get<double>(), 0.10);
    EXPECT_GE(j.at("states").size(), 2u);
    for (const auto& s : j.at("states")) EXPECT_EQ(s.at("type"), "gm");
}

// Without --band a flicker term gets [10·dt, 1e4·dt], capped at --span, and the bank meets the tolerance there.
TEST(CliKalman, FlickerWithoutBandGetsTheDefaultBand) {
    for (const auto& [args, lo, hi] : {std::tuple<std::string, double, double>{"--dt 1", 10.0, 1e4},
                                       {"--dt 0.5", 5.0, 5e3},
                                       {"--dt 1 --span 2000", 10.0, 2000.0}}) {
        SCOPED_TRACE(args);
        const CommandResult r = run_allan("kalman --model 'white(N=1e-2) + flicker(B=1e-3)' " + args + " --json");
        ASSERT_EQ(r.status, 0) << r.err;
        const auto j = nlohmann::json::parse(r.out);
        EXPECT_DOUBLE_EQ(j.at("band")[0].get<double>(), lo);
        EXPECT_DOUBLE_EQ(j.at("band")[1].get<double>(), hi);
        EXPECT_LE(j.at("band_worst_error").get<double>(), 0.10);
    }
    // A span too short for two decades above 10·dt is refused, naming --band.
    expect_one_line_failure("kalman --model 'flicker(B=1)' --dt 1 --span 500", "two decades");
}

TEST(CliKalman, BadArgumentsFailWithOneLine) {
    expect_one_line_failure("kalman --model 'gm(tc=1, sigma=1)'", "--dt");
    expect_one_line_failure("kalman --dt 1", "--model");
    expect_one_line_failure("kalman --model 'gm(tc=1 sigma=1)' --dt 1", "column");
    expect_one_line_failure("kalman --model 'white(N=1)' --dt 0", "dt");
    expect_one_line_failure("kalman --model 'flicker(B=1)' --dt 1 --band 1,10", "two decades");
    expect_one_line_failure("kalman --model 'flicker(B=1)' --dt 1 --band 1", "--band");
}

}  // namespace
