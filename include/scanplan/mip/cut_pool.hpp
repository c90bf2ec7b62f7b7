// The cut pool: every cut and lazy constraint found so far, deduplicated by
// fingerprint, each knowing whether (and where) it is in the LP.
#pragma once

#include "cut.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace scanplan::mip {

class cut_pool {
public:
    struct entry {
        cut row;
        int lp_row = -1; ///< its row in the LP, -1 when not in the LP
        bool lazy = false; ///< from enforce(): part of the model, never aged out
        int slack_solves = 0; ///< node LPs in a row whose optimum left the row slack (its logical basic)
    };

    /// Adds a normalized cut; returns its pool index, or -1 for a duplicate.
    int add(cut c, bool lazy) {
        const std::uint64_t fp = c.fingerprint();
        if (!seen_.emplace(fp, static_cast<int>(entries_.size())).second) {
            ++duplicates_;
            return -1;
        }
        entries_.push_back({std::move(c), -1, lazy, 0});
        return static_cast<int>(entries_.size()) - 1;
    }

    /// Pool index of a cut with the same fingerprint, or -1.
    int find(const cut& c) const {
        auto it = seen_.find(c.fingerprint());
        return it == seen_.end() ? -1 : it->second;
    }

    std::vector<entry>& entries() { return entries_; }
    const std::vector<entry>& entries() const { return entries_; }
    std::size_t size() const { return entries_.size(); }
    std::int64_t duplicates() const { return duplicates_; }

private:
    std::vector<entry> entries_;
    std::unordered_map<std::uint64_t, int> seen_;
    std::int64_t duplicates_ = 0;
};

} // namespace scanplan::mip
