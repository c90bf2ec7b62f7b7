// Internal: runs a stage's work on a few threads (the geometry pipeline's
// visibility and overlaps) and passes the first exception on to the caller.
#pragma once

#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace scanplan::geometry::detail {

/// Calls work(t) for t = 0 .. threads-1, each on its own thread (on the
/// calling thread when threads <= 1); rethrows the first exception thrown.
template <class Work>
void run_on_threads(unsigned threads, const Work& work) {
    if (threads <= 1) {
        work(0u);
        return;
    }
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex m;
    for (unsigned t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            try {
                work(t);
            } catch (...) {
                std::lock_guard<std::mutex> lock(m);
                if (!failure) failure = std::current_exception();
            }
        });
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
}

} // namespace scanplan::geometry::detail
