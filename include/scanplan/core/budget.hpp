// budget: the time a computation may still use (a deadline on the steady clock) and the
// caller's stop flag, handed down unchanged from the CLI to the simplex; share(f) splits it.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

namespace scanplan {

/// A deadline and a stop flag. A budget is a point in time, not a duration:
/// copying it down a call chain hands the callee exactly what is left, so no
/// caller computes `limit - elapsed`. The default budget has no deadline and
/// no stop flag. Every query is cheap (one clock read) and thread-safe.
class budget {
public:
    using clock = std::chrono::steady_clock;

    budget() = default;

    /// `seconds` from now (infinity or NaN: no deadline; 0 or negative:
    /// already expired), stopped early when *stop becomes true.
    static budget after_seconds(double seconds, const std::atomic<bool>* stop = nullptr) {
        budget b;
        b.stop_ = stop;
        if (seconds < std::numeric_limits<double>::infinity()) {
            b.limited_ = true;
            b.end_ = clock::now() + to_duration(std::max(0.0, seconds));
        }
        return b;
    }
    /// No deadline; stopped only by *stop.
    static budget until_stopped(const std::atomic<bool>* stop) {
        budget b;
        b.stop_ = stop;
        return b;
    }

    bool has_deadline() const { return limited_; }
    /// Seconds left (0 once expired, infinity without a deadline).
    double remaining_s() const {
        if (!limited_) return std::numeric_limits<double>::infinity();
        return std::max(0.0, std::chrono::duration<double>(end_ - clock::now()).count());
    }
    bool expired() const { return limited_ && clock::now() >= end_; }
    bool stop_requested() const { return stop_ && stop_->load(std::memory_order_relaxed); }
    /// Expired or stopped: the computation should return what it has.
    bool exhausted() const { return stop_requested() || expired(); }
    const std::atomic<bool>* stop_flag() const { return stop_; }

    /// The fraction `f` (0..1) of what is left, from now; the same stop flag.
    /// Without a deadline the share has none either.
    budget share(double f) const {
        if (!limited_) return *this;
        budget b = *this;
        b.end_ = clock::now() + to_duration(std::clamp(f, 0.0, 1.0) * remaining_s());
        return b;
    }
    /// At most `seconds` from now, and never past this budget's deadline.
    budget at_most(double seconds) const {
        const budget cap = after_seconds(seconds, stop_);
        if (!limited_ || (cap.limited_ && cap.end_ < end_)) return cap;
        return *this;
    }
    /// This deadline with another stop flag (a caller's Ctrl-C, say).
    budget with_stop(const std::atomic<bool>* stop) const {
        budget b = *this;
        b.stop_ = stop;
        return b;
    }

private:
    static clock::duration to_duration(double seconds) {
        // Clamp to a century: beyond that, the clock's representation could overflow.
        return std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(std::min(seconds, 3.15e9)));
    }

    clock::time_point end_{};
    bool limited_ = false;
    const std::atomic<bool>* stop_ = nullptr;
};

/// Wall-clock seconds since construction (for logs and reports; limits are budgets).
class stopwatch {
public:
    stopwatch() : start_(std::chrono::steady_clock::now()) {}
    double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

private:
    std::chrono::steady_clock::time_point start_;
};

} // namespace scanplan
