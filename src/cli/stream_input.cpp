#include "stream_input.hpp"

#include <allan/error.hpp>
#include <allan/io/text_series.hpp>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace allan::cli {
namespace {

constexpr std::size_t block_bytes = std::size_t(1) << 20;

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f != nullptr && f != stdin) std::fclose(f);
    }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_input(const std::string& path, const std::string& source) {
    std::FILE* f = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
    if (f == nullptr) throw parse_error(source, 0, 0, "cannot open: " + std::string(std::strerror(errno)));
    return File(f);
}

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A token for a message: at most 40 bytes, non-printable ones as '?'.
std::string shown(std::string_view t) {
    std::string s(t.substr(0, 40));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return "'" + s + (t.size() > 40 ? "'..." : "'");
}

// Values handed on at once: 128 KiB of doubles, so a block is checked and consumed while it is in cache.
constexpr std::size_t chunk_values = std::size_t(1) << 14;
// A regular file is mapped this much at a time (then unmapped): resident memory stays bounded.
constexpr std::size_t window_bytes = std::size_t(8) << 20;

[[noreturn]] void bad_value(const std::string& source, std::int64_t index, double v) {
    throw parse_error(source, 0, 0, "value " + std::to_string(index) + " (0-based) is " +
                                        (std::isinf(v) ? "infinite" : "too large: its square overflows a double"));
}

// Checks `count` raw values (an infinity or a value whose square overflows is refused; NaN is a missing
// sample) and hands them on as doubles: in place for .f64, converted into `values` for .f32.
template <class Value>
void hand_on(const Value* raw, std::size_t count, std::int64_t index, const std::string& source, const BlockSink& sink,
             std::vector<double>& values) {
    const double limit = io::largest_series_value();
    for (std::size_t k = 0; k < count; k += chunk_values) {
        const std::size_t n = std::min(chunk_values, count - k);
        const Value* v = raw + k;
        bool bad = false;  // one branch-free pass (NaN compares false)
        for (std::size_t j = 0; j < n; ++j) bad |= std::abs(static_cast<double>(v[j])) > limit;
        if (bad)
            for (std::size_t j = 0; j < n; ++j)
                if (std::abs(static_cast<double>(v[j])) > limit)
                    bad_value(source, index + static_cast<std::int64_t>(k + j), static_cast<double>(v[j]));
        if constexpr (std::is_same_v<Value, double>) {
            sink(v, n);
        } else {
            values.resize(chunk_values);
            for (std::size_t j = 0; j < n; ++j) values[j] = static_cast<double>(v[j]);
            sink(values.data(), n);
        }
    }
}

// A regular file, memory-mapped a window at a time (no copy out of the page cache); -1 when `path` is not
// a regular file that can be mapped (standard input, a pipe), so the caller reads it instead.
template <class Value>
std::int64_t stream_mapped(const std::string& path, const std::string& source, const BlockSink& sink) {
    struct stat st {};
    // A pipe is not opened here at all: opening and closing its read end could cut its writer off.
    if (path == "-" || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return -1;
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw parse_error(source, 0, 0, "cannot open: " + std::string(std::strerror(errno)));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return -1;
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size % sizeof(Value) != 0)
        throw parse_error(source, 0, 0, "size is not a whole number of " + std::to_string(sizeof(Value)) + "-byte values (" +
                                            std::to_string(size % sizeof(Value)) + " bytes left over)");
    std::vector<double> values;
    for (std::size_t at = 0; at < size; at += window_bytes) {
        const std::size_t bytes = std::min(window_bytes, size - at);  // window_bytes: a multiple of pages and values
        void* map = ::mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, static_cast<off_t>(at));
        if (map == MAP_FAILED) {
            if (at == 0) return -1;
            throw parse_error(source, 0, 0, "read error: " + std::string(std::strerror(errno)));
        }
        struct Unmapper {
            void* p;
            std::size_t n;
            ~Unmapper() { ::munmap(p, n); }
        } unmapper{map, bytes};
        hand_on(static_cast<const Value*>(map), bytes / sizeof(Value), static_cast<std::int64_t>(at / sizeof(Value)), source, sink,
                values);
    }
    return static_cast<std::int64_t>(size / sizeof(Value));
}

template <class Value>
std::int64_t stream_raw(const std::string& path, const std::string& source, const BlockSink& sink) {
    static_assert(sizeof(Value) == 4 || sizeof(Value) == 8);
    const std::uint16_t probe = 1;
    unsigned char low = 0;
    std::memcpy(&low, &probe, 1);
    if (low != 1) throw error(source + ": raw ." + std::string(sizeof(Value) == 8 ? "f64" : "f32") + " input is little-endian; this machine is not");
    const std::int64_t mapped = stream_mapped<Value>(path, source, sink);
    if (mapped >= 0) return mapped;
    const File f = open_input(path, source);
    std::vector<Value> raw(block_bytes / sizeof(Value));
    std::vector<double> values;
    std::int64_t total = 0;
    std::size_t carry = 0;  // bytes of an incomplete value at the end of a read (pipes may cut anywhere)
    for (;;) {
        const std::size_t got = std::fread(reinterpret_cast<unsigned char*>(raw.data()) + carry, 1, block_bytes - carry, f.get());
        const std::size_t bytes = carry + got;
        const std::size_t n = bytes / sizeof(Value);
        hand_on(raw.data(), n, total, source, sink, values);
        total += static_cast<std::int64_t>(n);
        carry = bytes - n * sizeof(Value);
        if (carry > 0) std::memmove(raw.data(), reinterpret_cast<unsigned char*>(raw.data()) + n * sizeof(Value), carry);
        if (got == 0) break;
    }
    if (std::ferror(f.get())) throw parse_error(source, 0, 0, "read error: " + std::string(std::strerror(errno)));
    if (carry != 0)
        throw parse_error(source, 0, 0, "size is not a whole number of " + std::to_string(sizeof(Value)) + "-byte values (" +
                                            std::to_string(carry) + " bytes left over)");
    return total;
}

