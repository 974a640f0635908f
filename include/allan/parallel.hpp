#pragma once
/// @file
/// How many threads the library's kernels and resampling loops may use, and the one loop they share
/// (parallel_for, also for a caller's own deterministic loops).
///
/// The work is always cut into the same tasks, whatever the thread count, and partial results are
/// combined in task order: every result is bitwise the same for 1, 2 or 64 threads. The count is a
/// process-wide setting, like OpenMP's: `set_threads(n)`, 0 (the default) meaning the hardware
/// concurrency; the environment variable ALLAN_THREADS, when set, gives the default. A loop started
/// inside another one's task runs on the calling thread, so nesting never oversubscribes.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace allan {

namespace detail {

inline unsigned threads_from_environment() {
    const char* text = std::getenv("ALLAN_THREADS");
    if (text == nullptr || *text == '\0') return 0;
    char* end = nullptr;
    const unsigned long n = std::strtoul(text, &end, 10);
    return end != nullptr && *end == '\0' && n <= 4096 ? static_cast<unsigned>(n) : 0;
}

inline std::atomic<unsigned>& thread_setting() {
    static std::atomic<unsigned> setting{threads_from_environment()};
    return setting;
}

inline bool& inside_parallel_task() {
    thread_local bool inside = false;
    return inside;
}

}  // namespace detail

/// Sets the threads the library may use; 0 = the hardware concurrency. Results do not depend on it.
inline void set_threads(unsigned n) { detail::thread_setting().store(n); }

/// The threads the library uses now (at least 1).
inline unsigned threads() {
    const unsigned n = detail::thread_setting().load();
    if (n > 0) return n;
    return std::max(1u, std::thread::hardware_concurrency());
}

/// Sets the thread count for a scope and restores the previous setting at its end.
class ScopedThreads {
public:
    explicit ScopedThreads(unsigned n) : previous_(detail::thread_setting().exchange(n)) {}
    ~ScopedThreads() { detail::thread_setting().store(previous_); }
    ScopedThreads(const ScopedThreads&) = delete;
    ScopedThreads& operator=(const ScopedThreads&) = delete;

private:
    unsigned previous_;
};

/// Runs body(task) for every task in [0, tasks), on up to threads() threads (no more than
/// tasks / min_tasks_per_thread), each taking the next task from a shared counter. The first exception
/// thrown by a task is rethrown here, after every thread has stopped. The caller must make each task's
/// result independent of which thread runs it, and combine the results in task order.
template <class Body>
void parallel_for(std::int64_t tasks, Body&& body, std::int64_t min_tasks_per_thread = 1) {
    if (tasks <= 0) return;
    const std::int64_t by_work = std::max<std::int64_t>(1, tasks / std::max<std::int64_t>(1, min_tasks_per_thread));
    const auto workers = detail::inside_parallel_task() ? 1 : std::min<std::int64_t>(threads(), by_work);
    if (workers <= 1) {
        for (std::int64_t t = 0; t < tasks; ++t) body(t);
        return;
    }
    std::atomic<std::int64_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&] {
        detail::inside_parallel_task() = true;
        for (std::int64_t t = next.fetch_add(1); t < tasks; t = next.fetch_add(1)) {
            try {
                body(t);
            } catch (...) {
                const std::lock_guard<std::mutex> lock(failure_mutex);
                if (!failure) failure = std::current_exception();
                next.store(tasks);  // the other threads stop at their next task
            }
        }
        detail::inside_parallel_task() = false;
    };
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(workers - 1));
    for (std::int64_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace allan
