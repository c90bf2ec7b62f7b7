// Dominated candidates for the fewest-standpoints level with a connected
// registration network: candidates some other candidate can always replace.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// q dominates p when q sees every coverage row p sees and the closed
/// registrability neighbourhoods nest: N[p] within N[q] (so p and q are
/// registrable). Replacing p by q in a plan keeps every row covered and the
/// network connected (p's neighbours are q's), and never adds a standpoint;
/// dominance is transitive, so dropping every dominated candidate (ties: the
/// higher id) keeps an optimal plan. Valid for redundancy 1 only. Fixed
/// candidates are never dropped. Returns dropped[v] = 1 for dropped v; with
/// `dominator`, also (*dominator)[v] = the q that dominates a dropped v (-1
/// for a kept one); follow it to a kept candidate with kept_replacement.
inline std::vector<char> dominated_candidates(int n, const std::vector<std::vector<int>>& rows,
                                              const std::vector<std::pair<int, int>>& edges,
                                              const std::vector<int>& fixed, std::vector<int>* dominator = nullptr) {
    using word = std::uint64_t;
    const std::size_t row_words = (rows.size() + 63) / 64, node_words = (static_cast<std::size_t>(n) + 63) / 64;
    std::vector<word> row_bits(static_cast<std::size_t>(n) * row_words, 0), nbr_bits(static_cast<std::size_t>(n) * node_words, 0);
    auto set = [](std::vector<word>& bits, std::size_t words, int v, std::size_t i) {
        bits[static_cast<std::size_t>(v) * words + i / 64] |= word(1) << (i % 64);
    };
    for (std::size_t r = 0; r < rows.size(); ++r)
        for (int v : rows[r]) set(row_bits, row_words, v, r);
    std::vector<std::vector<int>> adj(n);
    for (int v = 0; v < n; ++v) set(nbr_bits, node_words, v, static_cast<std::size_t>(v));
    for (auto [a, b] : edges) {
        if (a == b) continue;
        set(nbr_bits, node_words, a, static_cast<std::size_t>(b));
        set(nbr_bits, node_words, b, static_cast<std::size_t>(a));
        adj[a].push_back(b);
        adj[b].push_back(a);
    }
    auto subset = [](const word* a, const word* b, std::size_t words) {
        for (std::size_t i = 0; i < words; ++i)
            if (a[i] & ~b[i]) return false;
        return true;
    };
    auto equal = [](const word* a, const word* b, std::size_t words) { return std::equal(a, a + words, b); };
    std::vector<char> is_fixed(n, 0), dropped(n, 0);
    if (dominator) dominator->assign(static_cast<std::size_t>(n), -1);
    for (int f : fixed) is_fixed[f] = 1;
    for (int p = 0; p < n; ++p) {
        if (is_fixed[p]) continue;
        const word* rp = row_bits.data() + static_cast<std::size_t>(p) * row_words;
        const word* np = nbr_bits.data() + static_cast<std::size_t>(p) * node_words;
        for (int q : adj[p]) { // N[p] within N[q] needs q in N[p]
            const word* rq = row_bits.data() + static_cast<std::size_t>(q) * row_words;
            const word* nq = nbr_bits.data() + static_cast<std::size_t>(q) * node_words;
            if (!subset(rp, rq, row_words) || !subset(np, nq, node_words)) continue;
            // Mutual dominance (identical rows and neighbourhoods): keep the lower id.
            const bool mutual = equal(rp, rq, row_words) && equal(np, nq, node_words);
            if (mutual && q > p && !is_fixed[p]) continue;
            dropped[p] = 1;
            if (dominator) (*dominator)[p] = q;
            break;
        }
    }
    return dropped;
}

/// The kept candidate that replaces v: v itself when kept, else the end of
/// its chain of dominators (acyclic: strict dominance, ties broken by id).
inline int kept_replacement(int v, const std::vector<int>& dominator) {
    for (std::size_t steps = 0; dominator[v] >= 0 && steps <= dominator.size(); ++steps) v = dominator[v];
    return v;
}

} // namespace scanplan::scan::detail
