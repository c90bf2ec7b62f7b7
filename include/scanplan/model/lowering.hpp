// The lowering of a model to plain data (lp::lp_problem), the one place where handles
// become column and row indices; model::lower's definitions, included by model.hpp.
#pragma once

#include "model.hpp"

namespace scanplan {

inline lp::lp_problem model::lower() const {
    if (objectives_.empty()) return lower(objective{});
    return lower(objectives_[priority_order(objectives_).front()]);
}

inline lp::lp_problem model::lower(const objective& obj) const {
    check_expr(obj.expr, "model::lower");
    lp::lp_problem p;
    const std::size_t n = col_lower_.size();
    const std::size_t m = rows_.size();
    p.name = name_;
    p.sense = obj.sense;
    p.objective_name = obj.name;
    p.objective_offset = obj.expr.constant();

    p.cost.assign(n, 0.0);
    for (const linear_term& t : obj.expr.terms()) p.cost[static_cast<std::size_t>(t.v.index())] = t.coef;
    p.col_lower = col_lower_;
    p.col_upper = col_upper_;
    p.col_kind.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        p.col_kind[j] = col_type_[j] == var_type::continuous ? lp::var_kind::continuous : lp::var_kind::integer;
        if (col_type_[j] == var_type::binary) {
            p.col_lower[j] = std::max(p.col_lower[j], 0.0);
            p.col_upper[j] = std::min(p.col_upper[j], 1.0);
        }
    }
    p.col_names = col_name_;

    p.row_lower.resize(m);
    p.row_upper.resize(m);
    p.row_names.resize(m);
    std::vector<int> count(n + 1, 0);
    for (std::size_t i = 0; i < m; ++i) {
        const row& r = rows_[i];
        const double c = r.expr.constant();
        p.row_lower[i] = r.lb - c;
        p.row_upper[i] = r.ub - c;
        p.row_names[i] = r.name;
        for (const linear_term& t : r.expr.terms()) ++count[static_cast<std::size_t>(t.v.index()) + 1];
    }

    lp::csc_matrix& a = p.matrix;
    a.num_rows = static_cast<int>(m);
    a.num_cols = static_cast<int>(n);
    a.start.assign(n + 1, 0);
    for (std::size_t j = 0; j < n; ++j) a.start[j + 1] = a.start[j] + count[j + 1];
    const auto nnz = static_cast<std::size_t>(a.start[n]);
    a.index.resize(nnz);
    a.value.resize(nnz);
    std::vector<int> next(a.start.begin(), a.start.end() - 1);
    for (std::size_t i = 0; i < m; ++i) // rows in increasing order: sorted within each column
        for (const linear_term& t : rows_[i].expr.terms()) {
            const auto k = static_cast<std::size_t>(next[static_cast<std::size_t>(t.v.index())]++);
            a.index[k] = static_cast<int>(i);
            a.value[k] = t.coef;
        }
    return p;
}

} // namespace scanplan
