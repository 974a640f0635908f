#include <allan/error.hpp>
#include <allan/io/binary_series.hpp>
#include <allan/io/output_file.hpp>
#include <allan/io/text_series.hpp>
#include <allan/parallel.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace allan::io {
namespace {

constexpr bool kLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
constexpr std::int64_t kChunkRows = std::int64_t{1} << 20;  // rows per task: a fixed cut, whatever the threads

[[noreturn]] void fail(const std::string& source, const std::string& what) { throw parse_error(source, 0, 0, what); }

std::string shape_text(const std::vector<std::int64_t>& shape) {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

// Where the values lie: `rows` × `cols` elements of `item` bytes from byte `offset`, C (row-major) or
// Fortran (column-major) order.
struct Layout {
    std::size_t offset = 0;
    std::int64_t rows = 0, cols = 1;
    int item = 8;
    bool fortran = false;
    std::string kind;  // "a raw .f64 file", "the array": for messages

    std::size_t byte_of(std::int64_t row, std::int64_t col) const {
        const std::int64_t index = fortran ? col * rows + row : row * cols + col;
        return offset + static_cast<std::size_t>(index) * static_cast<std::size_t>(item);
    }
};

// The parts of a .npy header's dictionary that matter: {'descr': '<f8', 'fortran_order': False, 'shape': (n,)}.
struct NpyHeader {
    std::optional<std::string> descr;
    std::optional<bool> fortran_order;
    std::optional<std::vector<std::int64_t>> shape;
};

// A reader of the Python literal of a .npy header (a dict of strings, booleans and tuples of integers).
class HeaderParser {
public:
    HeaderParser(std::string_view text, const std::string& source, std::size_t base) : t_(text), source_(source), base_(base) {}

    NpyHeader parse() {
        NpyHeader h;
        expect('{');
        for (;;) {
            skip();
            if (peek() == '}') break;
            const std::string key = string();
            skip();
            expect(':');
            skip();
            if (key == "descr") {
                h.descr = string();
            } else if (key == "fortran_order") {
                const std::string word = bare();
                if (word != "True" && word != "False") bad("'fortran_order' is '" + word + "', not True or False");
                h.fortran_order = word == "True";
            } else if (key == "shape") {
                h.shape = tuple();
            } else {
                value();  // a key a later format may add
            }
            skip();
            if (peek() == ',') {
                ++i_;
                continue;
            }
            skip();
            if (peek() != '}') bad("expected ',' or '}'");
        }
        return h;
    }

private:
    [[noreturn]] void bad(const std::string& what) const {
        fail(source_, "header: " + what + " at byte " + std::to_string(base_ + i_));
    }
    char peek() const { return i_ < t_.size() ? t_[i_] : '\0'; }
    void skip() {
        while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
    }
    void expect(char c) {
        skip();
        if (peek() != c) bad(std::string("expected '") + c + "'");
        ++i_;
    }
    std::string string() {
        const char quote = peek();
        if (quote != '\'' && quote != '"') bad("expected a quoted key or string");
        const std::size_t end = t_.find(quote, i_ + 1);
        if (end == std::string_view::npos) bad("unterminated string");
        std::string s(t_.substr(i_ + 1, end - i_ - 1));
        i_ = end + 1;
        return s;
    }
    std::string bare() {
        const std::size_t start = i_;
        while (i_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[i_])) || t_[i_] == '_' || t_[i_] == '-')) ++i_;
        return std::string(t_.substr(start, i_ - start));
    }
    std::vector<std::int64_t> tuple() {
        std::vector<std::int64_t> dims;
        expect('(');
        for (;;) {
            skip();
            if (peek() == ')') break;
            std::string word = bare();
            if (!word.empty() && (word.back() == 'L' || word.back() == 'l')) word.pop_back();  // Python 2's long
            if (word.empty() || !std::all_of(word.begin(), word.end(), [](char c) { return c >= '0' && c <= '9'; }) || word.size() > 15)
                bad("'shape' holds '" + word + "', not a dimension");
            dims.push_back(std::stoll(word));
            skip();
            if (peek() == ',') ++i_;
            else if (peek() != ')') bad("expected ',' or ')' in 'shape'");
        }
        ++i_;
        return dims;
    }
    void value() {
        const char c = peek();
        if (c == '\'' || c == '"') string();
        else if (c == '(') tuple();
        else if (bare().empty()) bad("a value this reader does not know");
    }

    std::string_view t_;
    const std::string& source_;
    std::size_t base_;
    std::size_t i_ = 0;
};

std::uint32_t little_u32(const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 | static_cast<std::uint32_t>(p[2]) << 16 |
           static_cast<std::uint32_t>(p[3]) << 24;
}

