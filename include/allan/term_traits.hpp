// The term types come first: models.hpp defines them and then includes this file, so that whichever of the
// two a user includes first, the traits below see complete types (hence a classic guard after the include).
#include <allan/models.hpp>

#ifndef ALLAN_TERM_TRAITS_HPP
#define ALLAN_TERM_TRAITS_HPP
/// @file
/// The facts of each noise term, held once (as Sophus and manif hold a group's facts in one traits struct):
/// its SPEC name and, in positional order, each parameter's SPEC name, unit, member, role, admissible
/// values and whether a fit adjusts it. models.hpp (checks, names, scaling), model_spec.hpp (grammar),
/// simulate.hpp (checks), kalman.hpp (state descriptions) and the command's tables read them from here,
/// so a new term is described in one place.
///
///     TermTraits<GaussMarkov>::name                  "gm"
///     TermTraits<GaussMarkov>::parameters[0].info    {"tc", "s", correlation_time, positive, ...}
///     parameters(term)                              runtime view: name, unit, value pointer, role, bound, fitted
///     term_info(term) / term_info(variant index)     the same facts without values (parsers, tables)
///
/// Units are written relative to the data unit `u` (docs/design.md §2): "u", "u/sqrt(Hz)", "u*sqrt(Hz)", "u*s",
/// "u/s", or free of it: "s", "Hz", "rad/s", "" (dimensionless). unit_text() puts the data unit's name in.

#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace allan {

/// What a parameter is to the term (the fit bounds correlation times and solves for amplitudes).
enum class ParameterRole {
    amplitude,          ///< the term's variance scales with its square (N, B, K, Q, R, σ, A)
    correlation_time,   ///< a time constant [s] (gm tc)
    angular_frequency,  ///< [rad/s] (gm2 ω₀)
    frequency,          ///< [Hz] (sine f)
    shape,              ///< dimensionless (gm2 ζ)
};

/// The values a parameter may take (every one must also be finite).
enum class ParameterBound {
    positive,            ///< > 0
    non_negative,        ///< >= 0
    any,                 ///< any sign
    open_unit_interval,  ///< in (0, 1)
};

/// One parameter's facts, without its value.
struct ParameterInfo {
    const char* name = "";                              ///< SPEC name ("tc", "sigma", "f", ...)
    const char* unit = "";                              ///< relative to the data unit u (file comment)
    ParameterRole role = ParameterRole::amplitude;
    ParameterBound bound = ParameterBound::any;         ///< what every function of the library accepts
    ParameterBound spec_bound = ParameterBound::any;    ///< what a SPEC accepts (stricter only where a sign or a
                                                        ///< zero the models tolerate has no meaning: sine A, f)
    bool fitted = false;                                ///< whether a fit adjusts it
    bool optional = false;                              ///< may be left out of a SPEC (then default_value)
    double default_value = 0;
};

/// A parameter's facts and where it lives in the term type T.
template <class T>
struct ParameterTraits {
    ParameterInfo info;
    double T::*member = nullptr;
};

namespace detail::term_traits {

template <class T>
constexpr ParameterTraits<T> parameter(const char* name, const char* unit, double T::*member, ParameterRole role,
                                       ParameterBound bound, bool fitted) {
    return {{name, unit, role, bound, bound, fitted, false, 0.0}, member};
}

template <class T>
constexpr ParameterTraits<T> with_spec_bound(ParameterTraits<T> p, ParameterBound spec_bound) {
    p.info.spec_bound = spec_bound;
    return p;
}

template <class T>
constexpr ParameterTraits<T> with_default(ParameterTraits<T> p, double value) {
    p.info.optional = true;
    p.info.default_value = value;
    return p;
}

}  // namespace detail::term_traits

/// Specialised for every alternative of Term: `name` (the SPEC name) and `parameters` (positional order).
template <class T>
struct TermTraits;

template <>
struct TermTraits<Quantization> {
    static constexpr const char* name = "quant";
    static constexpr std::array<ParameterTraits<Quantization>, 1> parameters = {
        detail::term_traits::parameter("Q", "u*s", &Quantization::Q, ParameterRole::amplitude, ParameterBound::non_negative, true)};
};

template <>
struct TermTraits<WhiteNoise> {
    static constexpr const char* name = "white";
    static constexpr std::array<ParameterTraits<WhiteNoise>, 1> parameters = {
        detail::term_traits::parameter("N", "u/sqrt(Hz)", &WhiteNoise::N, ParameterRole::amplitude, ParameterBound::non_negative, true)};
};

