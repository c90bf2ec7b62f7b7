// Separators written against model handles: a bounded expression as a cut or lazy row
// for the branch-and-cut's sink and back, and a variable's value at a separation point.
#pragma once

#include "../mip/cut.hpp"
#include "../mip/separator.hpp"
#include "constraint.hpp"
#include "linear_expr.hpp"
#include "model.hpp"
#include "var.hpp"

#include <span>

namespace scanplan {

/// The row lb <= expr <= ub of `c` over the model's columns (its constant
/// moved into the bounds), e.g. `to_cut(sum(seers) >= 1)`.
inline mip::cut to_cut(const bounded_expr& c) {
    mip::cut k;
    k.index.reserve(c.expr.terms().size());
    k.value.reserve(c.expr.terms().size());
    for (const linear_term& t : c.expr.terms()) {
        k.index.push_back(t.v.index());
        k.value.push_back(t.coef);
    }
    k.lower = c.lb - c.expr.constant();
    k.upper = c.ub - c.expr.constant();
    return k;
}

/// The cut `c` (over m's columns) as a constraint of m, the inverse of
/// to_cut: to add a separator's cut to the model itself (a cut loop on an
/// incremental_lp). Throws model.invalid_var for a column m does not have.
inline bounded_expr to_constraint(const model& m, const mip::cut& c) {
    linear_expr e;
    for (std::size_t k = 0; k < c.index.size(); ++k) e.add_term(m.var_at(c.index[k]), c.value[k]);
    return {std::move(e), c.lower, c.upper};
}

/// Adds `c` to the separator's sink: `add_cut(sink, sum(x, seers) >= 1)`.
inline void add_cut(mip::cut_sink& sink, const bounded_expr& c) { sink.add(to_cut(c)); }

/// The value of v at a point of the model's columns (a separation point's x,
/// or a candidate incumbent passed to check()).
inline double value_at(std::span<const double> x, var v) { return x[static_cast<std::size_t>(v.index())]; }

} // namespace scanplan