// The layout of a .npy file's values, from its header; checks the size of the data.
Layout npy_layout(std::string_view bytes, const std::string& source) {
    static constexpr char magic[] = "\x93NUMPY";
    if (bytes.size() < 10 || bytes.substr(0, 6) != std::string_view(magic, 6))
        fail(source, "header: not a .npy file (it does not start with \\x93NUMPY)");
    const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
    const int major = u[6], minor = u[7];
    if (major < 1 || major > 3 || minor != 0)
        fail(source, "header: format version " + std::to_string(major) + "." + std::to_string(minor) + " is not 1.0, 2.0 or 3.0");
    const std::size_t length_bytes = major == 1 ? 2 : 4;
    if (bytes.size() < 8 + length_bytes) fail(source, "header: truncated at byte " + std::to_string(bytes.size()));
    const std::size_t header_length = major == 1 ? (u[8] | u[9] << 8) : little_u32(u + 8);
    const std::size_t start = 8 + length_bytes;
    if (bytes.size() < start + header_length)
        fail(source, "header: truncated: " + std::to_string(bytes.size()) + " bytes, the header ends at byte " +
                         std::to_string(start + header_length));
    const NpyHeader h = HeaderParser(bytes.substr(start, header_length), source, start).parse();
    if (!h.descr) fail(source, "header: no 'descr' (the dtype)");
    if (!h.shape) fail(source, "header: no 'shape'");
    const std::string& d = *h.descr;
    const bool little = d.size() == 3 && (d[0] == '<' || ((d[0] == '|' || d[0] == '=') && kLittleEndian));
    if (d.size() == 3 && d[0] == '>' && (d.substr(1) == "f4" || d.substr(1) == "f8"))
        fail(source, "header: dtype '" + d + "' is big-endian: only little-endian float32/float64 is read (save it as '<" + d.substr(1) + "')");
    if (!little || (d.substr(1) != "f4" && d.substr(1) != "f8")) fail(source, "header: dtype '" + d + "' is not float32/float64");
    const std::vector<std::int64_t>& shape = *h.shape;
    if (shape.empty() || shape.size() > 2)
        fail(source, "header: shape " + shape_text(shape) + " has " + std::to_string(shape.size()) +
                         " dimensions: a series file holds a 1-D array or a 2-D one of columns");
    Layout l;
    l.offset = start + header_length;
    l.item = d[2] == '8' ? 8 : 4;
    l.rows = shape[0];
    l.cols = shape.size() == 2 ? shape[1] : 1;
    l.fortran = h.fortran_order.value_or(false) && shape.size() == 2;
    l.kind = "the array of shape " + shape_text(shape);
    const double needed = static_cast<double>(l.rows) * static_cast<double>(l.cols) * l.item;
    const std::size_t data = bytes.size() - l.offset;
    if (needed != static_cast<double>(data))
        fail(source, "data: " + std::to_string(data) + " bytes from byte " + std::to_string(l.offset) + ", but the shape " +
                         shape_text(shape) + " of " + (l.item == 8 ? "float64" : "float32") + " needs " +
                         std::to_string(static_cast<std::int64_t>(needed)));
    return l;
}

Layout raw_layout(std::string_view bytes, const std::string& source, SeriesFormat format) {
    Layout l;
    l.item = format == SeriesFormat::f64 ? 8 : 4;
    if (bytes.size() % static_cast<std::size_t>(l.item) != 0)
        fail(source, std::to_string(bytes.size()) + " bytes is not a multiple of " + std::to_string(l.item) + " (a raw ." +
                         to_string(format) + " file of little-endian " + (l.item == 8 ? "float64" : "float32") + " values)");
    l.rows = static_cast<std::int64_t>(bytes.size()) / l.item;
    l.kind = std::string("a raw .") + to_string(format) + " file";
    return l;
}

template <class T>
T load_little(const char* p) {
    T v;
    if constexpr (kLittleEndian) {
        std::memcpy(&v, p, sizeof v);
    } else {
        char b[sizeof(T)];
        for (std::size_t k = 0; k < sizeof(T); ++k) b[k] = p[sizeof(T) - 1 - k];
        std::memcpy(&v, b, sizeof v);
    }
    return v;
}

// Whether a sample may enter a series: NaN (a missing sample) may; ±∞ and values whose square overflows
// (|v| > largest) may not.
bool allowed(double v, double largest) { return std::abs(v) <= largest || v != v; }

// The first bad value of a task: its byte, and why.
struct BadValue {
    std::size_t byte = std::numeric_limits<std::size_t>::max();
    std::int64_t row = 0, col = 0;
    double value = 0;
};

