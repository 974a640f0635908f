// allan --skip/--duration, resolution reports and outputs that never harm an input, run as a user runs
// them. A window is checked against the same command on a file cut by hand; the
// convergence note's suggested skip against the closed form of the simulated convergence; resolution
// against the step the test rounded to; the refusals against the input's bytes, which must not change.

#include "support/command.hpp"
#include "support/random.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace allan::test;

const std::string kSpp =
    example_data_path("madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.spp.pos");  // 3600 epochs at 1 s

std::string shell_quoted(const std::string& path) { return "'" + path + "'"; }

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// One line per row, each row's values with 17 significant digits.
void write_columns(const std::string& path, const std::vector<Eigen::VectorXd>& columns) {
    std::string text;
    char cell[40];
    for (Eigen::Index i = 0; i < columns.front().size(); ++i) {
        for (std::size_t c = 0; c < columns.size(); ++c) {
            std::snprintf(cell, sizeof cell, "%s%.17g", c ? " " : "", columns[c](i));
            text += cell;
        }
        text += "\n";
    }
    write_text(path, text);
}

// An RTKLIB e/n/u-baseline file (no ref pos: errors about the mean) of 1 Hz epochs from 2024/08/22 11:00 GPST.
void write_rtklib_enu(const std::string& path, const Eigen::VectorXd& e, const Eigen::VectorXd& n, const Eigen::VectorXd& u) {
    std::string text =
        "%  GPST                  e-baseline(m)  n-baseline(m)  u-baseline(m)   Q  ns   sde(m)   sdn(m)   sdu(m)  sden(m)  "
        "sdnu(m)  sdue(m) age(s)  ratio\n";
    char row[200];
    for (Eigen::Index i = 0; i < e.size(); ++i) {
        std::snprintf(row, sizeof row, "2328 %.3f %14.9f %14.9f %14.9f   1  12   0.0100   0.0100   0.0100   0.0000   0.0000   0.0000   0.00    0.0\n",
                      385200.0 + static_cast<double>(i), e(i), n(i), u(i));
        text += row;
    }
    write_text(path, text);
}

Eigen::VectorXd rounded(const Eigen::VectorXd& x, double step) {
    return x.unaryExpr([step](double v) { return std::round(v / step) * step; });
}

