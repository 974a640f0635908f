// Definitions of <allan/models.hpp>.

#include <allan/models.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

namespace allan {

namespace detail::models {

std::string number(double x) {
    std::ostringstream os;
    os.precision(9);
    os << x;
    return os.str();
}

void throw_bad_value(const char* where, const char* name, const char* rule, double x,
                                         const char* unit) {
    throw_invalid_argument(std::string(where) + ": " + name + " must be " + rule + ", got " + number(x) + unit);
}

void require_positive(double x, const char* where, const char* name, const char* unit) {
    if (!(std::isfinite(x) && x > 0)) throw_bad_value(where, name, "finite and > 0", x, unit);
}

void require_nonnegative(double x, const char* where, const char* name, const char* unit) {
    if (!(std::isfinite(x) && x >= 0)) throw_bad_value(where, name, "finite and >= 0", x, unit);
}

void check_tau(double tau, const char* where) { require_positive(tau, where, "tau", " s"); }

void check_frequency(double f, const char* where) { require_positive(f, where, "f", " Hz"); }

void check_cluster(std::int64_t m, double tau0, const char* where) {
    if (m < 1) throw_invalid_argument(std::string(where) + ": the cluster size m must be >= 1, got " + std::to_string(m));
    require_positive(tau0, where, "tau0", " s");
}

void throw_bad_parameter(const char* prefix, const char* term, const ParameterInfo& p, double x) {
    const std::string rule = p.bound == ParameterBound::any ? "finite" : std::string("finite and ") + bound_text(p.bound);
    throw_invalid_argument(std::string(prefix) + term + ": " + p.name + " must be " + rule + ", got " + number(x) +
                           (*p.unit ? std::string(" ") + p.unit : std::string()));
}

double sin_pi(double t) {
    const double r = t - std::nearbyint(t);
    return std::sin(pi * r);
}

double expm1_of(double z) { return std::expm1(z); }

std::complex<double> expm1_of(std::complex<double> z) {
    const double s = std::sin(0.5 * z.imag());
    return {std::expm1(z.real()) * std::cos(z.imag()) - 2.0 * s * s, std::exp(z.real()) * std::sin(z.imag())};
}

double gm2_series_factor(int k, double theta) {
    const double phi = static_cast<double>(k - 1) * theta;
    switch (k % 4) {
        case 0: return std::cos(phi);
        case 1: return std::sin(phi);
        case 2: return -std::cos(phi);
        default: return -std::sin(phi);
    }
}

Gm2Form gm2_form(const SecondOrderGaussMarkov& t) {
    const double c = std::sqrt((1.0 - t.zeta) * (1.0 + t.zeta));
    return {std::asin(t.zeta), c, {t.zeta * t.w0, -t.w0 * c}, {1.0, -t.zeta / c}};
}

double gm2_shape_series(double u, const Gm2Form& g) {
    double p1 = u / 6.0, p2 = 8.0 * u / 6.0;  // u^k/(k+2)! and 2^{k+2}u^k/(k+2)! at k = 1
    double sum = 0, sign = 1;
    for (int k = 1; k < 60; ++k) {
        sum += sign * (p2 - 4.0 * p1) * gm2_series_factor(k, g.theta);
        if (k > 2 && (p2 + 4.0 * p1) <= 1e-17 * std::abs(sum)) break;
        p1 *= u / (k + 3);
        p2 *= 2.0 * u / (k + 3);
        sign = -sign;
    }
    return sum / g.cos_theta;
}

double gm2_discrete_shape(std::int64_t m, double tau0, const Gm2Form& g) {
    const std::complex<double> x = g.lambda * tau0;
    const double md = static_cast<double>(m);
    if ((2.0 * md + 1.0) * std::abs(x) >= 1.0) return (g.weight * gm_discrete_shape(m, x)).real();
    const double k3 = md + 1.0, k4 = 2.0 * md + 1.0, alpha_m2 = md * (2.0 * md * md + 1.0) / 3.0;
    // gm_discrete_shape's series from n = 4: terms k^n·x^{n−2}/n!, k = 1, 2, m+1, 2m+1.
    const std::complex<double> x2 = x * x / 24.0;
    std::complex<double> p1 = x2, p2 = 16.0 * x2, p3 = k3 * k3 * k3 * k3 * x2, p4 = k4 * k4 * k4 * k4 * x2, sum = 0;
    double sign = 1;
    for (int n = 4; n < 80; ++n) {
        const std::complex<double> term = sign * (-3.0 * p1 - md * p2 + 4.0 * p3 - p4);
        sum += term;
        if (std::abs(term) <= 1e-17 * std::abs(sum)) break;
        const std::complex<double> step = x / static_cast<double>(n + 1);
        p1 *= step;
        p2 *= 2.0 * step;
        p3 *= k3 * step;
        p4 *= k4 * step;
        sign = -sign;
    }
    std::complex<double> r_minus_1 = 0, power = 1.0;  // Σ_{i≥1} (−x)^i/(i+1)!
    for (int i = 1; i < 40; ++i) {
        power *= -x / static_cast<double>(i + 1);
        r_minus_1 += power;
        if (std::abs(power) <= 1e-17 * std::abs(r_minus_1)) break;
    }
    const std::complex<double> r = 1.0 + r_minus_1;
    const std::complex<double> e = (sum - alpha_m2 * x * r_minus_1 * (r + 1.0)) / (md * md * r * r);
    return (g.weight * e).real();
}

double gm2_one_minus_correlation(double u, const SecondOrderGaussMarkov& t, const Gm2Form& g) {
    if (u >= 1.0) {
        const double b = u * g.cos_theta;
        return 1.0 - std::exp(-t.zeta * u) * (std::cos(b) + t.zeta / g.cos_theta * std::sin(b));
    }
    double sum = 0, power = u;  // u^k/k!
    for (int k = 2; k < 40; ++k) {
        power *= u / k;
        sum += (k % 2 ? power : -power) * gm2_series_factor(k, g.theta);
        if (k > 2 && power <= 1e-17 * std::abs(sum)) break;
    }
    return sum / g.cos_theta;
}

Gm2Step gm2_step(const SecondOrderGaussMarkov& t, double dt) {
    const double c = std::sqrt((1.0 - t.zeta) * (1.0 + t.zeta)), wd = t.w0 * c, a = t.zeta * t.w0;
    const double e = std::exp(-a * dt), co = std::cos(wd * dt), si = std::sin(wd * dt);
    Gm2Step s{};
    s.phi[0][0] = e * (co + a / wd * si);
    s.phi[0][1] = e * si / wd;
    s.phi[1][0] = -t.w0 * t.w0 * e * si / wd;
    s.phi[1][1] = e * (co - a / wd * si);
    const double var = t.sigma * t.sigma, q = t.q(), u = t.w0 * dt, w2 = t.w0 * t.w0;
    s.qd12 = 0.5 * q * s.phi[0][1] * s.phi[0][1];
    if (u >= 1.0) {
        s.qd11 = var * (1.0 - s.phi[0][0] * s.phi[0][0] - w2 * s.phi[0][1] * s.phi[0][1]);
        s.qd22 = var * (w2 - s.phi[1][0] * s.phi[1][0] - w2 * s.phi[1][1] * s.phi[1][1]);
        return s;
    }
    // ω₀g(s) = Σ_k δ_k v^k/k!, v = ω₀s, δ_0 = 0, δ_1 = 1, δ_{k+2} = −2ζδ_{k+1} − δ_k; g' = Σ_k δ_{k+1} v^k/k!.
    constexpr int K = 40;
    double g[K], gp[K], delta[K + 1], factorial = 1;
    delta[0] = 0;
    delta[1] = 1;
    for (int k = 0; k + 2 <= K; ++k) delta[k + 2] = -2.0 * t.zeta * delta[k + 1] - delta[k];
    for (int k = 0; k < K; ++k) {
        if (k > 0) factorial *= k;
        g[k] = delta[k] / factorial;
        gp[k] = delta[k + 1] / factorial;
    }
    // ∫₀^u (Σ g_k v^k)² dv = Σ_n (Σ_{j+k=n} g_j g_k)·u^{n+1}/(n+1), and the same for g'.
    double s11 = 0, s22 = 0, power = u;
    for (int n = 0; n < K; ++n) {
        double c11 = 0, c22 = 0;
        for (int j = 0; j <= n; ++j) {
            c11 += g[j] * g[n - j];
            c22 += gp[j] * gp[n - j];
        }
        s11 += c11 * power / (n + 1);
        s22 += c22 * power / (n + 1);
        power *= u;
    }
    s.qd11 = q / (w2 * t.w0) * s11;  // q∫g² ds = (q/ω₀³)∫(ω₀g)² dv
    s.qd22 = q / t.w0 * s22;
    return s;
}

}  // namespace detail::models

double avar(const Quantization& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    return 3.0 * t.Q * t.Q / (tau * tau);
}

double avar(const WhiteNoise& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    return t.N * t.N / tau;
}

double avar(const FlickerNoise& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    return 2.0 * t.B * t.B * detail::ln2 / detail::pi;
}

double avar(const RandomWalk& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    return t.K * t.K * tau / 3.0;
}

double avar(const RateRamp& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    return t.R * t.R * tau * tau / 2.0;
}

double avar(const GaussMarkov& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    return t.sigma * t.sigma * detail::models::gm_shape(tau / t.tc);
}

double avar(const SecondOrderGaussMarkov& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    const auto g = detail::models::gm2_form(t);
    const double u = t.w0 * tau;
    const double shape = u < 1.0 ? detail::models::gm2_shape_series(u, g)
                                 : (g.weight * detail::models::gm_shape(g.lambda * tau)).real();
    return t.sigma * t.sigma * shape;
}

double avar(const Sinusoid& t, double tau) {
    detail::models::check(t);
    detail::models::check_tau(tau, "avar");
    if (t.f0 == 0) return 0;
    const double s = detail::models::sin_pi(t.f0 * tau), x = detail::pi * t.f0 * tau;
    return t.A * t.A * (s * s) * (s * s) / (x * x);
}

bool has_discrete_avar(const Quantization&) { return true; }

bool has_discrete_avar(const WhiteNoise&) { return true; }

bool has_discrete_avar(const FlickerNoise&) { return true; }

bool has_discrete_avar(const RandomWalk&) { return true; }

bool has_discrete_avar(const RateRamp&) { return true; }

bool has_discrete_avar(const GaussMarkov&) { return true; }

bool has_discrete_avar(const Sinusoid&) { return true; }

bool has_discrete_avar(const SecondOrderGaussMarkov&) { return true; }

double avar_discrete(const Quantization& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    const double tau = static_cast<double>(m) * tau0;
    return 3.0 * t.Q * t.Q / (tau * tau);
}

double avar_discrete(const WhiteNoise& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    return t.N * t.N / (static_cast<double>(m) * tau0);
}

namespace detail::models {

double kasdin_flicker_integral(std::int64_t m) {
    thread_local std::vector<double> integral(kasdin_largest_m + 1, -1.0);
    double& I = integral[static_cast<std::size_t>(m)];
    if (I < 0) {
        const std::int64_t n = 2 * (100 * m + 1000);  // even; ≥ 200 intervals per period of sin(mx)
        const double h = pi / 2 / static_cast<double>(n), md = static_cast<double>(m);
        auto f = [&](std::int64_t i) {
            if (i == 0) return 0.0;  // the integrand → m⁴x ⁴/x³ → 0
            const double x = h * static_cast<double>(i), s = std::sin(md * x), d = std::sin(x);
            return s * s * s * s / (d * d * d);
        };
        double sum = f(0) + f(n);
        for (std::int64_t i = 1; i < n; ++i) sum += f(i) * (i % 2 ? 4.0 : 2.0);
        I = sum * h / 3;
    }
    return I;
}

}  // namespace detail::models

double avar_discrete(const FlickerNoise& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    if (m > detail::models::kasdin_largest_m) return avar(t, static_cast<double>(m) * tau0);
    return 2 * t.B * t.B / (detail::pi * static_cast<double>(m * m)) * detail::models::kasdin_flicker_integral(m);
}

double avar_discrete(const RandomWalk& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    const double md = static_cast<double>(m);
    return t.K * t.K * tau0 * (2.0 * md * md + 1.0) / (6.0 * md);
}

double avar_discrete(const RateRamp& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    const double tau = static_cast<double>(m) * tau0;
    return t.R * t.R * tau * tau / 2.0;
}

double avar_discrete(const GaussMarkov& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    return t.sigma * t.sigma * detail::models::gm_discrete_shape(m, tau0 / t.tc);
}

double avar_discrete(const SecondOrderGaussMarkov& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    return t.sigma * t.sigma * detail::models::gm2_discrete_shape(m, tau0, detail::models::gm2_form(t));
}

double avar_discrete(const Sinusoid& t, std::int64_t m, double tau0) {
    detail::models::check(t);
    detail::models::check_cluster(m, tau0, "avar_discrete");
    const double r = t.f0 * tau0 - std::nearbyint(t.f0 * tau0);  // the aliased frequency, in cycles/sample
    if (r == 0) return 0;
    const double md = static_cast<double>(m);
    const double s1 = detail::models::sin_pi(r), sm = detail::models::sin_pi(md * r);
    const double ratio = sm / (md * s1);
    return t.A * t.A * (sm * sm) * (ratio * ratio);
}

double psd(const WhiteNoise& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    return 2.0 * t.N * t.N;
}

double psd(const FlickerNoise& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    return t.B * t.B / (detail::pi * f);
}

double psd(const RandomWalk& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    const double w = 6.283185307179586 * f;
    return 2.0 * t.K * t.K / (w * w);
}

double psd(const GaussMarkov& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    const double w = 6.283185307179586 * f * t.tc;
    return 4.0 * t.sigma * t.sigma * t.tc / (1.0 + w * w);
}

double psd(const SecondOrderGaussMarkov& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    const double w = 6.283185307179586 * f, d = (t.w0 - w) * (t.w0 + w), b = 2.0 * t.zeta * t.w0 * w;
    return 2.0 * t.q() / (d * d + b * b);
}

double psd(const Quantization& t, double f, double tau0) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    detail::models::require_positive(tau0, "psd", "tau0", " s");
    if (f > 0.5 / tau0) return 0;
    const double w = 6.283185307179586 * f;
    return 2.0 * t.Q * t.Q * tau0 * w * w;
}

