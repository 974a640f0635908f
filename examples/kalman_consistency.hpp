#pragma once
// The Monte-Carlo core of examples/kalman_consistency.cpp (Niu et al. 2013, introduction): a static 1-D position
// filter fed with GNSS errors simulated from an Allan model, once treating the errors as white noise
// (filter A, R read off the Allan curve at τ = 1 s, as most designs do) and once carrying the model's
// correlated terms as extra states from kalman.hpp (filter B). Over independent runs it averages each
// filter's NEES, (position error)² / (filter's position variance), at chosen epochs: a consistent filter's
// average over M runs follows χ²(M)/M, one that is too optimistic lies far above it.
// Kept in a header so that tests/kalman_test.cpp runs the same code with fewer runs.

#include <allan/error.hpp>
#include <allan/kalman.hpp>
#include <allan/models.hpp>
#include <allan/normal_generator.hpp>
#include <allan/simulate.hpp>

#include <boost/math/distributions/chi_squared.hpp>

#include <Eigen/Core>
#include <Eigen/Cholesky>

#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace allan::example {

/// Salt of the stream that draws each run's true position (the error series use the run's seed itself).
constexpr std::uint64_t truth_stream_salt = 0x5bd1e995ULL;

struct ConsistencyOptions {
    double dt = 1.0;                    ///< measurement interval [s]
    std::int64_t epochs = 3600;         ///< measurements per run
    int runs = 200;                     ///< Monte-Carlo runs (independent error series and truths)
    std::uint64_t seed = 1;             ///< run r uses seeds derived from seed + r
    double prior_sd = 1.0;              ///< [m] standard deviation of the known prior of the position
    double read_off_tau = 1.0;          ///< [s] τ at which filter A's designer reads σ off the Allan curve
    std::vector<std::int64_t> report_epochs = {1, 10, 60, 300, 900, 1800, 3600};  ///< 1-based, <= epochs
};

/// Average NEES of both filters at one epoch.
struct NeesAtEpoch {
    std::int64_t epoch = 0;   ///< measurements processed (1-based)
    double white = 0;         ///< filter A: errors taken as white noise
    double augmented = 0;     ///< filter B: the model's states appended
    double white_sd = 0;      ///< [m] filter A's claimed position standard deviation
    double augmented_sd = 0;  ///< [m] filter B's
    double actual_rms = 0;    ///< [m] RMS over the runs of filter B's position error
    double white_actual_rms = 0;  ///< [m] RMS over the runs of filter A's position error
};

struct ConsistencyReport {
    int runs = 0;
    double white_R = 0;                ///< [m²] filter A's measurement variance
    Eigen::Index augmented_states = 0; ///< filter B's states (1 position + the model's)
    double band_lo = 0, band_hi = 0;   ///< the 95% band of an average of `runs` 1-dof NEES
    std::vector<NeesAtEpoch> points;
};

/// [χ²_{0.025}(M)/M, χ²_{0.975}(M)/M]: where the average of M independent 1-dof NEES lies with 95% probability
/// (Bar-Shalom, Li & Kirubarajan, Estimation with Applications to Tracking and
/// Navigation, 2001, §5.4).
inline std::pair<double, double> nees_band(int runs, double confidence = 0.95) {
    const boost::math::chi_squared chi2(runs);
    const double tail = 0.5 * (1 - confidence), M = static_cast<double>(runs);
    return {boost::math::quantile(chi2, tail) / M, boost::math::quantile(boost::math::complement(chi2, tail)) / M};
}

/// A linear filter x_{k+1} = Φx_k + w, z_k = H x_k + v whose covariances (and gains) do not depend on the
/// data: they are computed once and every run reuses them.
struct LinearFilter {
    Eigen::MatrixXd Phi, Qd, P0;
    Eigen::RowVectorXd H;
    double R = 0;
    std::vector<Eigen::VectorXd> gains;  ///< K_k of measurement k
    std::vector<double> position_variance;  ///< P_k(0, 0) after measurement k

    /// The covariance recursion of the Kalman filter (Brown & Hwang 2012, ch. 4): update with z_0, then predict
/// and update.
    void precompute(std::int64_t epochs) {
        Eigen::MatrixXd P = P0;
        gains.clear();
        position_variance.clear();
        for (std::int64_t k = 0; k < epochs; ++k) {
            if (k > 0) P = Phi * P * Phi.transpose() + Qd;
            const double innovation_variance = (H * P * H.transpose())(0, 0) + R;
            const Eigen::VectorXd K = P * H.transpose() / innovation_variance;
            P = P - K * H * P;
            P = 0.5 * (P + P.transpose());
            gains.push_back(K);
            position_variance.push_back(P(0, 0));
        }
    }

    /// The position estimates after each measurement of `z`, starting from the prior mean x0.
    std::vector<double> run(const Eigen::VectorXd& z, const Eigen::VectorXd& x0) const {
        Eigen::VectorXd x = x0;
        std::vector<double> position;
        position.reserve(static_cast<std::size_t>(z.size()));
        for (Eigen::Index k = 0; k < z.size(); ++k) {
            if (k > 0) x = Phi * x;
            x += gains[static_cast<std::size_t>(k)] * (z(k) - H.dot(x));
            position.push_back(x(0));
        }
        return position;
    }
};