nlohmann::json json_of(const std::string& args) {
    const CommandResult r = run_allan(args);
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// The test's files, in a folder of this process removed at the end.
class ScratchFolder : public testing::Environment {
public:
    static std::string path(const std::string& name) { return scratch_path("cli_windows") + "/" + name; }
    void SetUp() override { fs::create_directories(scratch_path("cli_windows")); }
    void TearDown() override { fs::remove_all(scratch_path("cli_windows")); }
};
[[maybe_unused]] testing::Environment* const kScratch = testing::AddGlobalTestEnvironment(new ScratchFolder);

// A fresh folder of this process for one test's files.
std::string fresh_folder(const std::string& name) {
    const std::string dir = scratch_path(name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::string> entries(const std::string& dir) {  // hidden ones too: a temporary file is one
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// ---------------------------------------------------------------------------------------------------------
// 1. Time windows

TEST(CliWindows, ATextSeriesWindowIsTheSeriesCutByHand) {
    // tau0 0.5 s: --skip 150 s starts at sample 300, --duration 500 s keeps 1000 samples.
    const Eigen::VectorXd y = gaussian_white(2000, 7);
    const std::string whole = ScratchFolder::path("window_whole.txt"), cut = ScratchFolder::path("window_cut.txt");
    write_columns(whole, {y});
    write_columns(cut, {Eigen::VectorXd(y.segment(300, 1000))});
    const std::string window = " --tau0 0.5 --skip 150 --duration 500";
    const nlohmann::json a = json_of("dev --input " + shell_quoted(whole) + window + " --json");
    const nlohmann::json b = json_of("dev --input " + shell_quoted(cut) + " --tau0 0.5 --json");
    EXPECT_EQ(a.at("series"), b.at("series"));
    EXPECT_EQ(a.at("series")[0].at("samples"), 1000);
    EXPECT_EQ(a.at("window"), nlohmann::json({{"skip", 150.0}, {"duration", 500.0}, {"start", 150.0}, {"first_sample", 300}, {"samples", 1000}}));
    EXPECT_FALSE(b.contains("window"));
    EXPECT_EQ(json_of("psd --input " + shell_quoted(whole) + window + " --json").at("series"),
              json_of("psd --input " + shell_quoted(cut) + " --tau0 0.5 --json").at("series"));
    nlohmann::json fitted = json_of("fit --input " + shell_quoted(whole) + window + " --json").at("series");
    EXPECT_EQ(fitted[0].at("window"), a.at("window"));
    fitted[0].erase("window");
    EXPECT_EQ(fitted, json_of("fit --input " + shell_quoted(cut) + " --tau0 0.5 --json").at("series"));
    // To the end when no duration is given; the table says what was kept.
    const CommandResult table = run_allan("dev --input " + shell_quoted(whole) + " --tau0 0.5 --skip 150");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("# window: --skip 150 s: 1700 of 2000 samples, from 150 s after the first\n"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("# series 1: 1700 samples"), std::string::npos) << table.out;
}

TEST(CliWindows, ASolutionWindowIsTheFileCutByHandBeforeTheMean) {
    // The epochs 600 s to 2400 s of the SPP file, with its header: the same grid, mean reference and errors.
    std::ifstream in(kSpp);
    std::string header, data, line;
    std::vector<std::string> rows;
    while (std::getline(in, line)) {
        if (line.rfind("%", 0) == 0)
            header += line + "\n";
        else
            rows.push_back(line);
    }
    ASSERT_EQ(rows.size(), 3600u);
    for (std::size_t i = 600; i < 2400; ++i) data += rows[i] + "\n";
    const std::string cut = ScratchFolder::path("window_cut.pos");
    write_text(cut, header + data);
    const std::string window = " --skip 600 --duration 1800";
    const nlohmann::json a = json_of("errors --input " + shell_quoted(kSpp) + window + " --json");
    const nlohmann::json b = json_of("errors --input " + shell_quoted(cut) + " --json");
    for (const char* key : {"reference", "t0", "epochs", "gaps", "statistics", "e", "n", "u"}) EXPECT_EQ(a.at(key), b.at(key)) << key;
    EXPECT_EQ(a.at("epochs"), 1800);
    EXPECT_EQ(a.at("window"), nlohmann::json({{"skip", 600.0}, {"duration", 1800.0}, {"start", 600.0}, {"first_epoch", b.at("t0")},
                                              {"samples", 1800}, {"epochs", 1800}}));
    EXPECT_EQ(json_of("dev --input " + shell_quoted(kSpp) + window + " --json").at("series"),
              json_of("dev --input " + shell_quoted(cut) + " --json").at("series"));
    const CommandResult table = run_allan("errors --input " + shell_quoted(kSpp) + window);
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("\n# window: --skip 600 s --duration 1800 s: 1800 of 3600 epochs, from 600 s after the first\n"),
              std::string::npos);
    // analyze reads the same window.
    const nlohmann::json z = json_of("analyze --input " + shell_quoted(kSpp) + window + " --bootstrap 0 --taus octave --json");
    EXPECT_EQ(z.at("epochs"), 1800);
    EXPECT_EQ(z.at("window"), a.at("window"));
    EXPECT_EQ(z.at("summary").at("U").at("std"), b.at("statistics").at("u").at("std"));
}

TEST(CliWindows, BadWindowsAreRefusedInOneLine) {
    const std::string series = ScratchFolder::path("window_bad.txt");
    write_columns(series, {gaussian_white(2000, 3)});
    const std::string dev = "dev --input " + shell_quoted(series);
    expect_one_line_failure(dev + " --skip -1", "--skip -1: must be a finite number of seconds >= 0");
    expect_one_line_failure(dev + " --skip inf", "--skip");
    expect_one_line_failure(dev + " --skip nan", "--skip");
    expect_one_line_failure(dev + " --duration 0", "--duration 0: must be");
    expect_one_line_failure(dev + " --duration -3", "--duration -3: must be");
    expect_one_line_failure(dev + " --duration inf", "--duration");
    expect_one_line_failure(dev + " --skip 1999", "--skip 1999 s leaves 1 of 2000 samples");
    expect_one_line_failure(dev + " --skip 100 --duration 1", "--skip 100 s --duration 1 s leaves 1 of 2000 samples");
    expect_one_line_failure("fit --input " + shell_quoted(series) + " --skip 5000", "leaves 0 of 2000 samples");
    expect_one_line_failure("psd --input " + shell_quoted(series) + " --skip nan", "--skip");
    expect_one_line_failure("errors --input " + shell_quoted(kSpp) + " --skip 3599", "--skip 3599 s leaves 1 of 3600 epochs (the file spans 3599 s)");
    expect_one_line_failure("analyze --input " + shell_quoted(kSpp) + " --duration -1", "--duration -1: must be");
}

// ---------------------------------------------------------------------------------------------------------
// 2. The convergence note

// E, N: white of 1 cm. U: white of 1 cm plus a converging error of 1 m·e^(−t/100 s).
struct Converging {
    Eigen::VectorXd e, n, u;
};

Converging converging() {
    Converging c{gaussian_white(3600, 21, 0.01), gaussian_white(3600, 22, 0.01), gaussian_white(3600, 23, 0.01)};
    const Eigen::VectorXd w = gaussian_white(3600, 24);
    for (Eigen::Index i = 0; i < 3600; ++i) c.u(i) += std::exp(-static_cast<double>(i) / 100) * w(i);
    return c;
}

// The ratio and skip of "the first 10 % of U has an sd R× the rest (convergence?): consider --skip S".
std::pair<double, double> ratio_and_skip(const std::string& note) {
    const std::string head = "the first 10 % of U has an sd ";
    const std::size_t at = note.find(head), skip = note.find("(convergence?): consider --skip ");
    if (at == std::string::npos || skip == std::string::npos) return {std::nan(""), std::nan("")};
    return {std::stod(note.substr(at + head.size())), std::stod(note.substr(skip + 32))};
}

TEST(CliConvergence, ANoteSuggestsTheSkipAfterWhichTheSpreadSettles) {
    const Converging c = converging();
    const std::string file = ScratchFolder::path("converging.pos");
    write_rtklib_enu(file, c.e, c.n, c.u);
    const CommandResult r = run_allan("errors --input " + shell_quoted(file));
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one note, for U only: " << r.err;
    EXPECT_EQ(r.err.rfind("allan errors: note: the first 10 % of U has an sd ", 0), 0u) << r.err;
    const auto [ratio, skip] = ratio_and_skip(r.err);
    // Closed form: the first 360 s hold variance 1e-4 + (50/360)·(1 − e^−7.2) m², the rest 1e-4 m²: 37×, to
    // the scatter of a variance that some 50 samples dominate (±20 %).
    const double expected = std::sqrt((1e-4 + 50.0 / 360 * (1 - std::exp(-7.2))) / 1e-4);
    EXPECT_NEAR(ratio, expected, 0.3 * expected) << r.err;
    // Blocks of 36 s exceed 3 sd (rms² > 9e-4 m²) while e^(−2t/100) > 8e-4, up to t = 50 ln 1250 = 357 s: the
    // block that holds it ends at 360 s (396 s by chance), a skip rounded up to two digits.
    EXPECT_TRUE(skip == 360 || skip == 400) << r.err;
    // After the suggested skip nothing is left to say; the JSON carries the note instead of stderr.
    const CommandResult after = run_allan("errors --input " + shell_quoted(file) + " --skip " + std::to_string(skip));
    ASSERT_EQ(after.status, 0) << after.err;
    EXPECT_EQ(after.err, "");
    const CommandResult json = run_allan("errors --input " + shell_quoted(file) + " --json");
    ASSERT_EQ(json.status, 0) << json.err;
    EXPECT_EQ(json.err, "");
    const nlohmann::json notes = nlohmann::json::parse(json.out).at("notes");
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_EQ("allan errors: note: " + notes[0].get<std::string>() + "\n", r.err);
    // Every command that reads the solution says it.
    const CommandResult dev = run_allan("dev --input " + shell_quoted(file));
    EXPECT_EQ(dev.err, "allan dev: note: " + notes[0].get<std::string>() + "\n");
    const nlohmann::json dev_json = json_of("dev --input " + shell_quoted(file) + " --json");
    EXPECT_EQ(dev_json.at("notes"), notes);
}

TEST(CliConvergence, ASkipAlreadyGivenCountsInTheSuggestion) {
    // The same convergence 200 s into the file: the note's skip counts from the file's first epoch.
    Converging c = converging();
    Eigen::VectorXd e(3800), n(3800), u(3800);
    const Eigen::VectorXd lead = gaussian_white(200, 31, 0.01);
    e << lead, c.e;
    n << lead, c.n;
    u << lead, c.u;
    const std::string file = ScratchFolder::path("converging_late.pos");
    write_rtklib_enu(file, e, n, u);
    const CommandResult r = run_allan("errors --input " + shell_quoted(file) + " --skip 200");
    ASSERT_EQ(r.status, 0) << r.err;
    const double skip = ratio_and_skip(r.err).second;
    EXPECT_TRUE(skip == 560 || skip == 600) << r.err;
}

TEST(CliConvergence, NoNoteForStationaryNoise) {
    const std::string file = ScratchFolder::path("stationary.pos");
    write_rtklib_enu(file, gaussian_white(3600, 41, 0.01), gaussian_white(3600, 42, 0.01), gaussian_white(3600, 43, 0.02));
    const CommandResult r = run_allan("errors --input " + shell_quoted(file));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(nlohmann::json::parse(run_allan("errors --input " + shell_quoted(file) + " --json").out).at("notes"), nlohmann::json::array());
}

// ---------------------------------------------------------------------------------------------------------
// 3. Resolution

TEST(CliResolution, ATextColumnRoundedToItsStep) {
    const std::string file = ScratchFolder::path("resolution.txt");
    write_columns(file, {rounded(gaussian_white(4000, 51, 0.1), 0.1), gaussian_white(4000, 52, 0.1)});
    const nlohmann::json j = json_of("dev --input " + shell_quoted(file) + " --columns 1,2 --json");
    ASSERT_EQ(j.at("series").size(), 2u);
    EXPECT_NEAR(j.at("series")[0].at("resolution").get<double>(), 0.1, 1e-9);
    EXPECT_TRUE(j.at("series")[1].at("resolution").is_null());
    const CommandResult table = run_allan("dev --input " + shell_quoted(file) + " --columns 1,2");
    ASSERT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("\n# resolution: column 1 is quantised in steps of 0.1\n"), std::string::npos) << table.out;
    EXPECT_EQ(table.out.find("column 2 is quantised"), std::string::npos);
    const nlohmann::json fit = json_of("fit --input " + shell_quoted(file) + " --columns 1,2 --json");
    EXPECT_NEAR(fit.at("series")[0].at("resolution").get<double>(), 0.1, 1e-9);
    EXPECT_TRUE(fit.at("series")[1].at("resolution").is_null());
}

TEST(CliResolution, AnRtkHeightInStepsOfADecimetre) {
    // Heights in steps of 0.1 m, most epochs at one value; the horizontal continuous.
    Eigen::VectorXd u = rounded(gaussian_white(1200, 61, 0.04), 0.1);
    const std::string file = ScratchFolder::path("rtk_height.pos");
    write_rtklib_enu(file, gaussian_white(1200, 62, 0.005), gaussian_white(1200, 63, 0.005), u);
    const nlohmann::json j = json_of("errors --input " + shell_quoted(file) + " --json");
    EXPECT_NEAR(j.at("statistics").at("u").at("resolution").get<double>(), 0.1, 1e-6);
    EXPECT_TRUE(j.at("statistics").at("e").at("resolution").is_null());
    EXPECT_TRUE(j.at("statistics").at("n").at("resolution").is_null());
    const CommandResult table = run_allan("errors --input " + shell_quoted(file));
    EXPECT_NE(table.out.find("\n# resolution: u is quantised in steps of 0.1 m\n"), std::string::npos) << table.out;
    EXPECT_EQ(table.out.find("# resolution: e"), std::string::npos);
    const nlohmann::json a = json_of("analyze --input " + shell_quoted(file) + " --bootstrap 0 --taus octave --json");
    ASSERT_EQ(a.at("series").size(), 3u);
    EXPECT_NEAR(a.at("series")[2].at("resolution").get<double>(), 0.1, 1e-6);
    EXPECT_TRUE(a.at("series")[0].at("resolution").is_null());
    const CommandResult analyze = run_allan("analyze --input " + shell_quoted(file) + " --bootstrap 0 --taus octave");
    EXPECT_NE(analyze.out.find("  resolution: U is quantised in steps of 0.1 m\n"), std::string::npos) << analyze.out;
    const nlohmann::json d = json_of("dev --input " + shell_quoted(file) + " --json");
    EXPECT_NEAR(d.at("series")[2].at("resolution").get<double>(), 0.1, 1e-6);
}

// ---------------------------------------------------------------------------------------------------------
// 4. Never harm an input

class NeverHarm : public testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_folder("never_harm");
        input_ = dir_ + "/in.pos";
        fs::copy_file(kSpp, input_);
        fs::create_symlink(input_, dir_ + "/link.pos");
        fs::create_hard_link(input_, dir_ + "/hard.pos");
        bytes_ = slurp(input_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // The command is refused in one line naming `fragment`, and the input has its bytes still.
    void expect_refused(const std::string& args, const std::string& fragment) {
        expect_one_line_failure(args, fragment);
        EXPECT_EQ(slurp(input_), bytes_) << args;
    }

    std::string dir_, input_, bytes_;
};

TEST_F(NeverHarm, AnOutputThatIsTheInputIsRefused) {
    const std::string in = shell_quoted(input_);
    expect_refused("errors --input " + in + " --output " + in, "--output '" + input_ + "' is the same file as --input '" + input_ + "'");
    expect_refused("errors --input " + in + " --output " + shell_quoted(dir_ + "/link.pos"), "is the same file as --input");
    expect_refused("errors --input " + in + " --output " + shell_quoted(dir_ + "/hard.pos"), "is the same file as --input");
    expect_refused("errors --input " + shell_quoted(dir_ + "/link.pos") + " --output " + in, "is the same file as --input");
    expect_refused("errors --input " + in + " --ref-file " + shell_quoted(dir_ + "/hard.pos") + " --output " + in, "is the same file as");
    expect_refused("analyze --input " + in + " --plot " + in, "--plot '" + input_ + "' is the same file as --input");
    expect_refused("analyze --input " + in + " --psd-plot " + shell_quoted(dir_ + "/link.pos"), "--psd-plot '" + dir_ + "/link.pos' is the same file as --input");
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"hard.pos", "in.pos", "link.pos"}));
}