double psd(const Sinusoid& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    return 0;
}

SpectralLine spectral_line(const Sinusoid& t) {
    detail::models::check(t);
    return {t.f0, t.A * t.A / 2.0};
}

double psd(const RateRamp& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    detail::throw_invalid_argument("psd: a rate ramp (deterministic drift) has no power spectral density");
}

double psd(const Quantization& t, double f) {
    detail::models::check(t);
    detail::models::check_frequency(f, "psd");
    detail::throw_invalid_argument("psd: quantization noise is band-limited by the sample interval; use psd(term, f, tau0)");
}

double autocovariance(const GaussMarkov& t, double lag) {
    detail::models::check(t);
    if (!std::isfinite(lag)) detail::throw_invalid_argument("autocovariance: the lag must be finite, got " + detail::models::number(lag) + " s");
    return t.sigma * t.sigma * std::exp(-std::abs(lag) / t.tc);
}

double autocovariance(const SecondOrderGaussMarkov& t, double lag) {
    detail::models::check(t);
    if (!std::isfinite(lag)) detail::throw_invalid_argument("autocovariance: the lag must be finite, got " + detail::models::number(lag) + " s");
    const auto g = detail::models::gm2_form(t);
    const double u = t.w0 * std::abs(lag), b = u * g.cos_theta;
    return t.sigma * t.sigma * std::exp(-t.zeta * u) * (std::cos(b) + t.zeta / g.cos_theta * std::sin(b));
}

