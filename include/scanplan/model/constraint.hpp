// Constraints: bounded_expr (lb <= expression <= ub) built with <=, >=, ==,
// and the constraint handle that model::add_constraint returns.
#pragma once

#include "linear_expr.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>

namespace scanplan {

/// lb <= expr <= ub, bounds on the whole expression including its constant
/// (+-inf for a missing side). Made by the comparison operators:
///   e <= b, e >= b, e == b, b <= e, b >= e, b == e   (b a number)
///   e1 <= e2, e1 >= e2, e1 == e2   ->  e1 - e2 against 0
///   lb <= e <= ub                  ->  parsed as (lb <= e) <= ub
/// where e is a linear_expr or a var. A bounded_expr compared with a number
/// intersects: `be <= d` lowers ub to min(ub, d), `be >= d` raises lb to
/// max(lb, d); so `lb <= e <= ub` and `ub >= e >= lb` read as written.
/// `x == y` between two vars compares the handles (bool); write `x - y == 0`.
struct bounded_expr {
    linear_expr expr;
    double lb = -inf;
    double ub = inf;
};

/// Handle of one constraint (row) of a `scanplan::model`: model id + row index.
class constraint {
public:
    constexpr constraint() noexcept = default;
    constexpr explicit constraint(std::uint32_t model_id, std::int32_t index) noexcept
        : model_id_(model_id), index_(index) {}

    constexpr std::uint32_t model_id() const noexcept { return model_id_; }
    /// Row index within the owning model, from 0 in creation order; -1 if none.
    constexpr std::int32_t index() const noexcept { return index_; }
    constexpr bool valid() const noexcept { return model_id_ != 0 && index_ >= 0; }

    friend constexpr bool operator==(constraint a, constraint b) noexcept = default;

private:
    std::uint32_t model_id_ = 0;
    std::int32_t index_ = -1;
};

namespace detail {
// Intersections that keep a NaN bound visible (std::min/max would drop it),
// so that model::add_constraint can reject it.
inline double tighten_upper(double ub, double d) noexcept { return std::isnan(d) ? d : std::min(ub, d); }
inline double tighten_lower(double lb, double d) noexcept { return std::isnan(d) ? d : std::max(lb, d); }
} // namespace detail

// --- expression against a number --------------------------------------------

inline bounded_expr operator<=(linear_expr e, double b) { return {std::move(e), -inf, b}; }
inline bounded_expr operator>=(linear_expr e, double b) { return {std::move(e), b, inf}; }
inline bounded_expr operator==(linear_expr e, double b) { return {std::move(e), b, b}; }
inline bounded_expr operator<=(double b, linear_expr e) { return {std::move(e), b, inf}; }
inline bounded_expr operator>=(double b, linear_expr e) { return {std::move(e), -inf, b}; }
inline bounded_expr operator==(double b, linear_expr e) { return {std::move(e), b, b}; }

inline bounded_expr operator<=(var v, double b) { return {linear_expr(v), -inf, b}; }
inline bounded_expr operator>=(var v, double b) { return {linear_expr(v), b, inf}; }
inline bounded_expr operator==(var v, double b) { return {linear_expr(v), b, b}; }
inline bounded_expr operator<=(double b, var v) { return {linear_expr(v), b, inf}; }
inline bounded_expr operator>=(double b, var v) { return {linear_expr(v), -inf, b}; }
inline bounded_expr operator==(double b, var v) { return {linear_expr(v), b, b}; }

// --- expression against expression: everything moves to the left side --------

inline bounded_expr operator<=(linear_expr a, const linear_expr& b) {
    a -= b;
    return {std::move(a), -inf, 0.0};
}
inline bounded_expr operator>=(linear_expr a, const linear_expr& b) {
    a -= b;
    return {std::move(a), 0.0, inf};
}
inline bounded_expr operator==(linear_expr a, const linear_expr& b) {
    a -= b;
    return {std::move(a), 0.0, 0.0};
}
inline bounded_expr operator<=(linear_expr a, var b) { return std::move(a) <= linear_expr(b); }
inline bounded_expr operator>=(linear_expr a, var b) { return std::move(a) >= linear_expr(b); }
inline bounded_expr operator==(linear_expr a, var b) { return std::move(a) == linear_expr(b); }
inline bounded_expr operator<=(var a, const linear_expr& b) { return linear_expr(a) <= b; }
inline bounded_expr operator>=(var a, const linear_expr& b) { return linear_expr(a) >= b; }
inline bounded_expr operator==(var a, const linear_expr& b) { return linear_expr(a) == b; }
inline bounded_expr operator<=(var a, var b) { return linear_expr(a) <= linear_expr(b); }
inline bounded_expr operator>=(var a, var b) { return linear_expr(a) >= linear_expr(b); }

// --- chaining: a bounded_expr against a number intersects the bounds ------------

inline bounded_expr operator<=(bounded_expr c, double ub) {
    c.ub = detail::tighten_upper(c.ub, ub);
    return c;
}
inline bounded_expr operator>=(bounded_expr c, double lb) {
    c.lb = detail::tighten_lower(c.lb, lb);
    return c;
}
inline bounded_expr operator<=(double lb, bounded_expr c) {
    c.lb = detail::tighten_lower(c.lb, lb);
    return c;
}
inline bounded_expr operator>=(double ub, bounded_expr c) {
    c.ub = detail::tighten_upper(c.ub, ub);
    return c;
}

} // namespace scanplan

template <>
struct std::hash<scanplan::constraint> {
    std::size_t operator()(scanplan::constraint c) const noexcept {
        return std::hash<std::uint64_t>{}((std::uint64_t{c.model_id()} << 32) |
                                          static_cast<std::uint32_t>(c.index()));
    }
};

template <>
struct std::less<scanplan::constraint> {
    constexpr bool operator()(scanplan::constraint a, scanplan::constraint b) const noexcept {
        return a.model_id() != b.model_id() ? a.model_id() < b.model_id() : a.index() < b.index();
    }
};
