// Definitions of <allan/term_traits.hpp>.

#include <allan/term_traits.hpp>

#include <utility>

namespace allan {

std::string unit_text(const char* unit, const std::string& data_unit) {
    const std::string s = unit;
    if (!s.empty() && s[0] == 'u' && (s.size() == 1 || s[1] == '/' || s[1] == '*')) return data_unit + s.substr(1);
    return s;
}

std::vector<ParameterRef> parameters(Term& term) {
    return std::visit([](auto& t) { return parameters(t); }, term);
}

std::vector<ConstParameterRef> parameters(const Term& term) {
    return std::visit([](const auto& t) { return parameters(t); }, term);
}

Term make_term(std::size_t index, const double* values) { return detail::term_traits::term_makers.at(index)(values); }

}  // namespace allan