// Converts rows [first, last) of column `col` into `to`; returns whether every value was allowed.
template <class T>
bool convert(const char* data, const Layout& l, std::int64_t col, std::int64_t first, std::int64_t last, double* to) {
    const double largest = largest_series_value();
    bool ok = true;
    const bool contiguous = l.fortran || l.cols == 1;
    const std::size_t stride = contiguous ? sizeof(T) : sizeof(T) * static_cast<std::size_t>(l.cols);
    const char* p = data + l.byte_of(first, col);
    for (std::int64_t i = first; i < last; ++i, p += stride) {
        const auto v = static_cast<double>(load_little<T>(p));
        ok &= allowed(v, largest);
        to[i] = v;
    }
    return ok;
}

template <class T>
BadValue first_bad(const char* data, const Layout& l, std::int64_t col, std::int64_t first, std::int64_t last) {
    const double largest = largest_series_value();
    for (std::int64_t i = first; i < last; ++i) {
        const auto v = static_cast<double>(load_little<T>(data + l.byte_of(i, col)));
        if (!allowed(v, largest)) return {l.byte_of(i, col), i, col, v};
    }
    return {};
}

// Lets go of the mapped pages wholly inside [begin, end) once they are copied (they are read again from the
// file if touched): reading keeps one copy of the data resident, not two.
void release(const char* mapped, std::size_t begin, std::size_t end) {
    if (mapped == nullptr) return;
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    const std::size_t from = (begin + page - 1) / page * page, to = end / page * page;
    if (to > from) madvise(const_cast<char*>(mapped) + from, to - from, MADV_DONTNEED);
}

void check_columns(const Layout& l, const std::string& source, const std::vector<int>& columns) {
    if (columns.empty()) throw invalid_argument("no column selected");
    for (int c : columns) {
        if (c < 1) throw invalid_argument("columns count from 1, got " + std::to_string(c));
        if (c > l.cols)
            fail(source, "column " + std::to_string(c) + " was asked for, but " + l.kind + " holds " + std::to_string(l.cols) +
                             (l.cols == 1 ? " column" : " columns"));
    }
    if (l.rows == 0) fail(source, "no samples");
}

// Throws for the first value (in file order) of the tasks that `ok` marks bad; a task is chunk t % chunks
// of column columns[t / chunks]. Returns when every task is good.
void throw_first_bad(std::string_view bytes, const Layout& l, const std::string& source, const std::vector<int>& columns,
                     const std::vector<char>& ok, std::int64_t chunks) {
    BadValue bad;
    for (std::size_t t = 0; t < ok.size(); ++t) {
        if (ok[t]) continue;
        const auto task = static_cast<std::int64_t>(t);
        const std::int64_t j = task / chunks, first = (task % chunks) * kChunkRows, last = std::min(l.rows, first + kChunkRows);
        const std::int64_t col = columns[static_cast<std::size_t>(j)] - 1;
        const BadValue b = l.item == 8 ? first_bad<double>(bytes.data(), l, col, first, last) : first_bad<float>(bytes.data(), l, col, first, last);
        if (b.byte < bad.byte) bad = b;  // the first in the file
    }
    if (bad.byte == std::numeric_limits<std::size_t>::max()) return;
    const std::string where = "byte " + std::to_string(bad.byte) + " (sample " + std::to_string(bad.row + 1) +
                              (l.cols > 1 ? ", column " + std::to_string(bad.col + 1) : "") + "): ";
    if (std::isinf(bad.value)) fail(source, where + "infinite value (NaN marks a missing sample)");
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", bad.value);
    fail(source, where + "value " + text + " is too large: its square overflows a double (|value| must not exceed 1.34e154)");
}

BinarySeries convert_columns(std::string_view bytes, const char* mapped, const Layout& l, const std::string& source,
                             const std::vector<int>& columns) {
    check_columns(l, source, columns);
    BinarySeries out;
    out.columns = columns;
    out.rows = l.rows;
    out.values.resize(columns.size());
    for (Eigen::VectorXd& v : out.values) v.resize(l.rows);
    const std::int64_t chunks = (l.rows + kChunkRows - 1) / kChunkRows;
    const auto tasks = static_cast<std::int64_t>(columns.size()) * chunks;
    std::vector<char> ok(static_cast<std::size_t>(tasks), 1);
    const bool single = l.cols == 1 || (l.fortran && columns.size() == 1);  // pages of one column only
    allan::parallel_for(tasks, [&](std::int64_t t) {
        const std::int64_t j = t / chunks, first = (t % chunks) * kChunkRows, last = std::min(l.rows, first + kChunkRows);
        const std::int64_t col = columns[static_cast<std::size_t>(j)] - 1;
        double* to = out.values[static_cast<std::size_t>(j)].data();
        ok[static_cast<std::size_t>(t)] = l.item == 8 ? convert<double>(bytes.data(), l, col, first, last, to)
                                                      : convert<float>(bytes.data(), l, col, first, last, to);
        if (single) release(mapped, l.byte_of(first, col), l.byte_of(last - 1, col) + static_cast<std::size_t>(l.item));
    });
    throw_first_bad(bytes, l, source, columns, ok, chunks);
    return out;
}

