// Definitions of <allan/model_spec.hpp>.

#include <allan/model_spec.hpp>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <type_traits>
#include <variant>

namespace allan {

namespace detail::model_spec {

std::string format_double(double v) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
#else  // pre-C++17 libraries: 17 significant digits also read back exactly (in the "C" locale)
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
#endif
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool read_double(const char* first, const char* last, double& value, bool& range) {
    range = false;
    if (first != last && *first == '+') {
        ++first;
        if (first != last && (*first == '+' || *first == '-')) return false;
    }
    if (first == last) return false;
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    const auto r = std::from_chars(first, last, value, std::chars_format::general);
    if (r.ec == std::errc::result_out_of_range && r.ptr == last) {
        range = true;
        return true;
    }
    return r.ec == std::errc() && r.ptr == last;
#else
    for (const char* p = first; p != last; ++p)  // strtod would also take hexadecimal
        if (*p == 'x' || *p == 'X') return false;
    const std::string text(first, last);
    char* end = nullptr;
    errno = 0;
    value = std::strtod(text.c_str(), &end);
    range = errno == ERANGE && (value == 0 || std::isinf(value));
    return end == text.c_str() + text.size();
#endif
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool is_word(char c) { return is_alpha(c) || is_digit(c); }

bool equal_ignoring_case(const std::string& a, const char* b) {
    std::size_t i = 0;
    for (; i < a.size() && b[i] != '\0'; ++i) {
        auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
        if (lower(a[i]) != lower(b[i])) return false;
    }
    return i == a.size() && b[i] == '\0';
}

}  // namespace detail::model_spec

Model parse_model(const std::string& spec) { return detail::model_spec::SpecParser(spec).parse(); }

std::string to_string(const Term& term) {
    std::string s = term_name(term) + "(";
    bool first = true;
    for (const ConstParameterRef& p : parameters(term)) {
        if (p.info->optional && detail::model_spec::same_bits(*p.value, p.info->default_value)) continue;
        s += std::string(first ? "" : ", ") + p.name + "=" + detail::model_spec::format_double(*p.value);
        first = false;
    }
    return s + ")";
}

std::string to_string(const Model& model) {
    std::string s;
    for (const Term& t : model.terms) s += (s.empty() ? "" : " + ") + to_string(t);
    return s;
}

std::string format_shortest(double v) { return detail::model_spec::format_double(v); }

}  // namespace allan
