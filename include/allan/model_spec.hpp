#pragma once
/// @file
/// The text form of a noise model, the SPEC of the `allan` command (docs/design.md §4): terms joined by `+`,
///
///     white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3) + gm(tc=1240, sigma=9.3e-3)
///
/// (the paper's Table 3, U axis, in metres). parse_model reads it, to_string writes it back exactly.
///
/// Grammar (`ws` is any run of the C-locale space characters: blank, tab, newline, carriage return, form
/// feed and vertical tab; allowed between any two tokens and at both ends, never inside a name or a number):
///
///     spec  = ws term { ws "+" ws term } ws
///     term  = name ws "(" ws [ arg { ws "," ws arg } ] ws ")"
///     arg   = value | param ws "=" ws value
///
/// | term      | parameters (in positional order) | model type     | accepted values         |
/// |-----------|----------------------------------|----------------|-------------------------|
/// | `white`   | `N` [u/√Hz]                      | WhiteNoise     | N >= 0                  |
/// | `flicker` | `B` [u]                          | FlickerNoise   | B >= 0                  |
/// | `rw`      | `K` [u·√Hz]                      | RandomWalk     | K >= 0                  |
/// | `gm`      | `tc` [s], `sigma` [u]            | GaussMarkov    | tc > 0, sigma >= 0      |
/// | `quant`   | `Q` [u·s]                        | Quantization   | Q >= 0                  |
/// | `ramp`    | `R` [u/s]                        | RateRamp       | any sign (the drift's)  |
/// | `sine`    | `A` [u], `f` [Hz]                | Sinusoid       | A >= 0, f > 0           |
/// | `gm2`     | `sigma` [u], `w0` [rad/s], `zeta`| SecondOrderGaussMarkov | sigma >= 0, w0 > 0, 0 < zeta < 1 |
///
/// The table is term_traits.hpp's (TermTraits<T>::parameters); `zeta` may be left out (default 1/√2, and
/// to_string leaves it out when it has that value).
/// - Names of terms and parameters are case-sensitive (an error message suggests the right case).
/// - Every parameter is given exactly once, by name in any order, or by position in the order of the
///   table (`gm(175.4, 9.1e-3)`); positional values come first, as in Python: `gm(175.4, sigma=9.1e-3)`
///   is accepted, `gm(tc=175.4, 9.1e-3)` is not.
/// - A value is a decimal floating-point literal as C writes it (`1`, `-2.5`, `.5`, `1.`, `3.9e-3`,
///   `+4E+2`), read exactly by std::from_chars (no locale); it must be finite and representable: `inf`,
///   `nan`, hexadecimal, `1e400` and `1e-400` (overflow, underflow to zero) are errors. Subnormals are kept.
///   Coefficients may be zero (a fitted term that vanished); a sign that has no meaning is rejected.
/// - Errors throw model_spec_error (an allan::invalid_argument), one line:
///   `model spec "gm(tc 5, sigma=2)": column 7: expected '=' after 'tc', got '5'`; the 1-based column
///   (counted in bytes) is that of the offending character, which the message also quotes.

#include <allan/error.hpp>
#include <allan/models.hpp>
#include <allan/term_traits.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>

namespace allan {

/// A model SPEC that cannot be read: what is wrong, and the 1-based column (in bytes) where it is.
class model_spec_error : public invalid_argument {
public:
    model_spec_error(std::string spec, std::size_t column, const std::string& what)
        : invalid_argument(format(spec, column, what)), spec_(std::move(spec)), column_(column) {}

    const std::string& spec() const noexcept { return spec_; }
    std::size_t column() const noexcept { return column_; }

private:
    static std::string format(const std::string& spec, std::size_t column, const std::string& what) {
        std::string quoted;  // control characters escaped, so the message stays on one line
        for (char c : spec) {
            const auto u = static_cast<unsigned char>(c);
            if (c == '"' || c == '\\') {
                quoted += '\\';
                quoted += c;
            } else if (u < 0x20 || u == 0x7f) {
                char hex[8];
                std::snprintf(hex, sizeof hex, "\\x%02x", u);
                quoted += hex;
            } else {
                quoted += c;
            }
        }
        return "model spec \"" + quoted + "\": column " + std::to_string(column) + ": " + what;
    }

