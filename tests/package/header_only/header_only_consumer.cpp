// allan::allan alone from the installed package (headers and liballan): exits 0 if the overlapping AVAR of the alternating rate series
// +1, −1, +1, … is 2 at m = 1 (each term (ȳ_{i+1} − ȳ_i)²/2 = 4/2) and 0 at m = 2 (every pair averages to 0),
// and allan::version() is the package's version.

#include <allan/variance.hpp>
#include <allan/version.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

int main() {
    Eigen::VectorXd y(64);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = i % 2 == 0 ? 1.0 : -1.0;
    const allan::Curve c = allan::overlapping_avar(y, /*tau0 [s]*/ 1.0, allan::TauGrid::octave());
    std::printf("allan %s: oavar(1) = %.17g, oavar(2) = %.17g\n", allan::version(), c[0].avar, c[1].avar);
    const bool closed_form = c[0].m == 1 && c[1].m == 2 && std::abs(c[0].avar - 2.0) < 1e-12 && std::abs(c[1].avar) < 1e-12;
    return closed_form && std::strcmp(allan::version(), ALLAN_PACKAGE_VERSION) == 0 ? 0 : 1;
}
