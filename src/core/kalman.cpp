// Definitions of <allan/kalman.hpp>.

#include <allan/kalman.hpp>

#include <allan/detail/non_negative_least_squares.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

namespace allan {

const char* to_string(StateDynamics dynamics) {
    switch (dynamics) {
        case StateDynamics::gm: return "gm";
        case StateDynamics::rw: return "rw";
        case StateDynamics::ramp: return "ramp";
        case StateDynamics::quant: return "quant";
        case StateDynamics::sine: return "sine";
        case StateDynamics::gm2: return "gm2";
    }
    return "";
}

const char* to_string(StateRole role) {
    switch (role) {
        case StateRole::only: return "";
        case StateRole::offset: return "offset";
        case StateRole::rate: return "rate";
        case StateRole::next: return "next";
        case StateRole::current: return "current";
        case StateRole::in_phase: return "in_phase";
        case StateRole::quadrature: return "quadrature";
        case StateRole::value: return "value";
    }
    return "";
}

namespace detail::kalman {

void check_step(double dt) { models::require_positive(dt, "to_state_space", "dt", " s"); }

StateBlock empty_block(std::size_t term, Eigen::Index n) {
    StateBlock b;
    b.term = term;
    b.Phi = Eigen::MatrixXd::Zero(n, n);
    b.Qd = Eigen::MatrixXd::Zero(n, n);
    b.P0 = Eigen::MatrixXd::Zero(n, n);
    b.H = Eigen::RowVectorXd::Zero(n);
    return b;
}

ContinuousForm continuous_form(Eigen::MatrixXd F, Eigen::MatrixXd L, Eigen::MatrixXd Qc) {
    return {std::move(F), std::move(L), std::move(Qc)};
}

StateDescription describe(StateDynamics dynamics, StateRole role, const char* source, std::size_t term,
                                 std::vector<StateParameter> params) {
    return {dynamics, role, to_string(dynamics), to_string(role), source, term, std::move(params)};
}

}  // namespace detail::kalman

StateBlock state_block(const WhiteNoise& t, double dt, std::size_t term) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 0);
    b.R = t.N * t.N / dt;
    return b;
}

StateBlock state_block(const GaussMarkov& t, double dt, std::size_t term, const char* source) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 1);
    const double variance = t.sigma * t.sigma;
    b.continuous = detail::kalman::continuous_form(Eigen::MatrixXd::Constant(1, 1, -1.0 / t.tc), Eigen::MatrixXd::Ones(1, 1),
                                                   Eigen::MatrixXd::Constant(1, 1, 2.0 * variance / t.tc));
    b.Phi(0, 0) = std::exp(-dt / t.tc);
    b.Qd(0, 0) = -variance * std::expm1(-2.0 * dt / t.tc);  // exact for dt ≪ Tc too
    b.P0(0, 0) = variance;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe(StateDynamics::gm, StateRole::only, source, term, detail::kalman::state_parameters(t)));
    return b;
}

StateBlock state_block(const RandomWalk& t, double dt, std::size_t term) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 1);
    b.continuous = detail::kalman::continuous_form(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                                   Eigen::MatrixXd::Constant(1, 1, t.K * t.K));
    b.Phi(0, 0) = 1;
    b.Qd(0, 0) = t.K * t.K * dt;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe(StateDynamics::rw, StateRole::only, "rw", term, detail::kalman::state_parameters(t)));
    return b;
}

StateBlock state_block(const RateRamp& t, double dt, std::size_t term) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2, 2);
    F(0, 1) = 1;
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2, 1);
    L(1, 0) = 1;
    b.continuous = detail::kalman::continuous_form(F, L, Eigen::MatrixXd::Zero(1, 1));
    b.Phi << 1, dt, 0, 1;
    b.P0(1, 1) = t.R * t.R;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe(StateDynamics::ramp, StateRole::offset, "ramp", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe(StateDynamics::ramp, StateRole::rate, "ramp", term, detail::kalman::state_parameters(t)));
    return b;
}