    std::string spec_;
    std::size_t column_;
};

namespace detail::model_spec {

/// The term types of the grammar: Term's alternatives with their names and parameters (term_traits.hpp).
using TermForm = TermInfo;

/// "quant, white, flicker, rw, ramp, gm, sine or gm2": the term names, for messages.
inline const std::string& term_list() {
    static const std::string list = [] {
        std::string s;
        const auto& all = term_catalogue();
        for (std::size_t i = 0; i < all.size(); ++i) s += std::string(i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + all[i].name;
        return s;
    }();
    return list;
}

/// The shortest decimal text that reads back to exactly `v` (std::to_chars; locale-free).
std::string format_double(double v);

bool same_bits(double a, double b);

/// Reads all of [first, last) as a decimal double; false if it is not one number. Sets `range` when the
/// number overflows or underflows to zero.
bool read_double(const char* first, const char* last, double& value, bool& range);

bool is_space(char c);
bool is_alpha(char c);
bool is_digit(char c);
bool is_word(char c);

bool equal_ignoring_case(const std::string& a, const char* b);

/// Recursive-descent reader of one SPEC; every failure names the column of the offending character.
class SpecParser {
public:
    explicit SpecParser(const std::string& spec) : s_(spec) {}

    Model parse() {
        Model model;
        skip_ws();
        if (at_end()) fail(pos_, "empty model spec: expected a term such as white(N=...)");
        for (;;) {
            model.terms.push_back(term());
            skip_ws();
            if (at_end()) return model;
            if (s_[pos_] == ')') fail(pos_, "unmatched ')'");
            if (s_[pos_] != '+') fail(pos_, "expected '+' or the end of the spec after a term, got " + got(pos_));
            ++pos_;
            skip_ws();
            if (at_end()) fail(pos_, "expected a term after '+', got the end of the spec");
        }
    }

private:
    [[noreturn]] void fail(std::size_t at, const std::string& what) const { throw model_spec_error(s_, at + 1, what); }

    bool at_end() const { return pos_ >= s_.size(); }
    void skip_ws() {
        while (!at_end() && is_space(s_[pos_])) ++pos_;
    }

    std::size_t word_end(std::size_t at) const {
        while (at < s_.size() && is_word(s_[at])) ++at;
        return at;
    }

    /// End of the number-like token at `at`: a sign, then letters, digits and dots, with a sign allowed
    /// right after an exponent letter.
    std::size_t number_end(std::size_t at) const {
        if (at < s_.size() && (s_[at] == '+' || s_[at] == '-')) ++at;
        while (at < s_.size()) {
            const char c = s_[at];
            if (is_word(c) || c == '.') {
                ++at;
            } else if ((c == '+' || c == '-') && (s_[at - 1] == 'e' || s_[at - 1] == 'E')) {
                ++at;
            } else {
                break;
            }
        }
        return at;
    }

    /// The token at `at`, quoted, for "got ..." in a message.
    std::string got(std::size_t at) const {
        if (at >= s_.size()) return "the end of the spec";
        const char c = s_[at];
        std::size_t end = at + 1;
        if (is_alpha(c)) end = word_end(at);
        else if (is_digit(c) || c == '.' || c == '+' || c == '-') end = std::max(end, number_end(at));
        const auto u = static_cast<unsigned char>(c);
        if (end == at + 1 && (u < 0x20 || u >= 0x7f)) {
            char hex[16];
            std::snprintf(hex, sizeof hex, "byte 0x%02x", u);
            return hex;
        }
        return "'" + s_.substr(at, end - at) + "'";
    }

    Term term() {
        const std::size_t start = pos_;
        if (at_end() || !is_alpha(s_[pos_])) fail(pos_, "expected a term (" + term_list() + "), got " + got(pos_));
        pos_ = word_end(pos_);
        const std::string name = s_.substr(start, pos_ - start);
        const TermForm* form = nullptr;
        std::size_t type = 0;
        for (std::size_t i = 0; i < term_catalogue().size(); ++i)
            if (name == term_catalogue()[i].name) form = &term_catalogue()[i], type = i;
        if (form == nullptr) {
            std::string hint;
            for (const TermForm& f : term_catalogue())
                if (equal_ignoring_case(name, f.name)) hint = std::string(" (names are case-sensitive: '") + f.name + "')";
            fail(start, "unknown term '" + name + "'" + (hint.empty() ? " (expected " + term_list() + ")" : hint));
        }
        skip_ws();
        if (at_end() || s_[pos_] != '(') fail(pos_, "expected '(' after '" + name + "', got " + got(pos_));
        const std::size_t open = pos_++;

        double values[max_term_parameters] = {};
        bool given[max_term_parameters] = {};
        std::size_t positional = 0;
        bool named_seen = false;
        skip_ws();
        if (!at_end() && s_[pos_] != ')') {
            for (;;) {
                argument(*form, values, given, positional, named_seen);
                skip_ws();
                if (at_end())
                    fail(pos_, "expected ',' or ')' to close '" + name + "(' of column " + std::to_string(open + 1) +
                                   ", got the end of the spec");
                if (s_[pos_] == ')') break;
                if (s_[pos_] != ',') fail(pos_, "expected ',' or ')' after a value of " + name + ", got " + got(pos_));
                ++pos_;
                skip_ws();
                if (at_end() || s_[pos_] == ')') fail(pos_, "expected a value after ',', got " + got(pos_));
            }
        }
        for (std::size_t k = 0; k < form->arity; ++k) {
            if (given[k]) continue;
            if (!form->params[k].optional) fail(pos_, name + " is missing its parameter '" + form->params[k].name + "'");
            values[k] = form->params[k].default_value;
        }
        ++pos_;  // the ')'
        return make_term(type, values);
    }

    std::string parameter_list(const TermForm& form) const {
        std::string list;
        for (std::size_t k = 0; k < form.arity; ++k) list += std::string(k ? ", " : "") + form.params[k].name;
        return list;
    }

    void argument(const TermForm& form, double* values, bool* given, std::size_t& positional, bool& named_seen) {
        const std::size_t start = pos_;
        if (is_alpha(s_[pos_])) {
            const std::size_t end = word_end(pos_);
            const std::string word = s_.substr(start, end - start);
            std::size_t after = end;
            while (after < s_.size() && is_space(s_[after])) ++after;
            std::size_t k = form.arity;
            for (std::size_t j = 0; j < form.arity; ++j)
                if (word == form.params[j].name) k = j;
            if (after < s_.size() && s_[after] == '=') {
                if (k == form.arity) {
                    std::string hint;
                    for (std::size_t j = 0; j < form.arity; ++j)
                        if (equal_ignoring_case(word, form.params[j].name))
                            hint = std::string("; names are case-sensitive: '") + form.params[j].name + "'";
                    fail(start, "unknown parameter '" + word + "' of " + form.name + " (expected " + parameter_list(form) +
                                    hint + ")");
                }
                if (given[k]) fail(start, std::string("duplicate parameter '") + form.params[k].name + "' of " + form.name);
                pos_ = after + 1;
                skip_ws();
                values[k] = value(form, k);
                given[k] = true;
                named_seen = true;
                return;
            }
            if (k < form.arity) fail(after, "expected '=' after '" + word + "', got " + got(after));
            const bool non_finite_word = equal_ignoring_case(word, "inf") || equal_ignoring_case(word, "infinity") ||
                                         equal_ignoring_case(word, "nan");
            if (!non_finite_word)
                fail(start, "expected a number or name=value in " + std::string(form.name) + "(" + parameter_list(form) +
                                "), got '" + word + "'");
        }
        const char c = s_[pos_];
        if (!is_alpha(c) && !is_digit(c) && c != '.' && c != '+' && c != '-')
            fail(start, "expected a number or name=value in " + std::string(form.name) + "(" + parameter_list(form) +
                            "), got " + got(start));
        if (named_seen) fail(start, std::string("positional value after a named parameter of ") + form.name);
        if (positional >= form.arity)
            fail(start, std::string("too many values for ") + form.name + " (it takes " + parameter_list(form) + ")");
        const std::size_t k = positional++;
        values[k] = value(form, k);
        given[k] = true;
    }

    /// The number at pos_, as the value of parameter k of `form`.
    double value(const TermForm& form, std::size_t k) {
        const std::size_t start = pos_;
        const ParameterInfo& param = form.params[k];
        const std::size_t end = number_end(pos_);
        const std::string what = std::string(param.name) + " of " + form.name;
        if (end == start) fail(start, "expected a number for " + what + ", got " + got(start));
        const std::string text = s_.substr(start, end - start);
        double v = 0;
        bool range = false;
        if (!read_double(s_.data() + start, s_.data() + end, v, range))
            fail(start, "bad number '" + text + "' for " + what);
        if (range) fail(start, "number '" + text + "' for " + what + " is outside the range of double");
        if (!std::isfinite(v)) fail(start, what + " must be finite, got '" + text + "'");
        if (!satisfies(param.spec_bound, v)) fail(start, what + " must be " + bound_text(param.spec_bound) + ", got '" + text + "'");
        pos_ = end;
        return v;
    }

    const std::string& s_;
    std::size_t pos_ = 0;
};

}  // namespace detail::model_spec

/// Reads a model SPEC (grammar in this file's header). Throws model_spec_error, an invalid_argument,
/// naming the column of the first error: empty spec, unknown term or parameter, missing or duplicate
/// parameter, bad, non-finite or out-of-range number, a value of the wrong sign, a missing '+' between
/// terms, trailing text, unbalanced parentheses.
Model parse_model(const std::string& spec);

/// Canonical SPEC of one term, every parameter named (an optional one only where it differs from its
/// default: `gm2(sigma=30, w0=0.012)`), values in the shortest decimal form that reads back exactly (as exact
/// as %.17g, shorter): `gm(tc=175.4, sigma=0.0091)`.
std::string to_string(const Term& term);

/// Canonical SPEC of a model, terms in their order joined by " + ". For every model parse_model accepts,
/// parse_model(to_string(m)) reproduces m bit for bit. A model with no terms gives "" (which parse_model
/// rejects); values parse_model would reject (NaN, a negative tc) are printed as they are.
std::string to_string(const Model& model);

/// The shortest decimal text that reads back to exactly `v`, as to_string(Model) writes a SPEC's numbers
/// (std::to_chars: locale-free).
std::string format_shortest(double v);

}  // namespace allan