template <>
struct TermTraits<FlickerNoise> {
    static constexpr const char* name = "flicker";
    static constexpr std::array<ParameterTraits<FlickerNoise>, 1> parameters = {
        detail::term_traits::parameter("B", "u", &FlickerNoise::B, ParameterRole::amplitude, ParameterBound::non_negative, true)};
};

template <>
struct TermTraits<RandomWalk> {
    static constexpr const char* name = "rw";
    static constexpr std::array<ParameterTraits<RandomWalk>, 1> parameters = {
        detail::term_traits::parameter("K", "u*sqrt(Hz)", &RandomWalk::K, ParameterRole::amplitude, ParameterBound::non_negative, true)};
};

/// The drift's sign is kept (any sign); an Allan curve sees only |R|, which is what a fit adjusts.
template <>
struct TermTraits<RateRamp> {
    static constexpr const char* name = "ramp";
    static constexpr std::array<ParameterTraits<RateRamp>, 1> parameters = {
        detail::term_traits::parameter("R", "u/s", &RateRamp::R, ParameterRole::amplitude, ParameterBound::any, true)};
};

template <>
struct TermTraits<GaussMarkov> {
    static constexpr const char* name = "gm";
    static constexpr std::array<ParameterTraits<GaussMarkov>, 2> parameters = {
        detail::term_traits::parameter("tc", "s", &GaussMarkov::tc, ParameterRole::correlation_time, ParameterBound::positive, true),
        detail::term_traits::parameter("sigma", "u", &GaussMarkov::sigma, ParameterRole::amplitude, ParameterBound::non_negative, true)};
};

/// Not fitted (its curve has zeros a fit cannot follow). The models accept any A (its sign is a phase) and
/// f0 = 0 (a random constant); a SPEC asks for A >= 0 and f > 0.
template <>
struct TermTraits<Sinusoid> {
    static constexpr const char* name = "sine";
    static constexpr std::array<ParameterTraits<Sinusoid>, 2> parameters = {
        detail::term_traits::with_spec_bound(
            detail::term_traits::parameter("A", "u", &Sinusoid::A, ParameterRole::amplitude, ParameterBound::any, false),
            ParameterBound::non_negative),
        detail::term_traits::with_spec_bound(
            detail::term_traits::parameter("f", "Hz", &Sinusoid::f0, ParameterRole::frequency, ParameterBound::non_negative, false),
            ParameterBound::positive)};
};

/// ζ is held by a fit (the Allan curve hardly tells ζ from ω₀ and σ); it may be left out of a SPEC.
template <>
struct TermTraits<SecondOrderGaussMarkov> {
    static constexpr const char* name = "gm2";
    static constexpr std::array<ParameterTraits<SecondOrderGaussMarkov>, 3> parameters = {
        detail::term_traits::parameter("sigma", "u", &SecondOrderGaussMarkov::sigma, ParameterRole::amplitude,
                                       ParameterBound::non_negative, true),
        detail::term_traits::parameter("w0", "rad/s", &SecondOrderGaussMarkov::w0, ParameterRole::angular_frequency,
                                       ParameterBound::positive, true),
        detail::term_traits::with_default(
            detail::term_traits::parameter("zeta", "", &SecondOrderGaussMarkov::zeta, ParameterRole::shape,
                                           ParameterBound::open_unit_interval, false),
            SecondOrderGaussMarkov::default_zeta)};
};

/// Whether T is one of the alternatives of Term.
template <class T, class V = Term>
struct is_term;
template <class T, class... Ts>
struct is_term<T, std::variant<Ts...>> : std::bool_constant<(std::is_same_v<T, Ts> || ...)> {};
template <class T>
inline constexpr bool is_term_v = is_term<std::decay_t<T>>::value;

/// Whether v (finite) satisfies the bound.
constexpr bool satisfies(ParameterBound bound, double v) {
    switch (bound) {
        case ParameterBound::positive: return v > 0;
        case ParameterBound::non_negative: return v >= 0;
        case ParameterBound::open_unit_interval: return v > 0 && v < 1;
        case ParameterBound::any: break;
    }
    return true;
}

/// The rule of a bound for a message: "> 0", ">= 0", "" (any), "in (0, 1) (...)".
inline const char* bound_text(ParameterBound bound) {
    switch (bound) {
        case ParameterBound::positive: return "> 0";
        case ParameterBound::non_negative: return ">= 0";
        case ParameterBound::open_unit_interval:
            return "in (0, 1) (underdamped; a damping ratio >= 1 is a sum of first-order GMs: write gm terms)";
        case ParameterBound::any: break;
    }
    return "";
}

