// The open nodes of a branch-and-cut search, retrievable both by best bound
// and by best estimate (two heaps over one store, with lazy deletion).
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <tuple>
#include <utility>
#include <vector>

namespace scanplan::mip::detail {

/// Node needs members `double bound`, `double estimate`, `int depth`.
template <class Node>
class node_queue {
public:
    void push(Node n) {
        int id;
        if (!free_.empty()) {
            id = free_.back();
            free_.pop_back();
        } else {
            id = static_cast<int>(slots_.size());
            slots_.emplace_back();
        }
        by_bound_.push({n.bound, -n.depth, id});
        by_estimate_.push({n.estimate, -n.depth, id});
        slots_[id] = std::move(n);
        ++count_;
    }
    bool empty() const { return count_ == 0; }
    std::size_t size() const { return count_; }
    void clear() { *this = node_queue(); }

    /// Smallest bound among open nodes (+inf when empty).
    double min_bound() {
        clean(by_bound_);
        return by_bound_.empty() ? std::numeric_limits<double>::infinity() : std::get<0>(by_bound_.top());
    }
    Node pop_best_bound() { return take(by_bound_); }
    Node pop_best_estimate() { return take(by_estimate_); }
    /// Calls f(node&) for every open node (their keys in the queue stay).
    template <class F>
    void for_each(F&& f) {
        for (auto& s : slots_)
            if (s) f(*s);
    }

private:
    using key = std::tuple<double, int, int>; // value, -depth (deeper first on ties), id
    using heap = std::priority_queue<key, std::vector<key>, std::greater<key>>;

    void clean(heap& h) {
        while (!h.empty() && !slots_[std::get<2>(h.top())]) h.pop();
    }
    Node take(heap& h) {
        clean(h);
        const int id = std::get<2>(h.top());
        h.pop();
        Node n = std::move(*slots_[id]);
        slots_[id].reset();
        free_.push_back(id);
        --count_;
        return n;
    }

    std::vector<std::optional<Node>> slots_;
    std::vector<int> free_;
    heap by_bound_, by_estimate_;
    std::size_t count_ = 0;
};

} // namespace scanplan::mip::detail
