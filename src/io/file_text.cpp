#include "file_text.hpp"

#include <allan/error.hpp>

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

#include <unistd.h>

namespace allan::io {

std::string read_file_text(const std::string& path_or_dash) {
    const bool standard_input = path_or_dash == "-";
    const std::string path = standard_input ? "standard input" : path_or_dash;
    errno = 0;
    // zlib reads plain bytes through unchanged, so standard input may be gzip'd too; gzclose closes the dup.
    gzFile opened = standard_input ? gzdopen(dup(STDIN_FILENO), "rb") : gzopen(path.c_str(), "rb");
    std::unique_ptr<gzFile_s, int (*)(gzFile)> file(opened, gzclose);
    if (!file) throw parse_error(path, 0, 0, std::string("cannot open: ") + (errno ? std::strerror(errno) : "gzopen failed"));
    std::string text;
    char buffer[1 << 16];
    for (;;) {
        const int got = gzread(file.get(), buffer, sizeof buffer);
        if (got < 0) {
            int code = 0;
            throw parse_error(path, 0, 0, std::string("cannot read: ") + gzerror(file.get(), &code));
        }
        if (got == 0) break;
        text.append(buffer, static_cast<std::size_t>(got));
    }
    return text;
}

namespace detail {

void require_text(std::string_view text, const std::string& source) {
    const std::size_t nul = text.find('\0');
    if (nul == std::string_view::npos) return;
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw parse_error(source, line, 0, "binary data (a NUL byte): not a text file");
}

}  // namespace detail

}  // namespace allan::io