double structure_function(const SecondOrderGaussMarkov& t, double lag) {
    detail::models::check(t);
    if (!std::isfinite(lag)) detail::throw_invalid_argument("structure_function: the lag must be finite, got " + detail::models::number(lag) + " s");
    return 2.0 * t.sigma * t.sigma * detail::models::gm2_one_minus_correlation(t.w0 * std::abs(lag), t, detail::models::gm2_form(t));
}

std::string term_name(const Term& term) { return term_info(term).name; }

double avar(const Term& term, double tau) {
    return std::visit([tau](const auto& t) { return avar(t, tau); }, term);
}

bool has_discrete_avar(const Term& term) {
    return std::visit([](const auto& t) { return has_discrete_avar(t); }, term);
}

double avar_discrete(const Term& term, std::int64_t m, double tau0) {
    return std::visit([m, tau0](const auto& t) { return avar_discrete(t, m, tau0); }, term);
}

double psd(const Term& term, double f) {
    return std::visit([f](const auto& t) { return psd(t, f); }, term);
}

double psd(const Term& term, double f, double tau0) {
    detail::models::require_positive(tau0, "psd", "tau0", " s");
    return std::visit(
        [f, tau0](const auto& t) {
            if constexpr (std::is_same_v<std::decay_t<decltype(t)>, Quantization>) return psd(t, f, tau0);
            else return psd(t, f);
        },
        term);
}

