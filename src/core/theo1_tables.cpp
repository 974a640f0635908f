// Definitions of <allan/detail/theo1_tables.hpp>.

#include <allan/detail/theo1_tables.hpp>

#include <cmath>

namespace allan::detail {

double theo1_bias_ratio(int alpha, std::int64_t m) {
    struct Fit {
        double a, b, c;
    };
    static constexpr Fit fit[5] = {
        {0.09, 0.74, 0.40},    // α = 2, white PM
        {0.14, 0.82, 0.30},    // α = 1, flicker PM
        {1.00, 0.00, 0.00},    // α = 0, white FM
        {1.87, -1.05, 0.79},   // α = −1, flicker FM
        {2.70, -1.53, 0.85},   // α = −2, random-walk FM
    };
    const Fit& f = fit[2 - alpha];
    const double r = 0.75 * static_cast<double>(m);
    return f.a + f.b / std::pow(r, f.c);
}

double theo1_edf_fit(int alpha, std::int64_t m, std::int64_t n_phase) {
    const double n = static_cast<double>(n_phase), r = 0.75 * static_cast<double>(m);
    switch (alpha) {
        case 2: return 0.86 * (n + 1) * (n - 4 * r / 3) / (n - r) * r / (r + 1.14);
        case 1: return (4.798 * n * n - 6.374 * n * r + 12.387 * r) / (std::sqrt(r + 36.6) * (n - r)) * r / (r + 0.3);
        case 0: return ((4.1 * n + 0.8) / r - (3.1 * n + 6.5) / n) * std::pow(r, 1.5) / (std::pow(r, 1.5) + 5.2);
        case -1: return (2 * n * n - 1.3 * n * r - 3.5 * r) / (n * r) * r * r * r / (r * r * r + 2.3);
        default: {
            const double q = 4.4 * n;
            return (q - 2) / (2.9 * r) * ((q - 1) * (q - 1) - 8.6 * r * (q - 1) + 11.4 * r * r) / ((q - 3) * (q - 3));
        }
    }
}

int theo_br_alpha(double ratio) {
    static constexpr double nominal[5] = {0.4, 0.6, 1.0, 1.71, 2.24};  // α = 2 … −2
    for (int i = 0; i < 4; ++i)
        if (ratio < std::sqrt(nominal[i] * nominal[i + 1])) return 2 - i;
    return -2;
}

}  // namespace allan::detail
