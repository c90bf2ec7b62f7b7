// A separator that keeps the subgraph induced by the chosen nodes connected,
// with vertex-cut inequalities x(C) >= x_i + x_j - 1 over node variables only.
#pragma once

#include "../../core/tolerances.hpp"
#include "../../mip/separator.hpp"

#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// Node v is column v. For chosen i and j in different components of the
/// chosen nodes' induced subgraph, C = the unchosen neighbours of i's
/// component separates them, so x(C) >= x_i + x_j - 1 is violated; valid for
/// every plan whose chosen nodes induce a connected subgraph.
class induced_connectivity {
public:
    induced_connectivity(int num_nodes, const std::vector<std::pair<int, int>>& edges, tolerances tol = {})
        : n_(num_nodes), adj_(num_nodes), tol_(tol) {
        for (auto [u, v] : edges) {
            adj_[u].push_back(v);
            adj_[v].push_back(u);
        }
    }

    std::string name() const { return "registration connectivity"; }

    bool check(std::span<const double> x) const { return components(x).size() <= 1; }

    void enforce(const mip::separation_point& p, mip::cut_sink& sink) {
        const auto comps = components(p.x);
        if (comps.size() <= 1) return;
        std::vector<char> in(n_, 0);
        for (std::size_t c = 0; c < comps.size(); ++c) {
            const auto& S = comps[c];
            const int j = comps[(c + 1) % comps.size()].front(); // a chosen node outside S
            std::fill(in.begin(), in.end(), 0);
            for (int v : S) in[v] = 1;
            std::vector<char> seen(n_, 0);
            mip::cut cut;
            for (int v : S)
                for (int w : adj_[v])
                    if (!in[w] && !seen[w]) {
                        seen[w] = 1;
                        cut.index.push_back(w);
                        cut.value.push_back(1.0);
                    }
            // i: the first node of S; x(C) - x_i - x_j >= -1
            cut.index.push_back(S.front());
            cut.value.push_back(-1.0);
            cut.index.push_back(j);
            cut.value.push_back(-1.0);
            cut.lower = -1.0;
            cut.upper = lp::inf;
            sink.add(std::move(cut));
        }
    }

    void separate(const mip::separation_point&, mip::cut_sink&) {}

private:
    /// Components of the chosen nodes (x > 0.5) in the induced subgraph.
    std::vector<std::vector<int>> components(std::span<const double> x) const {
        std::vector<int> comp(n_, -1);
        std::vector<std::vector<int>> out;
        for (int s = 0; s < n_; ++s) {
            if (x[s] <= 0.5 || comp[s] >= 0) continue;
            std::vector<int> members{s}, stack{s};
            comp[s] = static_cast<int>(out.size());
            while (!stack.empty()) {
                const int v = stack.back();
                stack.pop_back();
                for (int w : adj_[v])
                    if (x[w] > 0.5 && comp[w] < 0) {
                        comp[w] = comp[s];
                        members.push_back(w);
                        stack.push_back(w);
                    }
            }
            out.push_back(std::move(members));
        }
        return out;
    }

    int n_;
    std::vector<std::vector<int>> adj_;
    tolerances tol_;
};

static_assert(mip::separator<induced_connectivity>);

} // namespace scanplan::scan::detail