BinarySeries parse(std::string_view bytes, const char* mapped, const std::string& source, SeriesFormat format,
                   const std::vector<int>& columns) {
    if (format == SeriesFormat::text) throw invalid_argument(source + ": format text is read by read_text_series (text_series.hpp)");
    const Layout l = format == SeriesFormat::npy ? npy_layout(bytes, source) : raw_layout(bytes, source, format);
    return convert_columns(bytes, mapped, l, source, columns);
}

// Reads the rest of `fd` (standard input, a pipe) into `bytes`.
void read_all(int fd, const std::string& source, std::string& bytes) {
    char buffer[1 << 16];
    for (;;) {
        const ssize_t got = ::read(fd, buffer, sizeof buffer);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) fail(source, std::string("cannot read: ") + std::strerror(errno));
        if (got == 0) return;
        bytes.append(buffer, static_cast<std::size_t>(got));
    }
}

// A file mapped read-only and private, read front to back; a pipe is read into memory instead.
class MappedFile {
public:
    /// `populate`: fault the whole mapping in at once (it is read in place, several times), rather than page
    /// by page as it is read once front to back.
    explicit MappedFile(const std::string& path, bool populate = false) {
        errno = 0;
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) fail(path, std::string("cannot open: ") + std::strerror(errno));
        struct Closer {
            int fd;
            ~Closer() { ::close(fd); }
        } closer{fd};
        struct stat st {};
        if (fstat(fd, &st) != 0) fail(path, std::string("cannot read: ") + std::strerror(errno));
        if (S_ISDIR(st.st_mode)) fail(path, "cannot read: Is a directory");
        if (!S_ISREG(st.st_mode)) {
            read_all(fd, path, owned_);
            return;
        }
        size_ = static_cast<std::size_t>(st.st_size);
        if (size_ == 0) return;
        void* p = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | (populate ? MAP_POPULATE : 0), fd, 0);
        if (p == MAP_FAILED) fail(path, std::string("cannot map: ") + std::strerror(errno));
        data_ = static_cast<const char*>(p);
        if (!populate) madvise(p, size_, MADV_SEQUENTIAL);
    }
    ~MappedFile() {
        if (data_ != nullptr) munmap(const_cast<char*>(data_), size_);
    }
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    std::string_view bytes() const { return data_ == nullptr ? std::string_view(owned_) : std::string_view(data_, size_); }
    /// The mapping, whose pages may be let go; null when the bytes are in memory.
    const char* mapped() const { return data_; }

private:
    const char* data_ = nullptr;
    std::size_t size_ = 0;
    std::string owned_;
};

}  // namespace

const char* to_string(SeriesFormat format) {
    switch (format) {
        case SeriesFormat::f32: return "f32";
        case SeriesFormat::f64: return "f64";
        case SeriesFormat::npy: return "npy";
        case SeriesFormat::text: break;
    }
    return "text";
}

SeriesFormat parse_series_format(const std::string& name) {
    for (SeriesFormat f : {SeriesFormat::text, SeriesFormat::f32, SeriesFormat::f64, SeriesFormat::npy})
        if (name == to_string(f)) return f;
    throw invalid_argument("unknown series format '" + name + "' (expected text, f32, f64 or npy)");
}

SeriesFormat format_from_extension(const std::string& path) {
    const std::size_t dot = path.rfind('.');
    if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return SeriesFormat::text;
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (SeriesFormat f : {SeriesFormat::f32, SeriesFormat::f64, SeriesFormat::npy})
        if (ext == to_string(f)) return f;
    return SeriesFormat::text;
}

BinarySeries parse_binary_series(std::string_view bytes, const std::string& source, SeriesFormat format, const std::vector<int>& columns) {
    return parse(bytes, nullptr, source == "-" ? "standard input" : source, format, columns);
}