StateBlock state_block(const Quantization& t, double dt, std::size_t term) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    const double variance = (t.Q / dt) * (t.Q / dt);
    b.Phi(1, 0) = 1;
    b.Qd(0, 0) = variance;
    b.P0 = variance * Eigen::MatrixXd::Identity(2, 2);
    b.H << 1, -1;
    b.states.push_back(detail::kalman::describe(StateDynamics::quant, StateRole::next, "quant", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe(StateDynamics::quant, StateRole::current, "quant", term, detail::kalman::state_parameters(t)));
    return b;
}

StateBlock state_block(const Sinusoid& t, double dt, std::size_t term) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    const double omega = 2.0 * detail::pi * t.f0;
    Eigen::MatrixXd F(2, 2);
    F << 0, omega, -omega, 0;
    b.continuous = detail::kalman::continuous_form(F, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
    // θ reduced by whole cycles first, so that it keeps its accuracy when f0·dt is large.
    const double cycles = t.f0 * dt - std::nearbyint(t.f0 * dt);
    const double theta = 2.0 * detail::pi * cycles;
    b.Phi << std::cos(theta), std::sin(theta), -std::sin(theta), std::cos(theta);
    b.P0 = 0.5 * t.A * t.A * Eigen::MatrixXd::Identity(2, 2);
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe(StateDynamics::sine, StateRole::in_phase, "sine", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe(StateDynamics::sine, StateRole::quadrature, "sine", term, detail::kalman::state_parameters(t)));
    return b;
}

StateBlock state_block(const SecondOrderGaussMarkov& t, double dt, std::size_t term) {
    detail::models::check(t);
    detail::kalman::check_step(dt);
    StateBlock b = detail::kalman::empty_block(term, 2);
    Eigen::MatrixXd F(2, 2);
    F << 0, 1, -t.w0 * t.w0, -2.0 * t.zeta * t.w0;
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2, 1);
    L(1, 0) = 1;
    b.continuous = detail::kalman::continuous_form(F, L, Eigen::MatrixXd::Constant(1, 1, t.q()));
    const detail::models::Gm2Step step = detail::models::gm2_step(t, dt);
    b.Phi << step.phi[0][0], step.phi[0][1], step.phi[1][0], step.phi[1][1];
    b.Qd << step.qd11, step.qd12, step.qd12, step.qd22;
    b.P0(0, 0) = t.sigma * t.sigma;
    b.P0(1, 1) = t.w0 * t.w0 * t.sigma * t.sigma;
    b.H(0) = 1;
    b.states.push_back(detail::kalman::describe(StateDynamics::gm2, StateRole::value, "gm2", term, detail::kalman::state_parameters(t)));
    b.states.push_back(detail::kalman::describe(StateDynamics::gm2, StateRole::rate, "gm2", term, detail::kalman::state_parameters(t)));
    return b;
}

namespace detail::kalman {

void check_band(double lo, double hi, double dt) {
    if (lo == 0 && hi == 0)
        throw_invalid_argument("flicker bank: a flicker term needs a band [lo, hi] s of at least two decades over which "
                               "its Gauss-Markov bank matches the plateau (KalmanOptions::with_band; allan kalman --band LO,HI)");
    const std::string band = "[" + models::number(lo) + ", " + models::number(hi) + "] s";
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && hi > 0))
        throw_invalid_argument("flicker bank: the band " + band + " must be finite and positive (a flicker term needs "
                               "a band [lo, hi] s over which its Gauss-Markov bank matches the plateau)");
    if (lo < dt * (1 - band_slack))
        throw_invalid_argument("flicker bank: the band " + band + " starts below the step dt = " + models::number(dt) +
                               " s (an Allan curve of samples at dt starts at tau = dt)");
    if (hi < two_decades * lo * (1 - band_slack))
        throw_invalid_argument("flicker bank: the band " + band + " must span at least two decades (hi >= 100 lo)");
}

