#include "solution_options.hpp"

#include <allan/error.hpp>
#include <allan/io/solution_reader.hpp>

namespace allan::cli {

void add_solution_options(CLI::App& cmd, SolutionOptions& o) {
    cmd.add_option("--input", o.input, "solution file: RTKLIB .pos, NMEA, PBO .pos, or a table (.gz accepted)")->required();
    cmd.add_option("--format", o.format, "auto, rtklib, rtklib-llh, rtklib-xyz, rtklib-enu, nmea, pbo, or table:llh|xyz|enu:T,A,B,C");
    cmd.add_option("--ref", o.ref, "reference lat,lon,h [deg,deg,m], or mean (the default)");
    cmd.add_option("--ref-ecef", o.ref_ecef, "reference x,y,z [m] (WGS84 ECEF)");
    cmd.add_option("--ref-file", o.ref_file, "reference from a GSI F-format or PBO .pos file");
    cmd.add_option("--quality", o.quality, "keep only these quality values, e.g. 1,2 (default: all)")->delimiter(',');
}

SolutionErrors read_solution_errors(const SolutionOptions& o) {
    const int given = !o.ref.empty() + !o.ref_ecef.empty() + !o.ref_file.empty();
    if (given > 1) throw invalid_argument("give one of --ref, --ref-ecef and --ref-file");
    SolutionErrors out{io::read_solution(o.input, o.format), {}, {}};
    io::ReferenceChoice ref = io::ReferenceChoice::mean();
    if (!o.ref.empty()) ref = io::ReferenceChoice::parse(o.ref);
    if (!o.ref_ecef.empty()) ref = io::ReferenceChoice::parse(o.ref_ecef, true);
    if (!o.ref_file.empty()) {
        if (out.file.epochs.empty()) throw invalid_argument(o.input + ": no solution epochs");
        ref = io::ReferenceChoice::at(io::read_reference_file(o.ref_file, out.file.epochs.front().time));
    }
    out.errors = io::gnss_errors(out.file, ref, o.quality);
    out.statistics = io::error_statistics(out.errors);
    return out;
}

}  // namespace allan::cli
