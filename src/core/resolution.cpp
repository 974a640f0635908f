// Definitions of <allan/resolution.hpp>.

#include <allan/resolution.hpp>

namespace allan {

namespace detail::resolution {

std::vector<double> levels(const std::vector<double>& v, double merge) {
    std::vector<double> out{v.front()};
    for (std::size_t i = 1; i < v.size(); ++i)
        if (v[i] - v[i - 1] > merge) out.push_back(v[i]);
    return out;
}

double lattice_step(const std::vector<double>& level, double jitter) {
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < level.size(); ++i) smallest = std::min(smallest, level[i] - level[i - 1]);
    double multiples = 0;
    for (std::size_t i = 1; i < level.size(); ++i) multiples += std::round((level[i] - level[i - 1]) / smallest);
    const double q = (level.back() - level.front()) / multiples;
    const double tolerance = lattice_tolerance * q + 2 * jitter;
    for (std::size_t i = 1; i < level.size(); ++i) {
        const double gap = level[i] - level[i - 1];
        if (std::abs(gap - std::round(gap / q) * q) > tolerance) return 0;
    }
    return q;
}

Moments combine(Moments a, const Moments& b) {
    if (b.count == 0) return a;
    if (a.count == 0) return b;
    const double offset = b.shift - a.shift;  // b's values about a's shift: d + offset
    const double nb = static_cast<double>(b.count);
    a.squares += b.squares + 2 * offset * b.sum + nb * offset * offset;
    a.sum += b.sum + nb * offset;
    a.count += b.count;
    a.low = std::min(a.low, b.low);
    a.high = std::max(a.high, b.high);
    return a;
}

}  // namespace detail::resolution
}  // namespace allan
