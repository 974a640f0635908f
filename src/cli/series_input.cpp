#include "series_input.hpp"

#include <allan/error.hpp>
#include <allan/io/file_text.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/io/text_series.hpp>

#include <cmath>
#include <optional>
#include <string>

namespace allan::cli {

LoadedSeries load_series(const SeriesRequest& r) {
    LoadedSeries out;
    const std::string text = io::read_file_text(r.input);  // once: detection, then the solution or text parser
    if (const std::optional<io::SolutionFile> file = io::parse_solution_if_recognised(text, r.input)) {
        if (r.columns_given || r.kind_given)
            throw invalid_argument(r.input + " is a solution file: its series are E, N, U (no --column, --columns or --kind)");
        const io::ErrorSeries s = io::gnss_errors(*file, io::ReferenceChoice::mean());
        if (r.tau0_given && std::abs(r.tau0 - s.grid.tau0) > 1e-9 * s.grid.tau0)
            throw invalid_argument(r.input + ": --tau0 " + std::to_string(r.tau0) + " s disagrees with the epochs' interval " +
                                   std::to_string(s.grid.tau0) + " s");
        out.tau0 = s.grid.tau0;
        out.from_solution = true;
        out.series = {{"E", s.e}, {"N", s.n}, {"U", s.u}};
        return out;
    }
    const std::vector<int> columns = r.columns.empty() ? std::vector<int>{1} : r.columns;
    const io::TextSeries data = io::parse_text_series(text, r.input, columns);
    out.tau0 = r.tau0;
    for (std::size_t j = 0; j < columns.size(); ++j) out.series.push_back({std::to_string(columns[j]), data.values[j]});
    return out;
}

}  // namespace allan::cli
