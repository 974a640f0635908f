#include "solution_options.hpp"

#include <allan/error.hpp>
#include <allan/io/solution_reader.hpp>

#include <optional>

namespace allan::cli {

void add_solution_options(CLI::App& cmd, SolutionOptions& o) {
    cmd.add_option("--input", o.input, "solution file: RTKLIB .pos, NMEA, u-blox UBX, PBO .pos, or a table (.gz accepted)")->required();
    cmd.add_option("--format", o.format, "auto, rtklib, rtklib-llh, rtklib-xyz, rtklib-enu, nmea, ubx, pbo, or table:llh|xyz|enu:T,A,B,C");
    cmd.add_option("--ref", o.ref, "reference lat,lon,h [deg,deg,m], or mean (the default)");
    cmd.add_option("--ref-ecef", o.ref_ecef, "reference x,y,z [m] (WGS84 ECEF)");
    cmd.add_option("--ref-file", o.ref_file, "reference from a GSI F-format or PBO .pos file");
    cmd.add_option("--quality", o.quality, "keep only these quality values, e.g. 1,2 (default: all)")->delimiter(',');
    cmd.add_option("--date", o.date, "UTC date YYYY-MM-DD of the first epoch of an NMEA log (instead of its RMC/ZDA dates)");
    add_window_options(cmd, o.window, true);
}

std::string solution_file_notes(const io::SolutionFile& file) {
    std::string out;
    const std::string skipped = io::skipped_summary(file);
    if (!skipped.empty()) out += "# skipped: " + skipped + "\n";
    for (const std::string& note : file.notes) out += "# note: " + note + "\n";
    return out;
}

std::map<std::string, std::int64_t> skip_count_map(const io::SolutionFile& file) {
    std::map<std::string, std::int64_t> out;
    for (const io::SkipCount& s : file.skip_counts) out[s.reason] = s.count;
    return out;
}

SolutionErrors read_solution_errors(const SolutionOptions& o) {
    const int given = !o.ref.empty() + !o.ref_ecef.empty() + !o.ref_file.empty();
    if (given > 1) throw invalid_argument("give one of --ref, --ref-ecef and --ref-file");
    const io::TimeWindow window = o.window.window();  // a bad window fails before the file is read
    SolutionErrors out{io::read_solution(o.input, o.format, io::SolutionReadOptions{o.date}), io::ReferenceChoice::Kind::mean, {}, {}, std::nullopt, {}};
    io::ReferenceChoice ref = io::ReferenceChoice::mean();
    if (!o.ref.empty()) ref = io::ReferenceChoice::parse(o.ref);
    if (!o.ref_ecef.empty()) ref = io::ReferenceChoice::parse(o.ref_ecef, true);
    if (!o.ref_file.empty()) {
        if (out.file.epochs.empty()) throw invalid_argument(o.input + ": no solution epochs");
        ref = io::ReferenceChoice::at(io::read_reference_file(o.ref_file, out.file.epochs.front().time));
    }
    std::optional<io::SolutionFile> windowed;  // the whole file is not copied
    if (!window.whole()) windowed = io::apply_window(out.file, window);
    const io::SolutionFile& kept = windowed ? *windowed : out.file;
    out.reference = ref.kind;
    out.errors = io::gnss_errors(kept, ref, o.quality);
    out.statistics = io::error_statistics(out.errors);
    if (o.window.given()) out.window = solution_window(window, out.file, kept, out.errors);
    out.notes = convergence_notes({{"E", out.errors.e}, {"N", out.errors.n}, {"U", out.errors.u}}, out.errors.grid.tau0, window.skip);
    return out;
}

}  // namespace allan::cli
