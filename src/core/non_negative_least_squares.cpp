// Definitions of <allan/detail/non_negative_least_squares.hpp>.

#include <allan/detail/non_negative_least_squares.hpp>

#include <algorithm>
#include <vector>

namespace allan::detail {

Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
    const Eigen::Index n = A.cols();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<bool> passive(static_cast<std::size_t>(n), false);
    for (int outer = 0; outer < 3 * static_cast<int>(n) + 3; ++outer) {
        const Eigen::VectorXd w = A.transpose() * (b - A * x);
        Eigen::Index best = -1;
        for (Eigen::Index j = 0; j < n; ++j)
            if (!passive[static_cast<std::size_t>(j)] && w(j) > 1e-12 * (1 + w.cwiseAbs().maxCoeff()) && (best < 0 || w(j) > w(best))) best = j;
        if (best < 0) break;
        passive[static_cast<std::size_t>(best)] = true;
        for (int inner = 0; inner < 3 * static_cast<int>(n) + 3; ++inner) {
            std::vector<Eigen::Index> cols;
            for (Eigen::Index j = 0; j < n; ++j)
                if (passive[static_cast<std::size_t>(j)]) cols.push_back(j);
            Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(cols.size()));
            for (std::size_t k = 0; k < cols.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
            const Eigen::VectorXd z = Ap.colPivHouseholderQr().solve(b);
            if ((z.array() > 0).all()) {
                x.setZero();
                for (std::size_t k = 0; k < cols.size(); ++k) x(cols[k]) = z(static_cast<Eigen::Index>(k));
                break;
            }
            // Step from x toward z until the first passive coefficient reaches zero; drop it.
            double alpha = 1;
            for (std::size_t k = 0; k < cols.size(); ++k) {
                const double zk = z(static_cast<Eigen::Index>(k)), xk = x(cols[k]);
                if (zk <= 0 && xk - zk > 0) alpha = std::min(alpha, xk / (xk - zk));
            }
            for (std::size_t k = 0; k < cols.size(); ++k) {
                double& xk = x(cols[k]);
                xk += alpha * (z(static_cast<Eigen::Index>(k)) - xk);
                if (xk <= 1e-300) {
                    xk = 0;
                    passive[static_cast<std::size_t>(cols[k])] = false;
                }
            }
        }
    }
    return x;
}

}  // namespace allan::detail
