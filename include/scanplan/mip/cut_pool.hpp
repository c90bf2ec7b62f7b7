// The cut pool: every cut and lazy constraint found so far, deduplicated by
// fingerprint, with an age counting the rounds it has been slack.
#pragma once

#include "cut.hpp"

#include <cstdint>
#include <unordered_set>
#include <vector>

namespace scanplan::mip {

class cut_pool {
public:
    struct entry {
        cut row;
        int age = 0;     ///< consecutive LP solves in which the row was slack
        int lp_row = -1; ///< its row in the LP, -1 when not in the LP
        bool lazy = false; ///< from enforce(): part of the model, never aged out
    };

    /// Adds a normalized cut; returns its pool index, or -1 for a duplicate.
    int add(cut c, bool lazy) {
        const std::uint64_t fp = c.fingerprint();
        if (!seen_.insert(fp).second) {
            ++duplicates_;
            return -1;
        }
        entries_.push_back({std::move(c), 0, -1, lazy});
        return static_cast<int>(entries_.size()) - 1;
    }

    std::vector<entry>& entries() { return entries_; }
    const std::vector<entry>& entries() const { return entries_; }
    std::size_t size() const { return entries_.size(); }
    std::int64_t duplicates() const { return duplicates_; }

private:
    std::vector<entry> entries_;
    std::unordered_set<std::uint64_t> seen_;
    std::int64_t duplicates_ = 0;
};

} // namespace scanplan::mip