/// A unit of ParameterInfo with the data unit's name put in for `u`: ("u/sqrt(Hz)", "m") → "m/sqrt(Hz)".
std::string unit_text(const char* unit, const std::string& data_unit);

// ---------------------------------------------------------------------------------------------------------
// Runtime views.

/// A parameter of a term object: its facts and a pointer to its value (Value = double or const double).
template <class Value>
struct BasicParameterRef {
    const char* name;            ///< SPEC name
    const char* unit;            ///< relative to u (unit_text())
    Value* value;                ///< into the term
    ParameterRole role;
    ParameterBound bound;        ///< what the library accepts
    bool fitted;                 ///< whether a fit adjusts it
    const ParameterInfo* info;   ///< every fact (SPEC bound, default)
};
using ParameterRef = BasicParameterRef<double>;
using ConstParameterRef = BasicParameterRef<const double>;

/// The parameters of a term, in positional order, pointing into it.
template <class T, class = std::enable_if_t<is_term_v<T>>>
std::vector<ParameterRef> parameters(T& term) {
    std::vector<ParameterRef> out;
    for (const auto& p : TermTraits<T>::parameters)
        out.push_back({p.info.name, p.info.unit, &(term.*(p.member)), p.info.role, p.info.bound, p.info.fitted, &p.info});
    return out;
}
template <class T, class = std::enable_if_t<is_term_v<T>>>
std::vector<ConstParameterRef> parameters(const T& term) {
    std::vector<ConstParameterRef> out;
    for (const auto& p : TermTraits<T>::parameters)
        out.push_back({p.info.name, p.info.unit, &(term.*(p.member)), p.info.role, p.info.bound, p.info.fitted, &p.info});
    return out;
}
/// The same for the variant. The pointers point into `term`: no view of a temporary.
std::vector<ParameterRef> parameters(Term& term);
std::vector<ConstParameterRef> parameters(const Term& term);
template <class T>
void parameters(const T&&) = delete;

/// A term type's facts without values: its name and parameters in positional order.
inline constexpr std::size_t max_term_parameters = 3;
struct TermInfo {
    const char* name = "";
    std::size_t arity = 0;
    std::array<ParameterInfo, max_term_parameters> params{};
};

namespace detail::term_traits {

template <class T>
constexpr TermInfo info_of() {
    static_assert(TermTraits<T>::parameters.size() <= max_term_parameters, "raise max_term_parameters");
    TermInfo t;
    t.name = TermTraits<T>::name;
    t.arity = TermTraits<T>::parameters.size();
    for (std::size_t k = 0; k < t.arity; ++k) t.params[k] = TermTraits<T>::parameters[k].info;
    return t;
}

template <class T>
Term make(const double* values) {
    T t{};
    std::size_t k = 0;
    for (const auto& p : TermTraits<T>::parameters) t.*(p.member) = values[k++];
    return t;
}

template <std::size_t... I>
constexpr std::array<TermInfo, sizeof...(I)> catalogue(std::index_sequence<I...>) {
    return {{info_of<std::variant_alternative_t<I, Term>>()...}};
}

template <std::size_t... I>
constexpr std::array<Term (*)(const double*), sizeof...(I)> makers(std::index_sequence<I...>) {
    return {{&make<std::variant_alternative_t<I, Term>>...}};
}

inline constexpr auto term_catalogue = catalogue(std::make_index_sequence<std::variant_size_v<Term>>{});
inline constexpr auto term_makers = makers(std::make_index_sequence<std::variant_size_v<Term>>{});

}  // namespace detail::term_traits

/// Facts of every term type, in the order of Term's alternatives.
inline constexpr const std::array<TermInfo, std::variant_size_v<Term>>& term_catalogue() {
    return detail::term_traits::term_catalogue;
}
/// Facts of the term type at `index` of Term (< std::variant_size_v<Term>).
inline const TermInfo& term_info(std::size_t index) { return detail::term_traits::term_catalogue.at(index); }
inline const TermInfo& term_info(const Term& term) { return term_info(term.index()); }

/// The term of type `index` with its parameters set from `values`, in positional order (not checked).
Term make_term(std::size_t index, const double* values);

}  // namespace allan

#endif  // ALLAN_TERM_TRAITS_HPP
