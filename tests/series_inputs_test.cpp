// The series a caller holds otherwise than in an Eigen vector (series_view.hpp): a std::vector, a pointer and
// a length, a std::span (this file is compiled as C++20), an Eigen matrix per column; and a float curve
// fitted. Each is checked against the same statistic of an Eigen::VectorXd copy of the data, bit for bit
// (the views are maps over the same numbers), and the float fit against the truth of a simulated series.

#include <allan/allan.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace {

// A rate series with white and random-walk parts and a slow sine (every statistic has work to do).
std::vector<double> sample_series(std::size_t n) {
    const Eigen::VectorXd w = allan::simulate(allan::WhiteNoise{1.0}, 1.0, static_cast<std::int64_t>(n), 11);
    const Eigen::VectorXd r = allan::simulate(allan::RandomWalk{0.01}, 1.0, static_cast<std::int64_t>(n), 12);
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i)
        y[i] = w[static_cast<Eigen::Index>(i)] + r[static_cast<Eigen::Index>(i)] + 0.1 * std::sin(0.01 * static_cast<double>(i));
    return y;
}

template <class Scalar>
void expect_same_curve(const allan::BasicCurve<Scalar>& a, const allan::BasicCurve<Scalar>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].m, b[k].m);
        EXPECT_EQ(a[k].avar, b[k].avar) << "m = " << a[k].m;
        EXPECT_EQ(a[k].n, b[k].n);
        EXPECT_EQ(a[k].alpha, b[k].alpha);
        if (std::isfinite(a[k].ci_lo) || std::isfinite(b[k].ci_lo)) {
            EXPECT_EQ(a[k].ci_lo, b[k].ci_lo);
        }
    }
}

TEST(SeriesInputs, VectorPointerAndSpanGiveTheEigenCurveOfEveryStatistic) {
    const std::vector<double> y = sample_series(3000);
    const Eigen::VectorXd copy = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
    const allan::TauGrid grid = allan::TauGrid::octave();
    for (allan::Statistic stat : allan::all_statistics) {
        SCOPED_TRACE(allan::to_string(stat));
        const allan::Curve expected = allan::statistic_curve(stat, copy, 1.0, grid);
        expect_same_curve(allan::statistic_curve(stat, y, 1.0, grid), expected);
        expect_same_curve(allan::statistic_curve(stat, y.data(), y.size(), 1.0, grid), expected);
        expect_same_curve(allan::statistic_curve(stat, std::span<const double>(y), 1.0, grid), expected);
    }
}

TEST(SeriesInputs, EachNamedStatisticTakesAVectorAPointerAndASpan) {
    const std::vector<double> y = sample_series(2000);
    const Eigen::VectorXd copy = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
    const allan::TauGrid grid = allan::TauGrid::octave();
    const std::span<const double> span(y);
    expect_same_curve(allan::overlapping_avar(y, 1.0, grid), allan::overlapping_avar(copy, 1.0, grid));
    expect_same_curve(allan::avar(y.data(), y.size(), 1.0, grid), allan::avar(copy, 1.0, grid));
    expect_same_curve(allan::modified_avar(span, 1.0, grid), allan::modified_avar(copy, 1.0, grid));
    expect_same_curve(allan::time_var(y, 1.0, grid), allan::time_var(copy, 1.0, grid));
    expect_same_curve(allan::hadamard_var(y, 1.0, grid), allan::hadamard_var(copy, 1.0, grid));
    expect_same_curve(allan::overlapping_hadamard_var(span, 1.0, grid), allan::overlapping_hadamard_var(copy, 1.0, grid));
    expect_same_curve(allan::total_var(y, 1.0, grid), allan::total_var(copy, 1.0, grid));
    expect_same_curve(allan::theo1(y, 1.0, grid), allan::theo1(copy, 1.0, grid));
    expect_same_curve(allan::mtie(y.data(), y.size(), 1.0, grid), allan::mtie(copy, 1.0, grid));
    EXPECT_EQ(allan::welch_psd(y, 1.0).raw, allan::welch_psd(copy, 1.0).raw);
}

