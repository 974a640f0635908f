#pragma once
/// @file
/// Which instruction set the kernels' hot loops use, chosen once at run time (no -march=native needed).
///
/// Every build has the portable path (plain C++ and Eigen, as compiled). On x86-64 with GCC or Clang the
/// AVX2+FMA and AVX-512F paths are compiled too, each in functions of their own target, and the best one
/// the processor and operating system support is taken by default. The environment variable ALLAN_SIMD
/// (`portable`, `avx2` or `avx512`) sets the initial choice; a value the machine cannot run, or an unknown
/// one, gives the best available path. Every path gives the same results to 1e-12 relative (the order in
/// which the terms are added differs); on one path, results are bitwise independent of the thread count.

#include <allan/error.hpp>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ALLAN_SIMD_X86 1  ///< the AVX2 and AVX-512 kernels are compiled (detail/simd_kernels.hpp)
#else
#define ALLAN_SIMD_X86 0
#endif

namespace allan {

/// The instruction sets of the kernels: baseline (SSE2 on x86-64), AVX2 with FMA, AVX-512 Foundation.
enum class SimdPath { portable, avx2, avx512 };

inline const char* to_string(SimdPath path) {
    switch (path) {
        case SimdPath::portable: return "portable";
        case SimdPath::avx2: return "avx2";
        case SimdPath::avx512: return "avx512";
    }
    return "unknown";
}

namespace detail {

/// Whether this processor and operating system can run `path` (libgcc and compiler-rt check XCR0 too).
inline bool simd_path_supported(SimdPath path) {
    switch (path) {
        case SimdPath::portable: return true;
#if ALLAN_SIMD_X86
        case SimdPath::avx2:
            __builtin_cpu_init();  // needed when called before main (a static constructor)
            return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
        case SimdPath::avx512:
            __builtin_cpu_init();
            return __builtin_cpu_supports("avx512f");
#endif
        default: return false;
    }
}

inline SimdPath best_simd_path() {
    if (simd_path_supported(SimdPath::avx512)) return SimdPath::avx512;
    if (simd_path_supported(SimdPath::avx2)) return SimdPath::avx2;
    return SimdPath::portable;
}

/// ALLAN_SIMD when it names a path this machine runs, else the best one.
inline SimdPath simd_path_from_environment() {
    const char* text = std::getenv("ALLAN_SIMD");
    if (text != nullptr) {
        for (SimdPath p : {SimdPath::portable, SimdPath::avx2, SimdPath::avx512})
            if (std::strcmp(text, to_string(p)) == 0 && simd_path_supported(p)) return p;
    }
    return best_simd_path();
}

inline std::atomic<SimdPath>& simd_setting() {
    static std::atomic<SimdPath> setting{simd_path_from_environment()};
    return setting;
}

}  // namespace detail

/// The paths this machine can run, portable first.
inline std::vector<SimdPath> available_simd_paths() {
    std::vector<SimdPath> paths;
    for (SimdPath p : {SimdPath::portable, SimdPath::avx2, SimdPath::avx512})
        if (detail::simd_path_supported(p)) paths.push_back(p);
    return paths;
}

/// The path the kernels use now.
inline SimdPath simd_path() { return detail::simd_setting().load(std::memory_order_relaxed); }

/// Makes the kernels use `path` from now on, process-wide; throws invalid_argument if this machine
/// cannot run it (see available_simd_paths()).
inline void set_simd_path(SimdPath path) {
    if (!detail::simd_path_supported(path))
        detail::throw_invalid_argument(std::string("the ") + to_string(path) +
                                       " kernels cannot run on this machine (or were not compiled for it)");
    detail::simd_setting().store(path, std::memory_order_relaxed);
}

/// Sets the path for a scope and restores the previous one at its end.
class ScopedSimdPath {
public:
    explicit ScopedSimdPath(SimdPath path) : previous_(simd_path()) { set_simd_path(path); }
    ~ScopedSimdPath() { detail::simd_setting().store(previous_, std::memory_order_relaxed); }
    ScopedSimdPath(const ScopedSimdPath&) = delete;
    ScopedSimdPath& operator=(const ScopedSimdPath&) = delete;

private:
    SimdPath previous_;
};

}  // namespace allan