// Text, line by line across blocks: a line cut by a block boundary is carried to the next block.
class TextStream {
public:
    TextStream(const std::string& source, int column, const BlockSink& sink) : source_(source), column_(column), sink_(sink) {
        values_.reserve(block_bytes / 8);
    }

    void line(std::string_view text) {
        ++line_no_;
        if (line_no_ == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3), bom_ = 3;
        else bom_ = 0;
        if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
        const std::size_t comment = text.find_first_of("#%");
        if (comment != std::string_view::npos) text = text.substr(0, comment);
        std::size_t i = 0, field = 0;
        const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r'; };
        while (i < text.size() && blank(text[i])) ++i;
        if (i == text.size()) return;
        for (;;) {
            const std::size_t start = i;
            while (i < text.size() && text[i] != ',' && !blank(text[i])) ++i;
            if (i == start) fail(start, "empty field before ','");
            if (++field == static_cast<std::size_t>(column_)) {
                add(text.substr(start, i - start), start);
                return;
            }
            while (i < text.size() && blank(text[i])) ++i;
            if (i < text.size() && text[i] == ',') {
                ++i;
                while (i < text.size() && blank(text[i])) ++i;
                if (i == text.size()) fail(i, "empty field after ','");
            }
            if (i == text.size())
                fail(text.size(), "row has " + std::to_string(field) + " column(s), column " + std::to_string(column_) + " was asked for");
        }
    }

    void flush() {
        if (!values_.empty()) sink_(values_.data(), values_.size());
        total_ += static_cast<std::int64_t>(values_.size());
        values_.clear();
    }
    std::int64_t total() const { return total_; }

private:
    [[noreturn]] void fail(std::size_t at, const std::string& what) const {
        throw parse_error(source_, line_no_, static_cast<std::int64_t>(at + 1 + bom_), what);
    }

    void add(std::string_view t, std::size_t at) {
        std::string_view number = t;
        if (!number.empty() && number.front() == '+') number.remove_prefix(1);
        double v = 0;
        const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
        if (ec == std::errc::result_out_of_range) fail(at, "number out of range: " + shown(t));
        if (ec != std::errc() || end != number.data() + number.size()) fail(at, "not a number: " + shown(t));
        if (std::isinf(v)) fail(at, "infinite value " + shown(t) + " (write nan for a missing sample)");
        if (std::abs(v) > io::largest_series_value())
            fail(at, "value " + shown(t) + " is too large: its square overflows a double (|value| must not exceed 1.34e154)");
        values_.push_back(v);
        if (values_.size() == values_.capacity()) flush();
    }

    const std::string& source_;
    int column_;
    const BlockSink& sink_;
    std::vector<double> values_;
    std::int64_t line_no_ = 0, total_ = 0;
    std::size_t bom_ = 0;
};

std::int64_t stream_text(const std::string& path, const std::string& source, int column, const BlockSink& sink) {
    const File f = open_input(path, source);
    if (ends_with(path, ".gz")) throw error(source + ": --stream reads plain text or .f64/.f32 (decompress with gzip -dc F | allan dev --stream --input -)");
    std::vector<char> buffer(block_bytes);
    std::size_t held = 0;  // bytes of an unfinished line at the front of the buffer
    TextStream text(source, column, sink);
    for (;;) {
        if (held == buffer.size()) buffer.resize(buffer.size() * 2);  // a line longer than the block
        const std::size_t got = std::fread(buffer.data() + held, 1, buffer.size() - held, f.get());
        const std::size_t end = held + got;
        if (std::memchr(buffer.data() + held, '\0', got) != nullptr)
            throw parse_error(source, 0, 0, "binary data (a NUL byte): not a text series (a raw file needs .f64/.f32 or --format)");
        std::size_t start = 0;
        for (;;) {
            const void* nl = std::memchr(buffer.data() + start, '\n', end - start);
            if (nl == nullptr) break;
            const std::size_t stop = static_cast<std::size_t>(static_cast<const char*>(nl) - buffer.data());
            text.line(std::string_view(buffer.data() + start, stop - start));
            start = stop + 1;
        }
        held = end - start;
        std::memmove(buffer.data(), buffer.data() + start, held);
        if (got == 0) break;
    }
    if (std::ferror(f.get())) throw parse_error(source, 0, 0, "read error: " + std::string(std::strerror(errno)));
    if (held > 0) text.line(std::string_view(buffer.data(), held));  // a last line without '\n'
    text.flush();
    return text.total();
}

}  // namespace

std::int64_t stream_series(const std::string& path, int column, const std::string& format, const BlockSink& sink) {
    const std::string source = path == "-" ? "standard input" : path;
    const std::string kind = !format.empty() ? format : ends_with(path, ".f64") ? "f64" : ends_with(path, ".f32") ? "f32" : "text";
    std::int64_t n = 0;
    if (kind == "f64" || kind == "f32") {
        if (column != 1) throw invalid_argument(source + ": a raw ." + kind + " file holds one series: no --column");
        n = kind == "f64" ? stream_raw<double>(path, source, sink) : stream_raw<float>(path, source, sink);
    } else if (kind == "text") {
        n = stream_text(path, source, column, sink);
    } else {
        throw invalid_argument("--stream reads text, f64 or f32, not --format " + kind);
    }
    if (n == 0) throw parse_error(source, 0, 0, "no data rows");
    return n;
}

}  // namespace allan::cli