TEST(SeriesInputs, FloatSamplesGiveTheFloatCurve) {
    const std::vector<double> y = sample_series(2000);
    const std::vector<float> f(y.begin(), y.end());
    const Eigen::VectorXf copy = Eigen::Map<const Eigen::VectorXf>(f.data(), static_cast<Eigen::Index>(f.size()));
    expect_same_curve(allan::overlapping_avar(f, 1.0, allan::TauGrid::octave()),
                      allan::overlapping_avar(copy, 1.0, allan::TauGrid::octave()));
}

TEST(SeriesInputs, PerColumnIsOneCurvePerColumnInOrder) {
    const std::vector<double> a = sample_series(1500);
    Eigen::MatrixXd imu(1500, 3);
    for (Eigen::Index i = 0; i < imu.rows(); ++i)
        imu.row(i) << a[static_cast<std::size_t>(i)], 2.0 * a[static_cast<std::size_t>(i)], -a[static_cast<std::size_t>(i)] + 1.0;
    const std::vector<allan::Curve> curves = allan::per_column(
        imu, [](const auto& axis) { return allan::overlapping_avar(axis, 0.01, allan::TauGrid::octave()); });
    ASSERT_EQ(curves.size(), 3u);
    for (Eigen::Index j = 0; j < 3; ++j) {
        const Eigen::VectorXd column = imu.col(j);
        expect_same_curve(curves[static_cast<std::size_t>(j)], allan::overlapping_avar(column, 0.01, allan::TauGrid::octave()));
    }
    // The scale of each column shows in its variance: ×2 gives ×4 (a check independent of the code).
    EXPECT_NEAR(curves[1][0].avar / curves[0][0].avar, 4.0, 1e-12);
    EXPECT_NEAR(curves[2][0].avar / curves[0][0].avar, 1.0, 1e-12);
}

TEST(SeriesInputs, CurveCastKeepsEveryField) {
    const std::vector<double> y = sample_series(1000);
    const allan::Curve c = allan::overlapping_avar(y, 1.0, allan::TauGrid::octave());
    const allan::BasicCurve<float> f = allan::curve_cast<float>(c);
    ASSERT_EQ(f.size(), c.size());
    EXPECT_EQ(f.stat, c.stat);
    EXPECT_EQ(f.samples, c.samples);
    EXPECT_EQ(f.confidence, c.confidence);
    for (std::size_t k = 0; k < c.size(); ++k) {
        EXPECT_EQ(f[k].m, c[k].m);
        EXPECT_EQ(f[k].avar, static_cast<float>(c[k].avar));
        EXPECT_EQ(f[k].edf, static_cast<float>(c[k].edf));
        EXPECT_EQ(f[k].alpha, c[k].alpha);
    }
}

// A float curve is fitted: white noise of N = 0.02 u/√Hz at 100 Hz, 2e5 samples in float, recovers N.
// The sd of a white-noise coefficient from 2e5 samples is about 0.3 %; 3 % is ten of them.
TEST(SeriesInputs, AFloatCurveIsFittedAndRecoversTheWhiteNoiseCoefficient) {
    const double N = 0.02, tau0 = 0.01;
    const Eigen::VectorXd y = allan::simulate(allan::WhiteNoise{N}, tau0, 200000, 5);
    const Eigen::VectorXf yf = y.cast<float>();
    const allan::BasicCurve<float> curve = allan::overlapping_avar(yf, tau0, allan::TauGrid::octave());
    const allan::FitResult fit = allan::fit(curve, allan::Model{{allan::WhiteNoise{1.0}}});
    ASSERT_EQ(fit.model.terms.size(), 1u);
    EXPECT_NEAR(std::get<allan::WhiteNoise>(fit.model.terms[0]).N / N, 1.0, 0.03);
    const allan::FitResult automatic = allan::fit_auto(curve);
    ASSERT_FALSE(automatic.model.terms.empty());
}

}  // namespace