std::vector<std::int64_t> band_cluster_sizes(double lo, double hi, double dt, int per_decade, std::int64_t every_up_to) {
    const auto m_lo = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(lo / dt * (1 - band_slack))));
    const auto m_hi = std::max(m_lo, static_cast<std::int64_t>(std::floor(hi / dt * (1 + band_slack))));
    std::vector<std::int64_t> m;
    for (std::int64_t k = m_lo; k <= std::min(m_hi, m_lo + every_up_to); ++k) m.push_back(k);
    const double decades = std::log10(static_cast<double>(m_hi) / static_cast<double>(m_lo));
    const int steps = static_cast<int>(std::ceil(decades * per_decade));
    for (int i = 0; i <= steps; ++i) {
        const double x = static_cast<double>(m_lo) * std::pow(10.0, decades * i / std::max(steps, 1));
        m.push_back(std::clamp(static_cast<std::int64_t>(std::llround(x)), m_lo, m_hi));
    }
    m.push_back(m_hi);
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    return m;
}

std::vector<double> bank_correlation_times(double lo, double hi, int per_decade) {
    const double first = lo / tc_below_band, last = hi * tc_above_band;
    const int count = static_cast<int>(std::ceil(std::log10(last / first) * per_decade)) + 1;
    std::vector<double> tc;
    for (int j = 0; j < count; ++j) tc.push_back(first * std::pow(10.0, static_cast<double>(j) / per_decade));
    return tc;
}

double unit_plateau() { return avar(FlickerNoise::from_coefficient(1.0), 1.0); }

double bank_worst_error(const std::vector<GaussMarkov>& bank, const std::vector<std::int64_t>& m, double dt) {
    double worst = 0;
    for (std::int64_t mk : m) {
        double a = 0;
        for (const GaussMarkov& g : bank) a += avar_discrete(g, mk, dt);
        worst = std::max(worst, std::abs(std::sqrt(a / unit_plateau()) - 1.0));
    }
    return worst;
}

std::vector<GaussMarkov> fit_unit_bank(const std::vector<double>& tc, const std::vector<std::int64_t>& m, double dt) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(m.size()), static_cast<Eigen::Index>(tc.size()));
    for (std::size_t k = 0; k < m.size(); ++k)
        for (std::size_t j = 0; j < tc.size(); ++j)
            A(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) =
                avar_discrete(GaussMarkov::from_sigma(tc[j], 1.0), m[k], dt) / unit_plateau();
    const Eigen::VectorXd variance = detail::non_negative_least_squares(A, Eigen::VectorXd::Ones(A.rows()));
    std::vector<GaussMarkov> bank;
    for (std::size_t j = 0; j < tc.size(); ++j)
        if (variance(static_cast<Eigen::Index>(j)) > 0)
            bank.push_back(GaussMarkov::from_sigma(tc[j], std::sqrt(variance(static_cast<Eigen::Index>(j)))));
    return bank;
}

}  // namespace detail::kalman

