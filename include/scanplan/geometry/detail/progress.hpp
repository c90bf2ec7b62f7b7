// Internal: progress lines of the geometry pipeline through its logger: one per stage when it
// ends, and within the long stages (visibility, overlaps) their share done every few seconds.
#pragma once

#include <scanplan/core/log.hpp>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace scanplan::geometry::detail {

/// Counts the units of one stage done (thread-safe) and logs "geometry: [k/K] stage  37% (x of n
/// what, s s)" at most every `interval_s`, then "... done" from finish(). A disabled logger costs
/// one relaxed increment per unit.
class progress_meter {
public:
    using clock = std::chrono::steady_clock;
    progress_meter(const logger& log, int stage, int stages, std::string name, std::size_t total, std::string what,
                   double interval_s)
        : log_(log), stage_(stage), stages_(stages), name_(std::move(name)), what_(std::move(what)), total_(total),
          interval_(interval_s), start_(clock::now()), last_(start_) {}

    void tick() {
        const std::size_t done = done_.fetch_add(1, std::memory_order_relaxed) + 1;
        if (!log_.enabled(log_level::info) || total_ == 0) return;
        std::unique_lock<std::mutex> lock(m_, std::try_to_lock);
        if (!lock.owns_lock()) return;
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_).count() < interval_ || done >= total_) return;
        last_ = now;
        line(done, false);
    }

    /// The stage's closing line (its share: 100%, or how far it got when stopped).
    void finish() {
        if (log_.enabled(log_level::info)) line(total_ == 0 ? 0 : done_.load(std::memory_order_relaxed), true);
    }

    std::size_t done() const { return done_.load(std::memory_order_relaxed); }

private:
    void line(std::size_t done, bool final_line) {
        const double s = std::chrono::duration<double>(clock::now() - start_).count();
        char buf[200];
        if (total_ == 0)
            std::snprintf(buf, sizeof buf, "geometry: [%d/%d] %-14s done (%.2f s)", stage_, stages_, name_.c_str(), s);
        else
            std::snprintf(buf, sizeof buf, "geometry: [%d/%d] %-14s %3.0f%% (%zu of %zu %s, %.2f s)%s", stage_, stages_,
                          name_.c_str(), 100.0 * static_cast<double>(done) / static_cast<double>(total_), done, total_,
                          what_.c_str(), s, final_line ? (done >= total_ ? " done" : " stopped") : "");
        log_(log_level::info, buf);
    }

    const logger& log_;
    int stage_, stages_;
    std::string name_, what_;
    std::size_t total_;
    double interval_;
    clock::time_point start_, last_;
    std::atomic<std::size_t> done_{0};
    std::mutex m_;
};

} // namespace scanplan::geometry::detail
