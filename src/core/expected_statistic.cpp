// Definitions of <allan/expected_statistic.hpp>.

#include <allan/expected_statistic.hpp>

#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>
#include <variant>

namespace allan {

bool has_expected_statistic(Statistic stat) {
    switch (stat) {
        case Statistic::adev:
        case Statistic::oadev:
        case Statistic::mdev:
        case Statistic::tdev:
        case Statistic::hdev:
        case Statistic::ohdev: return true;
        default: return false;
    }
}

namespace detail::expected {

Filter filter_of(Statistic stat) {
    switch (stat) {
        case Statistic::mdev:
        case Statistic::tdev: return Filter::modified;
        case Statistic::hdev:
        case Statistic::ohdev: return Filter::hadamard;
        default: return Filter::allan;
    }
}

double triangle(std::int64_t m, std::int64_t j) {
    const std::int64_t a = j < 0 ? -j : j;
    return a < m ? static_cast<double>(m - a) : 0.0;
}

double box4(std::int64_t m, std::int64_t K) {
    const std::int64_t last = 4 * m - 4;
    if (K < 0 || K > last) return 0.0;
    if (K > last - K) K = last - K;
    const auto c3 = [](double x) { return x * (x - 1.0) * (x - 2.0) / 6.0; };
    double s = c3(static_cast<double>(K + 3));
    if (K >= m) s -= 4.0 * c3(static_cast<double>(K - m + 3));
    return s;
}

double autocorrelation(Filter filter, std::int64_t m, std::int64_t k) {
    switch (filter) {
        case Filter::allan: return 2.0 * triangle(m, k) - triangle(m, k - m) - triangle(m, k + m);
        case Filter::hadamard:
            return 6.0 * triangle(m, k) - 4.0 * (triangle(m, k - m) + triangle(m, k + m)) + triangle(m, k - 2 * m) +
                   triangle(m, k + 2 * m);
        case Filter::modified: {
            const auto t4 = [m](std::int64_t j) { return box4(m, j + 2 * m - 2); };
            return 2.0 * t4(k) - t4(k - m) - t4(k + m);
        }
    }
    return 0.0;
}

std::int64_t span_of(Filter filter, std::int64_t m) {
    return filter == Filter::allan ? 2 * m - 1 : filter == Filter::modified ? 3 * m - 2 : 3 * m - 1;
}

int piece_count(Filter filter) { return filter == Filter::allan ? 2 : 3; }

std::array<double, 4> cubic_through(const std::array<double, 4>& s, std::array<double, 4> y) {
    for (std::size_t level = 1; level < 4; ++level)
        for (std::size_t j = 3; j >= level; --j) y[j] = (y[j] - y[j - 1]) / (s[j] - s[j - level]);
    std::array<double, 4> e{y[3], 0.0, 0.0, 0.0};
    for (std::size_t j = 3; j-- > 0;) {
        for (std::size_t i = 3; i >= 1; --i) e[i] = e[i - 1] - s[j] * e[i];
        e[0] = y[j] - s[j] * e[0];
    }
    return e;
}

Piece make_piece(Filter filter, std::int64_t m, std::int64_t a) {
    const std::array<std::int64_t, 4> t{0, m / 3, (2 * m) / 3, m};
    std::array<double, 4> s{}, y{};
    for (int j = 0; j < 4; ++j) {
        s[static_cast<std::size_t>(j)] = static_cast<double>(t[static_cast<std::size_t>(j)]) / static_cast<double>(m);
        y[static_cast<std::size_t>(j)] = autocorrelation(filter, m, a + t[static_cast<std::size_t>(j)]);
    }
    std::array<double, 4> e = cubic_through(s, y);  // P in s = t/m
    const double h = 1.0 / static_cast<double>(m);  // a unit step in t
    Piece piece;
    for (std::size_t p = 0; p < 4; ++p) {
        piece.start[p] = e[0];
        piece.end[p] = e[0] + e[1] + e[2] + e[3];
        // (ΔP)(s) = P(s + h) − P(s), coefficient by coefficient.
        e = {e[1] * h + e[2] * h * h + e[3] * h * h * h, 2.0 * e[2] * h + 3.0 * e[3] * h * h, 3.0 * e[3] * h, 0.0};
    }
    return piece;
}

FilterResponse make_filter_response(Filter filter, std::int64_t m) {
    FilterResponse f;
    f.filter = filter;
    f.m = m;
    f.span = span_of(filter, m);
    const double md = static_cast<double>(m);
    f.scale = filter == Filter::allan ? 0.5 / (md * md) : filter == Filter::modified ? 0.5 / (md * md * md * md) : 1.0 / (6.0 * md * md);
    f.drift_gain = filter == Filter::allan ? md * md : filter == Filter::modified ? md * md * md : 0.0;
    f.rho0 = autocorrelation(filter, m, 0);
    f.rho1 = autocorrelation(filter, m, 1);

    // One pass over k = 1 … L, in blocks so that the moment powers vectorise.
    const std::int64_t L = f.span;
    const double Ld = static_cast<double>(L);
    CompensatedSum<double> lag, flicker, harmonic;
    constexpr std::int64_t block = 256;
    std::array<double, block> power{}, ratio{};
    for (std::int64_t first = 1; first <= L; first += block) {
        const std::int64_t count = std::min(block, L - first + 1);
        for (std::int64_t i = 0; i < count; ++i) {
            const std::int64_t k = first + i;
            const double r = autocorrelation(filter, m, k), kd = static_cast<double>(k);
            harmonic.add(1.0 / (2.0 * kd - 1.0));
            lag.add(kd * r);
            flicker.add(r * harmonic.value());
            power[static_cast<std::size_t>(i)] = r;
            ratio[static_cast<std::size_t>(i)] = kd / Ld;
        }
        for (int n = 1; n <= series_terms; ++n) {
            double s = 0;
            for (std::int64_t i = 0; i < count; ++i) {
                power[static_cast<std::size_t>(i)] *= ratio[static_cast<std::size_t>(i)];
                s += power[static_cast<std::size_t>(i)];
            }
            f.moments[static_cast<std::size_t>(n)] += s;
        }
    }
    f.lag_moment = lag.value();
    f.flicker_sum = flicker.value();
    // Σ_{k≥1} k²ρ(k) = −(Σ_j j·v_j)² exactly (the ramp's D = k²); HVAR's is 0, which the smooth gm2 relies on.
    f.moments[2] = -f.drift_gain * f.drift_gain / (Ld * Ld);

    if (m <= direct_largest_m) {
        f.rho.resize(static_cast<std::size_t>(L + 1));
        for (std::int64_t k = 0; k <= L; ++k) f.rho[static_cast<std::size_t>(k)] = autocorrelation(filter, m, k);
    } else {
        for (int i = 0; i < piece_count(filter); ++i) f.pieces.push_back(make_piece(filter, m, i * m));
    }
    return f;
}

std::shared_ptr<const FilterResponse> cached_response(Filter filter, std::int64_t m) {
    thread_local std::unordered_map<std::uint64_t, std::shared_ptr<const FilterResponse>> cache;
    const std::uint64_t key = (static_cast<std::uint64_t>(m) << 2) | static_cast<std::uint64_t>(filter);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    if (cache.size() >= cache_capacity) cache.clear();
    auto response = std::make_shared<const FilterResponse>(make_filter_response(filter, m));
    cache.emplace(key, response);
    return response;
}

std::complex<double> power_of(const ExponentialCovariance& e, double k) {
    const double turns = e.cycles * k, angle = 2.0 * pi * (turns - std::nearbyint(turns));
    const double magnitude = std::exp(-e.decay * k);
    return {magnitude * std::cos(angle), magnitude * std::sin(angle)};
}

std::complex<double> expm1_of(const ExponentialCovariance& e, double k) {
    const double turns = e.cycles * k, angle = 2.0 * pi * (turns - std::nearbyint(turns));
    const double em1 = std::expm1(-e.decay * k), half = std::sin(0.5 * angle);
    return {em1 * std::cos(angle) - 2.0 * half * half, (1.0 + em1) * std::sin(angle)};
}

std::complex<double> lambda_of(const ExponentialCovariance& e) { return {-e.decay, 2.0 * pi * e.cycles}; }

double exponential_series(const FilterResponse& f, const ExponentialCovariance& e) {
    const std::complex<double> z = lambda_of(e) * static_cast<double>(f.span);
    std::complex<double> term = 1.0, sum = 0.0;
    for (int n = 1; n <= series_terms; ++n) {
        term *= z / static_cast<double>(n);
        if (n == 1 && e.smooth) continue;
        sum += term * f.moments[static_cast<std::size_t>(n)];
    }
    return 2.0 * (e.amplitude * sum).real();
}

double exponential_pieces(const FilterResponse& f, const ExponentialCovariance& e) {
    const std::complex<double> r = power_of(e, 1.0), one_minus_r = -expm1_of(e, 1.0), beta = r / one_minus_r;
    const std::complex<double> rm = power_of(e, static_cast<double>(f.m));
    std::complex<double> sum = 0.0, ra = 1.0;  // ra = r^{start of the piece}
    for (const Piece& piece : f.pieces) {
        std::complex<double> inner = 0.0, bp = 1.0;
        for (std::size_t p = 0; p < 4; ++p) {
            inner += bp * (piece.start[p] - rm * piece.end[p]);
            bp *= beta;
        }
        sum += ra * inner;
        ra *= rm;
    }
    sum /= one_minus_r;
    return (e.amplitude * (2.0 * sum - f.rho0)).real();
}

std::complex<double> expm1_beyond_quadratic(const ExponentialCovariance& e, double k) {
    const std::complex<double> z = lambda_of(e) * k;
    std::complex<double> term = 0.5 * z * z, sum = 0.0;
    for (int n = 3; n < 30; ++n) {
        term *= z / static_cast<double>(n);
        sum += term;
        if (std::abs(term) <= 1e-17 * std::abs(sum)) break;
    }
    return sum;
}

double exponential_direct(const FilterResponse& f, const ExponentialCovariance& e) {
    const std::complex<double> lambda = lambda_of(e);
    std::complex<double> sum = 0.0;
    if (std::abs(lambda) * static_cast<double>(f.span) > 1.0) {
        for (std::int64_t k = 1; k <= f.span; ++k) sum += f.rho[static_cast<std::size_t>(k)] * expm1_of(e, static_cast<double>(k));
        return 2.0 * (e.amplitude * sum).real();
    }
    sum = 0.5 * lambda * lambda * (-f.drift_gain * f.drift_gain);
    if (!e.smooth) sum += lambda * f.lag_moment;
    for (std::int64_t k = 1; k <= f.span; ++k)
        sum += f.rho[static_cast<std::size_t>(k)] * expm1_beyond_quadratic(e, static_cast<double>(k));
    return 2.0 * (e.amplitude * sum).real();
}

double filtered_variance(const FilterResponse& f, const ExponentialCovariance& e) {
    if (!f.rho.empty()) return exponential_direct(f, e);
    if (std::abs(lambda_of(e)) * static_cast<double>(f.span) <= series_radius) return exponential_series(f, e);
    return exponential_pieces(f, e);
}

double filtered_variance(const WhiteNoise& t, const FilterResponse& f, double tau0) {
    return f.rho0 * t.N * t.N / tau0;
}

double filtered_variance(const Quantization& t, const FilterResponse& f, double tau0) {
    const double q = t.Q / tau0;
    return 2.0 * q * q * (f.rho0 - f.rho1);
}

double filtered_variance(const RandomWalk& t, const FilterResponse& f, double tau0) {
    return -t.K * t.K * tau0 * f.lag_moment;
}

double filtered_variance(const FlickerNoise& t, const FilterResponse& f, double) {
    return -4.0 * t.B * t.B / pi * f.flicker_sum;
}

double filtered_variance(const RateRamp& t, const FilterResponse& f, double tau0) {
    const double z = t.R * tau0 * f.drift_gain;
    return z * z;
}

double filtered_variance(const GaussMarkov& t, const FilterResponse& f, double tau0) {
    return filtered_variance(f, ExponentialCovariance{t.sigma * t.sigma, tau0 / t.tc, 0.0, false});
}

double filtered_variance(const Sinusoid& t, const FilterResponse& f, double tau0) {
    const double cycles = t.f0 * tau0 - std::nearbyint(t.f0 * tau0);
    if (cycles == 0) return 0.0;
    return filtered_variance(f, ExponentialCovariance{0.5 * t.A * t.A, 0.0, cycles, false});
}

double filtered_variance(const SecondOrderGaussMarkov& t, const FilterResponse& f, double tau0) {
    const models::Gm2Form g = models::gm2_form(t);
    const double turns = -g.lambda.imag() * tau0 / (2.0 * pi), cycles = turns - std::nearbyint(turns);
    return filtered_variance(
        f, ExponentialCovariance{t.sigma * t.sigma * g.weight, g.lambda.real() * tau0, cycles, cycles == turns});
}

void throw_no_model_curve(Statistic stat) {
    const std::string why = stat == Statistic::totdev ? " (its expectation depends on the reflected record)" : "";
    throw_invalid_argument(std::string("expected_statistic: no model curve for ") + to_string(stat) + why +
                           "; fit oadev, adev, mdev, tdev, hdev or ohdev");
}

void check_point(Statistic stat, std::int64_t m, double tau0) {
    if (!has_expected_statistic(stat)) throw_no_model_curve(stat);
    if (m < 1) throw_invalid_argument("expected_statistic: the cluster size m must be >= 1, got " + std::to_string(m));
    if (!(std::isfinite(tau0) && tau0 > 0))
        throw_invalid_argument(std::string("expected_statistic: ") + to_string(stat) +
                               " needs the sample interval tau0 (finite and > 0; its model curves are those of the "
                               "sampled series), got " + models::number(tau0) + " s");
}

bool allan_family(Statistic stat) { return stat == Statistic::adev || stat == Statistic::oadev; }

double filter_statistic(const Term& term, Statistic stat, std::int64_t m, double tau0) {
    check_point(stat, m, tau0);
    const auto f = cached_response(filter_of(stat), m);
    return std::visit([&](const auto& t) { return filter_statistic(t, stat, tau0, *f); }, term);
}

double term_statistic(const Term& term, Statistic stat, std::int64_t m, double tau0, const FilterResponse* f) {
    return std::visit([&](const auto& t) { return term_statistic(t, stat, m, tau0, f); }, term);
}

bool needs_response(const Term& term, Statistic stat) {
    return !allan_family(stat) || std::holds_alternative<FlickerNoise>(term);
}

}  // namespace detail::expected

double expected_statistic(const Term& term, Statistic stat, std::int64_t m, double tau0) {
    detail::expected::check_point(stat, m, tau0);
    std::shared_ptr<const detail::expected::FilterResponse> f;
    if (detail::expected::needs_response(term, stat)) f = detail::expected::cached_response(detail::expected::filter_of(stat), m);
    return detail::expected::term_statistic(term, stat, m, tau0, f.get());
}

double expected_statistic(const Model& model, Statistic stat, std::int64_t m, double tau0) {
    detail::expected::check_point(stat, m, tau0);
    std::shared_ptr<const detail::expected::FilterResponse> f;
    double sum = 0;
    for (const Term& term : model.terms) {
        if (!f && detail::expected::needs_response(term, stat)) f = detail::expected::cached_response(detail::expected::filter_of(stat), m);
        sum += detail::expected::term_statistic(term, stat, m, tau0, f.get());
    }
    return sum;
}

}  // namespace allan