TEST_F(NeverHarm, OnePlotForBothIsRefused) {
    const std::string x = dir_ + "/x.svg";
    expect_refused("analyze --input " + shell_quoted(input_) + " --plot " + shell_quoted(x) + " --psd-plot " + shell_quoted(x),
                   "--plot '" + x + "' and --psd-plot '" + x + "' are the same file");
    expect_refused("analyze --input " + shell_quoted(input_) + " --plot " + shell_quoted(x) + " --psd-plot " + shell_quoted(dir_ + "/./x.svg"),
                   "are the same file");
    EXPECT_FALSE(fs::exists(x));
}

TEST_F(NeverHarm, AFailingRunLeavesTheOldOutput) {
    const std::string out = dir_ + "/out.txt", plot = dir_ + "/old.svg";
    write_text(out, "old output\n");
    write_text(plot, "old plot\n");
    expect_refused("errors --input " + shell_quoted(input_) + " --ref 95,0,0 --output " + shell_quoted(out), "latitude");
    expect_refused("analyze --input " + shell_quoted(input_) + " --ref 95,0,0 --plot " + shell_quoted(plot), "latitude");
    expect_one_line_failure("simulate --model 'white(N=' --tau0 1 --n 10 --seed 1 --output " + shell_quoted(out), "white");
    EXPECT_EQ(slurp(out), "old output\n");
    EXPECT_EQ(slurp(plot), "old plot\n");
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"hard.pos", "in.pos", "link.pos", "old.svg", "out.txt"}));
}

TEST_F(NeverHarm, ASucceedingRunReplacesTheOutputAndLeavesNoTemporaryFile) {
    const std::string out = dir_ + "/out.txt", series = dir_ + "/series.txt";
    write_text(out, "old output\n");
    const CommandResult r = run_allan("errors --input " + shell_quoted(input_) + " --output " + shell_quoted(out));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(slurp(out), run_allan("errors --input " + shell_quoted(input_)).out);
    write_text(series, "old series\n");
    ASSERT_EQ(run_allan("simulate --model 'white(N=1)' --tau0 1 --n 100 --seed 4 --output " + shell_quoted(series)).status, 0);
    EXPECT_EQ(slurp(series), run_allan("simulate --model 'white(N=1)' --tau0 1 --n 100 --seed 4").out);
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"hard.pos", "in.pos", "link.pos", "out.txt", "series.txt"}));
    EXPECT_EQ(slurp(input_), bytes_);
}

}  // namespace
