// Internal: the max-flow network shared by the s-t and vertex minimum cuts:
// fixed-point arcs, Boost's push-relabel, and the source shore of the residual network.
#pragma once

#include "boost_graphs.hpp"

#include <boost/graph/push_relabel_max_flow.hpp>

#include <cstdint>
#include <vector>

namespace scanplan::graph::detail {

/// A directed flow network on nodes 0..n-1 with integer capacities.
class flow_network {
public:
    explicit flow_network(std::size_t n) : g_(n) {}

    /// The arc a -> b with capacity cap, and its reverse arc of capacity 0.
    void add_arc(int a, int b, std::int64_t cap) {
        const auto e = boost::add_edge(static_cast<std::size_t>(a), static_cast<std::size_t>(b), g_).first;
        const auto r = boost::add_edge(static_cast<std::size_t>(b), static_cast<std::size_t>(a), g_).first;
        g_[e].capacity = cap;
        g_[r].capacity = 0;
        g_[e].reverse = r;
        g_[r].reverse = e;
    }

    /// Pushes a maximum flow from s to t; afterwards the residuals hold it.
    /// When no arc path of positive capacity joins them the flow is zero and
    /// push-relabel is not run (Boost's own is_flow() check fails on such
    /// networks: it asserts on graphs whose sink the preflow never reaches).
    void max_flow(int s, int t) {
        for (auto [it, end] = boost::edges(g_); it != end; ++it) g_[*it].residual = g_[*it].capacity;
        if (!reaches(s, t)) return;
        boost::push_relabel_max_flow(g_, static_cast<std::size_t>(s), static_cast<std::size_t>(t),
                                     boost::capacity_map(boost::get(&flow_arc::capacity, g_))
                                         .residual_capacity_map(boost::get(&flow_arc::residual, g_))
                                         .reverse_edge_map(boost::get(&flow_arc::reverse, g_))
                                         .vertex_index_map(boost::get(boost::vertex_index, g_)));
    }

    /// The nodes reachable from s over arcs whose residual exceeds
    /// `saturated`, never entering `avoid` (-1: none); 1 marks a node.
    std::vector<char> residual_shore(int s, double saturated, int avoid = -1) const {
        std::vector<char> in(boost::num_vertices(g_), 0);
        std::vector<int> queue{s};
        in[static_cast<std::size_t>(s)] = 1;
        for (std::size_t head = 0; head < queue.size(); ++head)
            for (auto [it, end] = boost::out_edges(static_cast<std::size_t>(queue[head]), g_); it != end; ++it) {
                const auto w = static_cast<int>(boost::target(*it, g_));
                if (!in[static_cast<std::size_t>(w)] && w != avoid && static_cast<double>(g_[*it].residual) > saturated) {
                    in[static_cast<std::size_t>(w)] = 1;
                    queue.push_back(w);
                }
            }
        return in;
    }

private:
    bool reaches(int s, int t) const { return residual_shore(s, 0.0)[static_cast<std::size_t>(t)] != 0; }

    flow_graph g_;
};

} // namespace scanplan::graph::detail
