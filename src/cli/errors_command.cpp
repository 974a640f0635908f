// `allan errors`: a solution file's East/North/Up errors about a reference, on a uniform time grid.

#include "commands.hpp"
#include "output_file.hpp"
#include "solution_options.hpp"

#include <allan/error.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/resolution.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace allan::cli {
namespace {

struct ErrorsOptions {
    SolutionOptions solution;
    std::string output;
    bool json = false;
};

nlohmann::json with_nulls(const Eigen::VectorXd& v) {
    nlohmann::json a = nlohmann::json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(std::isnan(v(i)) ? nlohmann::json(nullptr) : nlohmann::json(v(i)));
    return a;
}

nlohmann::json axis_json(const io::AxisStatistics& a) {
    return {{"mean", a.mean}, {"std", a.std}, {"rms", a.rms}, {"max_abs", a.max_abs}, {"count", a.count}};
}

using AxisResolutions = std::array<Resolution, 3>;  // e, n, u

void write_text(std::ostream& out, const ErrorsOptions& o, const SolutionErrors& read, const AxisResolutions& resolution) {
    const io::SolutionFile& f = read.file;
    const io::ErrorSeries& s = read.errors;
    const io::ErrorStatistics& st = read.statistics;
    char line[200];
    out << "# allan errors: " << o.solution.input << " (" << f.format << ", " << io::to_string(f.time_system) << ")\n";
    std::snprintf(line, sizeof line, "# reference: lat %.9f deg, lon %.9f deg, h %.4f m; ECEF %.4f %.4f %.4f m\n",
                  s.reference.lat, s.reference.lon, s.reference.h, s.reference_ecef.x, s.reference_ecef.y, s.reference_ecef.z);
    if (!std::isnan(s.reference.lat)) out << line;  // e/n/u files without a base position have none to print
    std::snprintf(line, sizeof line, "# tau0 %.6g s, t0 %.3f s since 1980-01-06, %lld epochs, %lld gaps, %lld filtered, %lld skipped\n",
                  s.grid.tau0, s.grid.t0, static_cast<long long>(s.epochs), static_cast<long long>(s.gaps),
                  static_cast<long long>(s.filtered), static_cast<long long>(f.skipped));
    out << line << solution_file_notes(f);
    if (read.window) out << "# " << window_text(*read.window) << "\n";
    const io::AxisStatistics* axes[] = {&st.e, &st.n, &st.u};
    const char* names[] = {"e", "n", "u"};
    for (int k = 0; k < 3; ++k) {
        std::snprintf(line, sizeof line, "# %s: mean %.4f m, std %.4f m, rms %.4f m, max |error| %.4f m\n", names[k],
                      axes[k]->mean, axes[k]->std, axes[k]->rms, axes[k]->max_abs);
        out << line;
    }
    for (std::size_t k = 0; k < 3; ++k)
        if (resolution[k].detected()) out << "# " << resolution_text(names[k], resolution[k], "m") << "\n";
    std::snprintf(line, sizeof line, "# horizontal: CEP50 %.4f m (median), 2DRMS %.4f m\n#        t [s]          e [m]          n [m]          u [m]\n",
                  st.cep50, st.drms2);
    out << line;
    for (Eigen::Index i = 0; i < s.e.size(); ++i) {
        std::snprintf(line, sizeof line, "%14.3f %14.6f %14.6f %14.6f\n", static_cast<double>(i) * s.grid.tau0, s.e(i), s.n(i), s.u(i));
        out << line;
    }
}

void run_errors(const ErrorsOptions& o) {
    require_distinct_files({{"--input", o.solution.input}, {"--ref-file", o.solution.ref_file}}, {{"--output", o.output}});
    const SolutionErrors read = read_solution_errors(o.solution);
    const io::SolutionFile& f = read.file;
    const io::ErrorSeries& s = read.errors;
    const io::ErrorStatistics& st = read.statistics;
    const AxisResolutions resolution = {detect_resolution(s.e), detect_resolution(s.n), detect_resolution(s.u)};
    const auto axis = [&](const io::AxisStatistics& a, std::size_t k) {
        nlohmann::json j = axis_json(a);
        j["resolution"] = resolution_json(resolution[k]);
        return j;
    };
    std::vector<std::string> notes = f.notes;  // the reader's, then the convergence notes
    notes.insert(notes.end(), read.notes.begin(), read.notes.end());

    std::ostringstream text;
    if (o.json) {
        nlohmann::json out = {
            {"format", f.format},
            {"time_system", io::to_string(f.time_system)},
            {"reference",
             {{"lat", s.reference.lat}, {"lon", s.reference.lon}, {"h", s.reference.h}, {"x", s.reference_ecef.x},
              {"y", s.reference_ecef.y}, {"z", s.reference_ecef.z}}},
            {"tau0", s.grid.tau0},
            {"t0", s.grid.t0},
            {"epochs", s.epochs},
            {"gaps", s.gaps},
            {"filtered", s.filtered},
            {"skipped", f.skipped},
            {"skip_counts", skip_count_map(f)},
            {"notes", notes},
            {"statistics",
             {{"e", axis(st.e, 0)}, {"n", axis(st.n, 1)}, {"u", axis(st.u, 2)}, {"cep50", st.cep50}, {"drms2", st.drms2}}},
            {"e", with_nulls(s.e)},
            {"n", with_nulls(s.n)},
            {"u", with_nulls(s.u)}};
        if (read.window) out["window"] = window_json(*read.window);
        text << out.dump() << "\n";
    } else {
        write_text(text, o, read, resolution);
        print_notes("errors", read.notes);
    }
    if (o.output.empty())
        std::cout << text.str();
    else
        write_output(o.output, text.str());  // through a temporary file: a failure leaves the old one
}

}  // namespace

void add_errors_command(CLI::App& app) {
    auto o = std::make_shared<ErrorsOptions>();
    CLI::App* cmd = app.add_subcommand("errors", "East/North/Up errors of a GNSS solution file about a reference");
    add_solution_options(*cmd, o->solution);
    cmd->add_option("--output", o->output, "file to write (default: standard output); never one of the inputs");
    cmd->add_flag("--json", o->json, "print JSON instead of the t e n u table");
    cmd->callback([o] { run_errors(*o); });
}

}  // namespace allan::cli
