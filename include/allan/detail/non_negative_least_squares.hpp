#pragma once
// Non-negative least squares for the few columns of a noise model: the fit's linear start (fit.hpp) and
// the weights of a flicker bank (kalman.hpp). Eigen 3.4 has no NNLS of its own.

#include <Eigen/Core>
#include <Eigen/QR>


namespace allan::detail {

/// Non-negative least squares min ‖Ax − b‖, x >= 0 (Lawson & Hanson 1974, ch. 23, the active-set method),
/// for the few columns of a model.
Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

}  // namespace allan::detail