double avar(const Model& model, double tau) {
    detail::models::check_tau(tau, "avar");
    double sum = 0;
    for (const Term& t : model.terms) sum += avar(t, tau);
    return sum;
}

bool has_discrete_avar(const Model& model) {
    for (const Term& t : model.terms)
        if (!has_discrete_avar(t)) return false;
    return true;
}

double avar_discrete(const Model& model, std::int64_t m, double tau0) {
    detail::models::check_cluster(m, tau0, "avar_discrete");
    double sum = 0;
    for (const Term& t : model.terms) sum += avar_discrete(t, m, tau0);
    return sum;
}

double psd(const Model& model, double f) {
    detail::models::check_frequency(f, "psd");
    double sum = 0;
    for (const Term& t : model.terms) sum += psd(t, f);
    return sum;
}

double psd(const Model& model, double f, double tau0) {
    detail::models::check_frequency(f, "psd");
    detail::models::require_positive(tau0, "psd", "tau0", " s");
    double sum = 0;
    for (const Term& t : model.terms) sum += psd(t, f, tau0);
    return sum;
}

Model scaled(const Model& model, double k) {
    const double a = std::abs(k);
    Model out = model;
    for (Term& t : out.terms)
        for (const ParameterRef& p : parameters(t))
            if (p.role == ParameterRole::amplitude) *p.value *= a;
    return out;
}

Model continuous_spectrum(const Model& model) {
    Model out;
    for (const Term& t : model.terms)
        if (!std::holds_alternative<RateRamp>(t) && !std::holds_alternative<Sinusoid>(t)) out.terms.push_back(t);
    return out;
}

std::vector<SpectralLine> spectral_lines(const Model& model) {
    std::vector<SpectralLine> lines;
    for (const Term& t : model.terms)
        if (const auto* s = std::get_if<Sinusoid>(&t)) lines.push_back(spectral_line(*s));
    return lines;
}

std::string format_number(double x) { return detail::models::number(x); }

std::string format_tau(double tau) {
    std::ostringstream os;
    const bool whole_seconds = tau >= 1000 && tau < 1e9;
    os.precision(whole_seconds ? 10 : 4);
    os << (whole_seconds ? std::round(tau) : tau);
    return os.str();
}

}  // namespace allan
