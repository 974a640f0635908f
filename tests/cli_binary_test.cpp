// allan dev on binary input (.f64, .f32, .npy, --format) and allan simulate --format, run as a user runs
// them: a binary file gives exactly the curve of the text file of the same values (written with %.17g, so
// both hold the same doubles); the test writes every binary file byte by byte itself, and reads simulate's
// .npy with its own parser against allan::simulate of the same seed.

#include "support/command.hpp"
#include "support/scratch.hpp"

#include <allan/model_spec.hpp>
#include <allan/simulate.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace allan::test;

std::string quoted(const std::string& path) { return "'" + path + "'"; }

void write_file(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void put_f64(std::string& out, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int k = 0; k < 8; ++k) out += static_cast<char>((bits >> (8 * k)) & 0xff);
}

void put_f32(std::string& out, float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    for (int k = 0; k < 4; ++k) out += static_cast<char>((bits >> (8 * k)) & 0xff);
}

// NumPy's format 1.0: magic, version, a 2-byte header length, the dict padded to 64 bytes, the data.
std::string npy(const std::string& dict, const std::string& data) {
    std::string header = dict;
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    return std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(header.size() & 0xff) + static_cast<char>(header.size() >> 8) + header + data;
}

// A random walk with a few NaN gaps: values of every magnitude, so %.17g and the binary bits must agree.
std::vector<double> series(std::size_t n, bool gaps) {
    std::vector<double> y;
    double x = 0;
    std::uint64_t state = 12345;
    for (std::size_t i = 0; i < n; ++i) {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        x += static_cast<double>(state >> 11) * 0x1p-53 - 0.5;
        y.push_back(gaps && i % 97 == 13 ? std::numeric_limits<double>::quiet_NaN() : x * 1e-3 + 1e-9 * static_cast<double>(i));
    }
    return y;
}

std::string text_of(const std::vector<double>& y) {
    std::string text;
    char line[40];
    for (double v : y) {
        std::snprintf(line, sizeof line, "%.17g\n", v);
        text += line;
    }
    return text;
}