FlickerBank flicker_bank(const FlickerNoise& t, double dt, const KalmanOptions& options, std::size_t term) {
    namespace dk = detail::kalman;
    detail::models::check(t);
    dk::check_step(dt);
    dk::check_band(options.band_lo, options.band_hi, dt);
    if (!(options.flicker_tolerance > 0 && options.flicker_tolerance < 1))
        detail::throw_invalid_argument("flicker bank: the tolerance must lie in (0, 1), got " + detail::models::number(options.flicker_tolerance));
    const auto fit_m = dk::band_cluster_sizes(options.band_lo, options.band_hi, dt, dk::fit_points_per_decade, 0);
    const auto check_m = dk::band_cluster_sizes(options.band_lo, options.band_hi, dt, dk::check_points_per_decade, dk::every_m_up_to);
    for (int per_decade = 1; per_decade <= options.max_states_per_decade; ++per_decade) {
        const std::vector<GaussMarkov> unit = dk::fit_unit_bank(dk::bank_correlation_times(options.band_lo, options.band_hi, per_decade), fit_m, dt);
        const double worst = dk::bank_worst_error(unit, check_m, dt);
        if (worst > options.flicker_tolerance) continue;
        FlickerBank bank;
        bank.band = {options.band_lo, options.band_hi, worst, per_decade};
        const Eigen::Index n = static_cast<Eigen::Index>(unit.size());
        bank.block = dk::empty_block(term, n);
        Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n), Qc = Eigen::MatrixXd::Zero(n, n);
        for (Eigen::Index j = 0; j < n; ++j) {
            const GaussMarkov g = GaussMarkov::from_sigma(unit[static_cast<std::size_t>(j)].tc, t.B * unit[static_cast<std::size_t>(j)].sigma);
            const StateBlock one = state_block(g, dt, term, "flicker");
            bank.terms.push_back(g);
            F(j, j) = one.continuous->F(0, 0);
            Qc(j, j) = one.continuous->Qc(0, 0);
            bank.block.Phi(j, j) = one.Phi(0, 0);
            bank.block.Qd(j, j) = one.Qd(0, 0);
            bank.block.P0(j, j) = one.P0(0, 0);
            bank.block.H(j) = 1;
            bank.block.states.push_back(one.states[0]);
            bank.block.states.back().params.push_back({"B", t.B});
        }
        bank.block.continuous = dk::continuous_form(F, Eigen::MatrixXd::Identity(n, n), Qc);
        return bank;
    }
    detail::throw_invalid_argument("flicker bank: no bank of up to " + std::to_string(options.max_states_per_decade) +
                                   " states per decade keeps the Allan deviation within " +
                                   detail::models::number(options.flicker_tolerance) + " of the plateau over the band");
}

namespace detail::kalman {

void assemble(StateSpaceModel& s) {
    Eigen::Index n = 0;
    for (const StateBlock& b : s.blocks) n += b.Phi.rows();
    s.Phi = Eigen::MatrixXd::Zero(n, n);
    s.Qd = Eigen::MatrixXd::Zero(n, n);
    s.P0 = Eigen::MatrixXd::Zero(n, n);
    s.H = Eigen::RowVectorXd::Zero(n);
    s.R = 0;
    Eigen::Index at = 0;
    for (const StateBlock& b : s.blocks) {
        const Eigen::Index k = b.Phi.rows();
        s.Phi.block(at, at, k, k) = b.Phi;
        s.Qd.block(at, at, k, k) = b.Qd;
        s.P0.block(at, at, k, k) = b.P0;
        s.H.segment(at, k) = b.H;
        s.R += b.R;
        s.states.insert(s.states.end(), b.states.begin(), b.states.end());
        at += k;
    }
}

void verify(const Model& model, const StateSpaceModel& s, const std::vector<Model>& exact, const KalmanOptions& o) {
    const double dt = s.dt;
    if (!(std::isfinite(o.span) && o.span >= 0))
        throw_invalid_argument("to_state_space: the span must be finite and >= 0 (0: 1e6 dt), got " + models::number(o.span) + " s");
    const double span = o.span > 0 ? o.span : default_span_steps * dt;
    const auto m_span = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(span / dt * (1 + band_slack))));
    double reference = 0;  // the model's largest Allan variance up to the span [u²]
    for (std::int64_t m = 1;; m = std::min(2 * m, m_span)) {
        reference = std::max(reference, avar_discrete(model, m, dt));
        if (m == m_span) break;
    }
    const auto label = [&](std::size_t i) {
        return "to_state_space: term " + std::to_string(i) + " (" + to_string(model.terms[i]) + "): ";
    };
    for (std::size_t b = 0; b < s.blocks.size(); ++b) {
        const StateBlock& block = s.blocks[b];
        for (Eigen::Index j = 0; j < block.P0.rows(); ++j) {
            const double seen = block.P0(j, j) * block.H(j) * block.H(j);
            if (!(seen <= largest_initial_variance * reference)) {
                const std::string type = term_name(model.terms[block.term]);
                const std::string why = type == "gm"    ? "; a correlation time far beyond the span is a random walk, not a GM (use rw)"
                                        : type == "gm2" ? "; a gm2 whose 1/w0 is far beyond the span is a random walk or a ramp over it"
                                                        : "";
                throw_invalid_argument(label(block.term) + "P0 = " + models::number(block.P0(j, j)) + " u^2 exceeds 1e6 x the model's "
                                       "largest Allan variance up to the span (" + models::number(span) + " s), " +
                                       models::number(reference) + " u^2" + why);
            }
        }
        StateSpaceModel one;
        one.dt = dt;
        one.blocks = {block};
        assemble(one);
        std::vector<std::int64_t> ms;
        for (std::int64_t m = 1; m <= std::min(m_span, round_trip_largest_m); m *= 2) ms.push_back(m);
        std::vector<double> want;
        double largest = 0;
        for (std::int64_t m : ms) largest = std::max(largest, std::abs(want.emplace_back(avar_discrete(exact[b], m, dt))));
        for (std::size_t k = 0; k < ms.size(); ++k) {
            const double got = avar_of_state_space(one, ms[k]);
            // The floor at 1e-12 of the largest value lets a curve pass through 0 (a sinusoid at whole periods).
            if (!(std::abs(got - want[k]) <= round_trip_tolerance * std::abs(want[k]) + 1e-12 * largest))
                throw_invalid_argument(label(block.term) + "its states' Allan variance at m = " + std::to_string(ms[k]) + " is " +
                                       models::number(got) + " u^2, the term's is " + models::number(want[k]) +
                                       " u^2 (more than 1e-6 relative apart): the model cannot be represented at dt = " +
                                       models::number(dt) + " s");
        }
    }
}

}  // namespace detail::kalman

