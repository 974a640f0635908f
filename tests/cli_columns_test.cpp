// The command's named columns and --skip-rows, run as a user runs them: `--columns gx,gy` gives the curves
// of `--columns 2,3` labelled by name, `--skip-rows` reads a logger's preamble file as the bare table, and
// every refusal is one line on stderr naming the file (and the line).

#include "support/command.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

using namespace allan::test;

// A gyro-like table (time and three columns, 17 significant digits) after `head`.
std::string write_table(const std::string& name, const std::string& head, int rows = 3000) {
    const std::string path = scratch_path(name);
    std::ofstream f(path, std::ios::binary);
    f << head;
    char line[160];
    for (int r = 0; r < rows; ++r) {
        const double t = 0.01 * r;
        std::snprintf(line, sizeof line, "%.2f,%.17g,%.17g,%.17g\n", t, std::sin(1.7 * r) + 0.001 * r, std::cos(2.3 * r),
                      std::sin(0.31 * r * r));
        f << line;
    }
    return path;
}

nlohmann::json json_of(const std::string& args) {
    const CommandResult r = run_allan(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

std::string q(const std::string& path) { return "'" + path + "'"; }

// The JSON of two runs equal except for the series' names, which are `names_a` and `names_b`.
void expect_same_but_names(nlohmann::json a, nlohmann::json b, const std::vector<std::string>& names_a,
                           const std::vector<std::string>& names_b) {
    ASSERT_EQ(a["series"].size(), names_a.size());
    ASSERT_EQ(b["series"].size(), names_b.size());
    for (std::size_t k = 0; k < names_a.size(); ++k) {
        EXPECT_EQ(a["series"][k]["name"], names_a[k]);
        EXPECT_EQ(b["series"][k]["name"], names_b[k]);
        a["series"][k].erase("name");
        b["series"][k].erase("name");
    }
    EXPECT_EQ(a, b);
}

TEST(CliColumns, NamesGiveTheCurvesOfTheNumbersLabelledByName) {
    const std::string file = write_table("named.csv", "time,gx,gy,gz\n");
    expect_same_but_names(json_of("dev --json --input " + q(file) + " --columns gx,gy"), json_of("dev --json --input " + q(file) + " --columns 2,3"),
                          {"gx", "gy"}, {"2", "3"});
    // --column takes a name as well; fit and psd take --columns names.
    expect_same_but_names(json_of("dev --json --input " + q(file) + " --column gz --stat mdev"),
                          json_of("dev --json --input " + q(file) + " --column 4 --stat mdev"), {"gz"}, {"4"});
    expect_same_but_names(json_of("psd --json --input " + q(file) + " --columns gy"), json_of("psd --json --input " + q(file) + " --columns 3"),
                          {"gy"}, {"3"});
    // The table labels the series by name.
    const CommandResult table = run_allan("dev --input " + q(file) + " --columns gy --taus 1");
    EXPECT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("# series gy: 3000 samples"), std::string::npos) << table.out;
}

TEST(CliColumns, EurocCommentHeaderByName) {
    const std::string file = write_table("euroc.csv", "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1]\n");
    expect_same_but_names(json_of("dev --json --input " + q(file) + " --columns w_RS_S_x,w_RS_S_z"),
                          json_of("dev --json --input " + q(file) + " --columns 2,4"), {"w_RS_S_x", "w_RS_S_z"}, {"2", "4"});
}

TEST(CliColumns, SkipRowsReadsAPreambleFileAsTheBareTable) {
    // The MPU-6050 logger's preamble (shared/data/imu) before the header.
    const std::string preamble = "Fs,100\nLogging Type,1\nInitialization time,-1\nWaiting time,-1\n";
    const std::string logged = write_table("logged.csv", preamble + "time,gx,gy,gz\n");
    const std::string bare = write_table("bare.csv", "");
    expect_same_but_names(json_of("dev --json --input " + q(logged) + " --skip-rows 4 --columns gx,gz"),
                          json_of("dev --json --input " + q(bare) + " --columns 2,4"), {"gx", "gz"}, {"2", "4"});
    EXPECT_EQ(json_of("fit --json --input " + q(logged) + " --skip-rows 4 --columns gy --model 'white(N=1)'")["series"][0]["name"], "gy");
    // Without --skip-rows, "Fs,100" is the first data row: no header precedes it.
    expect_one_line_failure("dev --input " + q(logged) + " --columns gx", logged + ":1: column 'gx' asked for by name, but no header line");
}

TEST(CliColumns, BadNamesAndOptionsAreOneLineFailures) {
    const std::string file = write_table("bad_names.csv", "# gyro log\ntime,gx,gy,gz\n");
    expect_one_line_failure("dev --input " + q(file) + " --columns gx,gq", file + ":2: no column 'gq' in the header; its fields: 'time', 'gx', 'gy', 'gz'");
    expect_one_line_failure("dev --input " + q(file) + " --columns 2,gy", "give column numbers or header names, not both");
    expect_one_line_failure("dev --input " + q(file) + " --columns 0", "columns count from 1");
    expect_one_line_failure("dev --input " + q(file) + " --skip-rows -1", "--skip-rows");
    expect_one_line_failure("dev --input " + q(file) + " --skip-rows 1.5", "--skip-rows");
    expect_one_line_failure("dev --stream --input " + q(file) + " --column gx", "--stream reads a column by its number");
    expect_one_line_failure("dev --stream --input " + q(file) + " --skip-rows 2 --column 2", "no --skip-rows");
    // A text line after the data is still refused at its line and column.
    const std::string late = write_table("late_text.csv", "time,gx,gy,gz\n", 10);
    std::ofstream(late, std::ios::app) << "0.10,1.5,oops,2\n";
    expect_one_line_failure("dev --input " + q(late) + " --columns gy", late + ":12:10: not a number: 'oops'");
}

TEST(CliColumns, SkipRowsAndNamesAreRefusedForBinaryAndSolutionFiles) {
    const std::string raw = scratch_path("values.f64");
    {
        std::ofstream f(raw, std::ios::binary);
        for (int k = 0; k < 100; ++k) {
            const double v = std::sin(k);
            f.write(reinterpret_cast<const char*>(&v), sizeof v);
        }
    }
    expect_one_line_failure("dev --input " + q(raw) + " --skip-rows 1", "--skip-rows is for a text series, not a .f64 file");
    expect_one_line_failure("dev --input " + q(raw) + " --column gx", "has no column names");
    const std::string pos = data_path("gnss/rtklib_demo1_out.pos");
    expect_one_line_failure("dev --input " + q(pos) + " --skip-rows 3", "is a solution file: --skip-rows is for a text series");
}

}  // namespace