/// Filter A: the position alone, the errors white with variance R [m²].
inline LinearFilter white_filter(double prior_sd, double R) {
    LinearFilter f;
    f.Phi = Eigen::MatrixXd::Identity(1, 1);
    f.Qd = Eigen::MatrixXd::Zero(1, 1);
    f.P0 = Eigen::MatrixXd::Constant(1, 1, prior_sd * prior_sd);
    f.H = Eigen::RowVectorXd::Ones(1);
    f.R = R;
    return f;
}

/// Filter B: the position followed by the states of kalman.hpp's model (its white terms in R).
inline LinearFilter augmented_filter(double prior_sd, const StateSpaceModel& errors) {
    const Eigen::Index n = errors.size() + 1;
    LinearFilter f;
    f.Phi = Eigen::MatrixXd::Identity(n, n);
    f.Qd = Eigen::MatrixXd::Zero(n, n);
    f.P0 = Eigen::MatrixXd::Zero(n, n);
    f.Phi.bottomRightCorner(n - 1, n - 1) = errors.Phi;
    f.Qd.bottomRightCorner(n - 1, n - 1) = errors.Qd;
    f.P0(0, 0) = prior_sd * prior_sd;
    f.P0.bottomRightCorner(n - 1, n - 1) = errors.P0;
    f.H = Eigen::RowVectorXd::Ones(n);
    f.H.tail(n - 1) = errors.H;
    f.R = errors.R;
    return f;
}

/// Filter A's R [m²]: the designer reads σ(τ) off the model's Allan curve at τ = read_off_tau and takes it as
/// the white-noise density N = σ(τ)·√τ (IEEE 952 read-off at τ = 1 s), R = N²/dt.
inline double read_off_white_R(const Model& model, double dt, double read_off_tau) {
    const auto m = static_cast<std::int64_t>(std::llround(read_off_tau / dt));
    if (m < 1 || std::abs(static_cast<double>(m) * dt - read_off_tau) > 1e-9 * read_off_tau)
        throw invalid_argument("kalman_consistency: the read-off tau must be a multiple of dt");
    return avar_discrete(model, m, dt) * read_off_tau / dt;
}

/// The Monte-Carlo comparison of filters A and B on errors simulated from `model` (allan::simulate).
/// Throws invalid_argument for a model kalman.hpp cannot export or options out of range.
inline ConsistencyReport nees_monte_carlo(const Model& model, const ConsistencyOptions& o) {
    if (o.runs < 2 || o.epochs < 1 || !(o.prior_sd > 0))
        throw invalid_argument("kalman_consistency: needs runs >= 2, epochs >= 1 and prior_sd > 0");
    for (std::int64_t e : o.report_epochs)
        if (e < 1 || e > o.epochs) throw invalid_argument("kalman_consistency: a report epoch is outside 1 … epochs");
    ConsistencyReport report;
    report.runs = o.runs;
    report.white_R = read_off_white_R(model, o.dt, o.read_off_tau);
    LinearFilter a = white_filter(o.prior_sd, report.white_R);
    LinearFilter b = augmented_filter(o.prior_sd, to_state_space(model, o.dt));
    report.augmented_states = b.Phi.rows();
    a.precompute(o.epochs);
    b.precompute(o.epochs);
    std::tie(report.band_lo, report.band_hi) = nees_band(o.runs);

    std::vector<double> sq_a(o.report_epochs.size(), 0.0), sq_b(o.report_epochs.size(), 0.0);
    for (int r = 0; r < o.runs; ++r) {
        const std::uint64_t run_seed = split_mix64(o.seed + static_cast<std::uint64_t>(r));
        NormalGenerator truth_draw(split_mix64(run_seed ^ truth_stream_salt));
        const double truth = o.prior_sd * truth_draw();  // the prior mean is 0
        const Eigen::VectorXd z = Eigen::VectorXd::Constant(o.epochs, truth) + simulate(model, o.dt, o.epochs, run_seed);
        const std::vector<double> pa = a.run(z, Eigen::VectorXd::Zero(a.Phi.rows()));
        const std::vector<double> pb = b.run(z, Eigen::VectorXd::Zero(b.Phi.rows()));
        for (std::size_t i = 0; i < o.report_epochs.size(); ++i) {
            const auto k = static_cast<std::size_t>(o.report_epochs[i] - 1);
            sq_a[i] += (pa[k] - truth) * (pa[k] - truth);
            sq_b[i] += (pb[k] - truth) * (pb[k] - truth);
        }
    }
    for (std::size_t i = 0; i < o.report_epochs.size(); ++i) {
        const auto k = static_cast<std::size_t>(o.report_epochs[i] - 1);
        const double ms_a = sq_a[i] / o.runs, ms_b = sq_b[i] / o.runs;
        report.points.push_back({o.report_epochs[i], ms_a / a.position_variance[k], ms_b / b.position_variance[k],
                                 std::sqrt(a.position_variance[k]), std::sqrt(b.position_variance[k]), std::sqrt(ms_b),
                                 std::sqrt(ms_a)});
    }
    return report;
}

/// Niu et al. (2013), Table 3, up axis: white 3.9 mm/√Hz, GM 175.4 s / 9.1 mm, GM 1240 s / 9.3 mm (units m).
inline Model paper_table3_up() {
    return Model{{WhiteNoise::from_density(3.9e-3), GaussMarkov::from_sigma(175.4, 9.1e-3), GaussMarkov::from_sigma(1240.0, 9.3e-3)}};
}

}  // namespace allan::example