BinarySeries read_binary_series(const std::string& path, SeriesFormat format, const std::vector<int>& columns) {
    if (path == "-") {
        std::string bytes;
        read_all(STDIN_FILENO, "standard input", bytes);
        return parse(bytes, nullptr, "standard input", format, columns);
    }
    const MappedFile file(path);
    return parse(file.bytes(), file.mapped(), path, format, columns);
}

std::optional<std::vector<MappedColumn>> map_binary_columns(const std::string& path, SeriesFormat format, const std::vector<int>& columns) {
    if (path == "-" || format == SeriesFormat::text || !kLittleEndian) return std::nullopt;
    auto file = std::make_shared<const MappedFile>(path, true);
    if (file->mapped() == nullptr) return std::nullopt;  // not a regular file, or empty: read_binary_series says why
    const std::string_view bytes = file->bytes();
    const Layout l = format == SeriesFormat::npy ? npy_layout(bytes, path) : raw_layout(bytes, path, format);
    check_columns(l, path, columns);
    // In place: float64 values, each column contiguous and aligned for double.
    if (l.item != 8 || !(l.cols == 1 || l.fortran) || l.offset % alignof(double) != 0) return std::nullopt;
    std::vector<MappedColumn> out;
    for (int c : columns) {
        MappedColumn m;
        m.file_ = file;
        m.data_ = reinterpret_cast<const double*>(bytes.data() + l.byte_of(0, c - 1));
        m.rows_ = l.rows;
        out.push_back(m);
    }
    // The checks of convert(), without the copy.
    const std::int64_t chunks = (l.rows + kChunkRows - 1) / kChunkRows;
    std::vector<char> ok(static_cast<std::size_t>(static_cast<std::int64_t>(columns.size()) * chunks), 1);
    const double largest = largest_series_value();
    allan::parallel_for(static_cast<std::int64_t>(ok.size()), [&](std::int64_t t) {
        const double* v = out[static_cast<std::size_t>(t / chunks)].data_;
        const std::int64_t first = (t % chunks) * kChunkRows, last = std::min(l.rows, first + kChunkRows);
        bool good = true;
        for (std::int64_t i = first; i < last; ++i) good &= allowed(v[i], largest);
        ok[static_cast<std::size_t>(t)] = good;
    });
    throw_first_bad(bytes, l, path, columns, ok, chunks);
    return out;
}

std::string npy_header(std::int64_t rows, SeriesFormat format, std::int64_t columns) {
    if (format != SeriesFormat::f64 && format != SeriesFormat::f32) throw invalid_argument("npy_header: the dtype is f64 or f32");
    std::string dict = std::string("{'descr': '") + (format == SeriesFormat::f64 ? "<f8" : "<f4") + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + (columns > 0 ? ", " + std::to_string(columns) + ")" : ",)") + ", }";
    const std::size_t total = (10 + dict.size() + 1 + 63) / 64 * 64;  // magic, version, length, dict, '\n'
    dict.append(total - 10 - dict.size() - 1, ' ');
    dict += '\n';
    std::string out("\x93NUMPY\x01\x00", 8);
    out += static_cast<char>(dict.size() & 0xff);
    out += static_cast<char>(dict.size() >> 8);
    return out + dict;
}

void append_binary_values(std::string& out, const double* values, std::size_t count, SeriesFormat format) {
    const std::size_t item = format == SeriesFormat::f32 ? 4 : 8;
    const std::size_t at = out.size();
    out.resize(at + count * item);
    char* to = out.data() + at;
    for (std::size_t i = 0; i < count; ++i, to += item) {
        char b[8];
        if (item == 8) {
            std::memcpy(b, &values[i], 8);
        } else {
            const auto f = static_cast<float>(values[i]);
            std::memcpy(b, &f, 4);
        }
        if constexpr (!kLittleEndian) std::reverse(b, b + item);
        std::memcpy(to, b, item);
    }
}

void write_binary_series(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& values, SeriesFormat format) {
    if (format == SeriesFormat::text) throw invalid_argument("write_binary_series: format text is written as text");
    OutputFile file(path);
    if (format == SeriesFormat::npy) file.write(npy_header(values.size(), SeriesFormat::f64));
    const SeriesFormat item = format == SeriesFormat::f32 ? SeriesFormat::f32 : SeriesFormat::f64;
    std::string chunk;
    for (Eigen::Index at = 0; at < values.size(); at += 1 << 16) {
        chunk.clear();
        append_binary_values(chunk, values.data() + at, static_cast<std::size_t>(std::min<Eigen::Index>(1 << 16, values.size() - at)), item);
        file.write(chunk);
    }
    file.commit();
}

void write_npy(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& values) { write_binary_series(path, values, SeriesFormat::npy); }

}  // namespace allan::io
