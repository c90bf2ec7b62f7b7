// Work limits and cooperative stopping: a time limit, iteration and node
// caps, and a stop flag that another thread or a signal handler may raise.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace scanplan {

struct limits {
    double time_limit_s = std::numeric_limits<double>::infinity();
    std::int64_t iteration_limit = std::numeric_limits<std::int64_t>::max();
    std::int64_t node_limit = std::numeric_limits<std::int64_t>::max();
    double relative_gap = 1e-9;    ///< MIP: prune nodes within (incumbent - bound) / max(1, |incumbent|) of this
    double absolute_gap = 1e-9;    ///< MIP: prune nodes within this of the incumbent
    const std::atomic<bool>* stop = nullptr; ///< raised by the caller to stop cleanly
};

/// Wall-clock stopwatch that also answers "is the deadline or a stop request reached?".
class deadline {
public:
    explicit deadline(const limits& l = {}) : start_(clock::now()), limit_s_(l.time_limit_s), stop_(l.stop) {}
    double elapsed_s() const {
        return std::chrono::duration<double>(clock::now() - start_).count();
    }
    bool time_up() const { return elapsed_s() >= limit_s_; }
    bool stop_requested() const { return stop_ && stop_->load(std::memory_order_relaxed); }

private:
    using clock = std::chrono::steady_clock;
    clock::time_point start_;
    double limit_s_;
    const std::atomic<bool>* stop_;
};

} // namespace scanplan
