#include <allan/error.hpp>
#include <allan/io/text_series.hpp>

#include "file_text.hpp"
#include "line_fields.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <string_view>

namespace allan::io {
namespace {

using detail::Field;
using detail::is_blank;

// Splits a data line into fields separated by a run of blanks or by one comma with optional blanks.
// Returns the fields up to and including index `needed`, stopping early as soon as that one is found.
std::vector<Field> split_fields(std::string_view line, std::size_t needed, const std::string& source,
                                std::int64_t line_no) {
    std::vector<Field> fields;
    std::size_t i = 0;
    while (i < line.size() && is_blank(line[i])) ++i;
    bool after_comma = false;
    while (i < line.size() && fields.size() <= needed) {
        if (line[i] == ',') {
            if (fields.empty() || after_comma)
                throw parse_error(source, line_no, static_cast<std::int64_t>(i + 1), "empty field before ','");
            after_comma = true;
            ++i;
        } else {
            const std::size_t start = i;
            while (i < line.size() && line[i] != ',' && !is_blank(line[i])) ++i;
            fields.push_back({line.substr(start, i - start), static_cast<std::int64_t>(start + 1)});
            after_comma = false;
        }
        while (i < line.size() && is_blank(line[i])) ++i;
    }
    if (after_comma && fields.size() <= needed)
        throw parse_error(source, line_no, static_cast<std::int64_t>(line.size() + 1), "empty field after ','");
    return fields;
}

double parse_number(const Field& f, const std::string& source, std::int64_t line_no) {
    std::string_view t = f.text;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars does not take a leading '+'
    double v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range)
        throw parse_error(source, line_no, f.column,
                          "number out of range: '" + std::string(f.text) + "'");
    if (ec != std::errc() || end != t.data() + t.size())
        throw parse_error(source, line_no, f.column,
                          "not a number: '" + std::string(f.text) + "'");
    if (std::isinf(v))
        throw parse_error(source, line_no, f.column,
                          "infinite value '" + std::string(f.text) + "' (write nan for a missing sample)");
    return v;
}

}  // namespace

TextSeries parse_text_series(const std::string& text, const std::string& source, const std::vector<int>& columns) {
    if (columns.empty()) throw invalid_argument("no column selected");
    for (int c : columns)
        if (c < 1) throw invalid_argument("column numbers are 1-based, got " + std::to_string(c));
    const auto widest = static_cast<std::size_t>(*std::max_element(columns.begin(), columns.end()));

    std::vector<std::vector<double>> values(columns.size());
    detail::TextLines lines(text);
    std::string_view line;
    while (lines.next(line)) {
        const std::int64_t line_no = lines.number();
        const std::size_t comment = line.find_first_of("#%");
        if (comment != std::string_view::npos) line = line.substr(0, comment);
        if (std::all_of(line.begin(), line.end(), is_blank)) continue;

        const std::vector<Field> fields = split_fields(line, widest - 1, source, line_no);
        if (fields.size() < widest) {
            std::size_t end = line.size();
            while (end > 0 && is_blank(line[end - 1])) --end;
            throw parse_error(source, line_no, static_cast<std::int64_t>(end + 1),
                              "row has " + std::to_string(fields.size()) + " column(s), column " +
                                  std::to_string(widest) + " was asked for");
        }
        for (std::size_t j = 0; j < columns.size(); ++j)
            values[j].push_back(parse_number(fields[static_cast<std::size_t>(columns[j] - 1)], source, line_no));
    }
    if (values.front().empty()) throw parse_error(source, 0, 0, "no data rows");

    TextSeries out;
    out.columns = columns;
    out.rows = static_cast<std::int64_t>(values.front().size());
    for (const auto& v : values)
        out.values.push_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    return out;
}

TextSeries read_text_series(const std::string& path, const std::vector<int>& columns) {
    return parse_text_series(read_file_text(path), path, columns);
}

}  // namespace allan::io