nlohmann::json dev_json(const std::string& args) {
    const CommandResult r = run_allan("dev " + args + " --json");
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

TEST(CliBinary, NpyAndF64GiveExactlyTheCurveOfTheTextFile) {
    const std::vector<double> y = series(5000, true);
    const std::string txt = scratch_path("y.txt"), f64 = scratch_path("y.f64"), npy_path = scratch_path("y.npy"),
                      other = scratch_path("y.bin");
    write_file(txt, text_of(y));
    std::string raw;
    for (double v : y) put_f64(raw, v);
    write_file(f64, raw);
    write_file(other, raw);
    write_file(npy_path, npy("{'descr': '<f8', 'fortran_order': False, 'shape': (5000,), }", raw));
    const nlohmann::json text = dev_json("--input " + quoted(txt));
    ASSERT_FALSE(text.is_null());
    EXPECT_EQ(text["series"][0]["samples"], 5000);
    EXPECT_EQ(dev_json("--input " + quoted(f64)), text);
    EXPECT_EQ(dev_json("--input " + quoted(npy_path)), text);
    EXPECT_EQ(dev_json("--input " + quoted(other) + " --format f64"), text);
    // The table too, but for the input's name in its first line.
    const std::string table = run_allan("dev --input " + quoted(txt) + " --stat mdev").out;
    const std::string from_npy = run_allan("dev --input " + quoted(npy_path) + " --stat mdev").out;
    EXPECT_EQ(table.substr(table.find('\n')), from_npy.substr(from_npy.find('\n')));
}

TEST(CliBinary, TwoDimensionalNpyColumnsAndFloat32) {
    const std::vector<double> a = series(3000, false), b = series(3000, true);
    std::string text, c_order, f32;
    char line[80];
    for (std::size_t i = 0; i < a.size(); ++i) {
        std::snprintf(line, sizeof line, "%.17g %.17g\n", a[i], b[i]);
        text += line;
        put_f64(c_order, a[i]);
        put_f64(c_order, b[i]);
        put_f32(f32, static_cast<float>(b[i]));
    }
    const std::string txt = scratch_path("ab.txt"), npy_path = scratch_path("ab.npy"), f32_path = scratch_path("b.f32"),
                      f32_txt = scratch_path("b32.txt");
    write_file(txt, text);
    write_file(npy_path, npy("{'descr': '<f8', 'fortran_order': False, 'shape': (3000, 2), }", c_order));
    write_file(f32_path, f32);
    EXPECT_EQ(dev_json("--input " + quoted(npy_path) + " --columns 2,1"), dev_json("--input " + quoted(txt) + " --columns 2,1"));
    std::vector<double> b32;
    for (double v : b) b32.push_back(static_cast<double>(static_cast<float>(v)));
    write_file(f32_txt, text_of(b32));
    EXPECT_EQ(dev_json("--input " + quoted(f32_path)), dev_json("--input " + quoted(f32_txt)));
}

// fit and psd read a series as dev does (one add_series_options): the same JSON from a .f64 file, from raw
// bytes with --format f64, and from the text of the same values; --column as dev takes it.
TEST(CliBinary, FitAndPsdReadBinaryInputAsTheTextOfTheSameValues) {
    const std::vector<double> a = series(4096, false), b = series(4096, false);
    std::string text, raw_b;
    char line[80];
    for (std::size_t i = 0; i < a.size(); ++i) {
        std::snprintf(line, sizeof line, "%.17g %.17g\n", a[i], b[i] * 0.5 + a[i]);
        text += line;
        put_f64(raw_b, b[i] * 0.5 + a[i]);
    }
    const std::string txt = scratch_path("fp.txt"), f64 = scratch_path("fp_b.f64"), raw = scratch_path("fp_b.raw");
    write_file(txt, text);
    write_file(f64, raw_b);
    write_file(raw, raw_b);
    for (const std::string command : {"fit --model 'white(N=1) + rw(K=1e-3)'", "psd"}) {
        const auto json = [&](const std::string& args) {
            const CommandResult r = run_allan(command + " " + args + " --json");
            EXPECT_EQ(r.status, 0) << command << " " << args << ": " << r.err;
            return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
        };
        const nlohmann::json from_text = json("--input " + quoted(txt) + " --column 2");
        ASSERT_FALSE(from_text.is_null()) << command;
        // The series is named by its column: "2" from the text, "1" from the one-column binary file.
        nlohmann::json expected = from_text;
        expected["series"][0]["name"] = "1";
        EXPECT_EQ(json("--input " + quoted(f64)), expected) << command;
        EXPECT_EQ(json("--input " + quoted(raw) + " --format f64"), expected) << command;
        EXPECT_EQ(json("--input " + quoted(txt) + " --columns 2"), from_text) << command;
    }
    expect_one_line_failure("psd --input " + quoted(raw) + " --format f16", "--format");
    expect_one_line_failure("psd --input " + quoted(txt) + " --input " + quoted(txt), "--input");
}

TEST(CliBinary, SimulateWritesNpyAndRawFilesOfTheSimulatedValues) {
    const std::string spec = "'white(N=0.5) + rw(K=0.01)'";
    const Eigen::VectorXd y = allan::simulate(allan::parse_model("white(N=0.5) + rw(K=0.01)"), 0.5, 100000, 3);
    const std::string npy_path = scratch_path("sim.npy"), f64 = scratch_path("sim.f64"), f32 = scratch_path("sim.out");
    ASSERT_EQ(run_allan("simulate --model " + spec + " --tau0 0.5 --n 100000 --seed 3 --output " + quoted(npy_path)).status, 0);
    ASSERT_EQ(run_allan("simulate --model " + spec + " --tau0 0.5 --n 100000 --seed 3 --format f64 --output " + quoted(f64)).status, 0);
    ASSERT_EQ(run_allan("simulate --model " + spec + " --tau0 0.5 --n 100000 --seed 3 --format f32 --output " + quoted(f32)).status, 0);
    std::string raw, raw32;
    for (Eigen::Index i = 0; i < y.size(); ++i) {
        put_f64(raw, y(i));
        put_f32(raw32, static_cast<float>(y(i)));
    }
    EXPECT_EQ(read_file(npy_path) == npy("{'descr': '<f8', 'fortran_order': False, 'shape': (100000,), }", raw), true);
    EXPECT_EQ(read_file(f64) == raw, true);
    EXPECT_EQ(read_file(f32) == raw32, true);
    // Text stays %.17g, one value per line, to standard output and to a file alike.
    const CommandResult text = run_allan("simulate --model " + spec + " --tau0 0.5 --n 100000 --seed 3");
    std::vector<double> values(y.data(), y.data() + y.size());
    EXPECT_EQ(text.out == text_of(values), true);
    // And the .npy round-trips through allan dev to the curve of that text.
    const std::string txt = scratch_path("sim.txt");
    write_file(txt, text.out);
    EXPECT_EQ(dev_json("--input " + quoted(npy_path) + " --tau0 0.5"), dev_json("--input " + quoted(txt) + " --tau0 0.5"));
}

TEST(CliBinary, BadBinaryInputFailsInOneLineNamingFileAndByte) {
    const std::string odd = scratch_path("odd.f64"), bad = scratch_path("bad.npy"), inf = scratch_path("inf.f64");
    write_file(odd, std::string(20, '\0'));
    write_file(bad, npy("{'descr': '<i4', 'fortran_order': False, 'shape': (2,), }", std::string(8, '\0')));
    std::string raw;
    for (double v : {1.0, 2.0, std::numeric_limits<double>::infinity()}) put_f64(raw, v);
    write_file(inf, raw);
    expect_one_line_failure("dev --input " + quoted(odd), odd + ": 20 bytes is not a multiple of 8");
    expect_one_line_failure("dev --input " + quoted(bad), bad + ": header: dtype '<i4' is not float32/float64");
    expect_one_line_failure("dev --input " + quoted(inf), inf + ": byte 16 (sample 3): infinite value");
    expect_one_line_failure("dev --input " + quoted(odd) + " --format f32 --column 2", "holds 1 column");
    expect_one_line_failure("dev --input " + quoted(odd) + " --format csv", "--format");
    expect_one_line_failure("simulate --model 'white(N=1)' --tau0 1 --n 5 --seed 1 --format f16", "--format");
}

}  // namespace
