#pragma once
/// @file
/// Per-scalar numeric choices in one place, so that no tolerance literal is scattered through the code.

#include <type_traits>

namespace allan {

/// What the kernels use for a data scalar type.
/// `accumulator`: the type of prefix sums and sums of squares; float data are summed in double,
/// because a float cumulative sum over 1e6 samples loses the short-τ differences.
/// `offset_tolerance`: the relative change a constant data offset of 6.4e6 may cause (docs/design.md §2),
/// given unit-scale noise.
template <class Scalar>
struct ScalarTraits {
    using accumulator = std::conditional_t<(sizeof(Scalar) < sizeof(double)), double, Scalar>;
    static constexpr double offset_tolerance = 1e-7;
};

}  // namespace allan
