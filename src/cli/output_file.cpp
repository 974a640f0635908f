#include "output_file.hpp"

#include <allan/error.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <optional>
#include <system_error>

namespace allan::cli {
namespace {

namespace fs = std::filesystem;

bool names_a_file(const FileArgument& a) { return !a.path.empty() && a.path != "-"; }

// The device and inode of an existing file (through symlinks), or nothing.
std::optional<std::pair<dev_t, ino_t>> identity(const std::string& path) {
    struct stat s {};
    if (::stat(path.c_str(), &s) != 0) return std::nullopt;
    return std::make_pair(s.st_dev, s.st_ino);
}

// The path made absolute with its existing part's symlinks resolved: one spelling per place.
fs::path spelled(const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return ec ? fs::path(path).lexically_normal() : p;
}

bool same_file(const std::string& a, const std::string& b) {
    const auto x = identity(a), y = identity(b);
    return x && y && *x == *y;
}

std::string quoted(const FileArgument& a) { return a.option + " '" + a.path + "'"; }

}  // namespace

void require_distinct_files(const std::vector<FileArgument>& inputs, const std::vector<FileArgument>& outputs) {
    for (const FileArgument& out : outputs) {
        if (!names_a_file(out)) continue;
        for (const FileArgument& in : inputs)
            if (names_a_file(in) && same_file(out.path, in.path))
                throw invalid_argument(quoted(out) + " is the same file as " + quoted(in) +
                                       ": an output may not overwrite an input");
    }
    for (std::size_t i = 0; i < outputs.size(); ++i)
        for (std::size_t j = i + 1; j < outputs.size(); ++j) {
            const FileArgument &a = outputs[i], &b = outputs[j];
            if (names_a_file(a) && names_a_file(b) && (spelled(a.path) == spelled(b.path) || same_file(a.path, b.path)))
                throw invalid_argument(quoted(a) + " and " + quoted(b) + " are the same file: give each output its own");
        }
}

}  // namespace allan::cli
