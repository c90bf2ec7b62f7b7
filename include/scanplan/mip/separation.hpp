// The separators of a branch-and-cut search with their statistics: checks
// candidates against every constraint family, enforces at integral points, separates at fractional ones.
#pragma once

#include "../core/error.hpp"
#include "separator.hpp"

#include <chrono>
#include <span>
#include <string>
#include <vector>

namespace scanplan::mip {

/// Every separator registered with the driver, each with its counters.
class separation {
public:
    template <separator S>
    void add(S& s) {
        seps_.emplace_back(s);
        stats_.push_back({s.name()});
    }
    /// Registers an already type-erased separator (it still references the user's object).
    void add_erased(const any_separator& s) {
        seps_.push_back(s);
        stats_.push_back({s.name()});
    }
    bool empty() const { return seps_.empty(); }
    const std::vector<separator_statistics>& statistics() const { return stats_; }

    /// Is x feasible for every constraint family? (`count`: add to check_calls.)
    bool check(std::span<const double> x, bool count = true) {
        for (std::size_t s = 0; s < seps_.size(); ++s) {
            if (!seps_[s].is_constraint_family()) continue;
            if (count) ++stats_[s].check_calls;
            if (!seps_[s].check(x)) return false;
        }
        return true;
    }

    /// At integral x: every family whose check fails adds its lazy rows to
    /// `sink`; returns false when x satisfies every family. A family that
    /// rejects x and adds nothing is a broken separator (mip.enforce_failed).
    bool enforce(std::span<const double> x, int depth, cut_sink& sink) {
        bool violated = false;
        const separation_point p{x, true, depth};
        for (std::size_t s = 0; s < seps_.size(); ++s) {
            if (!seps_[s].is_constraint_family()) continue;
            const auto t0 = std::chrono::steady_clock::now();
            ++stats_[s].check_calls;
            if (!seps_[s].check(x)) {
                violated = true;
                ++stats_[s].enforce_calls;
                const std::size_t before = sink.size();
                seps_[s].enforce(p, sink);
                stats_[s].cuts += static_cast<std::int64_t>(sink.size() - before);
                if (sink.size() == before)
                    throw invalid_argument("mip.enforce_failed", "separator '" + seps_[s].name() +
                                                                     "' rejected an integral point but added no constraint");
            }
            stats_[s].seconds += seconds_since(t0);
        }
        return violated;
    }

    /// At a fractional x: every cut separator may add cuts to `sink`.
    void separate(std::span<const double> x, int depth, cut_sink& sink) {
        const separation_point p{x, false, depth};
        for (std::size_t s = 0; s < seps_.size(); ++s) {
            if (!seps_[s].is_cut_separator()) continue;
            const auto t0 = std::chrono::steady_clock::now();
            ++stats_[s].separate_calls;
            const std::size_t before = sink.size();
            seps_[s].separate(p, sink);
            stats_[s].cuts += static_cast<std::int64_t>(sink.size() - before);
            stats_[s].seconds += seconds_since(t0);
        }
    }

private:
    static double seconds_since(std::chrono::steady_clock::time_point t0) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    std::vector<any_separator> seps_;
    std::vector<separator_statistics> stats_;
};

} // namespace scanplan::mip