StateSpaceModel to_state_space(const Model& model, double dt, const KalmanOptions& options) {
    detail::kalman::check_step(dt);
    if (model.terms.empty()) detail::throw_invalid_argument("to_state_space: the model has no terms");
    StateSpaceModel s;
    s.dt = dt;
    std::vector<Model> exact;  // per block, the terms whose sampled curve the block reproduces exactly
    for (std::size_t i = 0; i < model.terms.size(); ++i) {
        std::visit(
            [&](const auto& t) {
                using T = std::decay_t<decltype(t)>;
                if constexpr (std::is_same_v<T, FlickerNoise>) {
                    FlickerBank bank = flicker_bank(t, dt, options, i);
                    if (!s.band || bank.band.worst_error > s.band->worst_error) s.band = bank.band;
                    s.blocks.push_back(std::move(bank.block));
                    exact.push_back(Model{std::vector<Term>(bank.terms.begin(), bank.terms.end())});
                } else {
                    s.blocks.push_back(state_block(t, dt, i));
                    exact.push_back(Model{{t}});
                }
            },
            model.terms[i]);
    }
    detail::kalman::assemble(s);
    detail::kalman::verify(model, s, exact, options);
    return s;
}

double avar_of_state_space(const StateSpaceModel& s, std::int64_t m) {
    if (m < 1) detail::throw_invalid_argument("avar_of_state_space: the cluster size m must be >= 1, got " + std::to_string(m));
    const Eigen::Index n = s.Phi.rows();
    if (s.Phi.cols() != n || s.Qd.rows() != n || s.Qd.cols() != n || s.P0.rows() != n || s.P0.cols() != n || s.H.size() != n)
        detail::throw_invalid_argument("avar_of_state_space: Phi, Qd, P0 must be n x n and H 1 x n");
    const double w = 1.0 / static_cast<double>(m);
    auto c = [&](std::int64_t k) { return k < m ? -w : w; };
    Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(n);  // b_{2m−1} = 0
    double process = 0;
    for (std::int64_t i = 2 * m - 2; i >= 0; --i) {
        b = c(i + 1) * s.H + b * s.Phi;
        process += b * s.Qd * b.transpose();
    }
    const Eigen::RowVectorXd a = c(0) * s.H + b * s.Phi;
    const double initial = a * s.P0 * a.transpose();
    return 0.5 * (initial + process + 2.0 * s.R * w);
}

}  // namespace allan
