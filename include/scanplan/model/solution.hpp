// solution: what solving a model returns: termination status, objective value,
// primal values (and row duals for LPs), looked up through the model's handles.
#pragma once

#include "../core/error.hpp"
#include "../core/status.hpp"
#include "constraint.hpp"
#include "linear_expr.hpp"
#include "var.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan {

/// The result of solving one model. Built by the solver layer from plain
/// vectors indexed like the lowered lp_problem (primal by column, duals by
/// row); read through the model's handles, which are checked against the
/// model id. `primal` is empty when no point is known (e.g. infeasible),
/// `row_duals` when there are no duals (e.g. a MIP).
class solution {
public:
    /// Not solved: no model, no values.
    solution() = default;
    solution(std::uint32_t model_id, termination status, double objective, std::vector<double> primal,
             std::vector<double> row_duals = {})
        : model_id_(model_id), status_(status), objective_(objective), primal_(std::move(primal)),
          duals_(std::move(row_duals)) {}

    std::uint32_t model_id() const noexcept { return model_id_; }
    termination status() const noexcept { return status_; }
    /// Objective value of the primal point (offset included); NaN when unknown.
    double objective_value() const noexcept { return objective_; }
    /// The proven bound on the objective of the level solved last (a lower bound
    /// when minimizing, upper when maximizing; the objective itself for an LP
    /// solved to optimality); NaN when none is known.
    double bound() const noexcept { return bound_; }
    /// Branch-and-cut nodes over every level (0 for an LP).
    std::int64_t nodes() const noexcept { return nodes_; }
    /// (objective - bound) / max(1, |objective|) of the level solved last, in
    /// its sense and never negative; infinite without a solution, 0 for an LP
    /// solved to optimality.
    double gap() const noexcept { return gap_; }
    /// The LP bound at the root after its cut loop (branch-and-cut; the
    /// objective for an optimal LP); NaN when none is known.
    double root_bound() const noexcept { return root_bound_; }
    void set_root_bound(double b) noexcept { root_bound_ = b; }
    /// Set by the solver layer.
    void set_search(double bound, std::int64_t nodes, double gap) noexcept {
        bound_ = bound;
        nodes_ = nodes;
        gap_ = gap;
    }

    /// True when primal values are present (the model may still have no variables).
    bool has_values() const noexcept { return !primal_.empty(); }
    bool has_duals() const noexcept { return !duals_.empty(); }
    std::span<const double> values() const noexcept { return primal_; }
    std::span<const double> duals() const noexcept { return duals_; }

    /// Value of v; throws "model.foreign_var" for a variable of another model and
    /// "model.no_value" when the solution holds no value for it.
    double value(var v) const {
        check_model(v.model_id(), "solution::value");
        if (v.index() < 0 || static_cast<std::size_t>(v.index()) >= primal_.size()) throw no_value();
        return primal_[static_cast<std::size_t>(v.index())];
    }
    /// Value of e at the primal point (constant included).
    double value(const linear_expr& e) const {
        if (e.empty()) return e.constant();
        check_model(e.model_id(), "solution::value");
        if (primal_.empty()) throw no_value();
        return e.evaluate(primal_);
    }
    /// Dual value of c's row; throws "model.no_duals" when the solution has none.
    double dual(constraint c) const {
        if (c.model_id() != model_id_)
            throw invalid_argument("model.foreign_constraint", "solution::dual: constraint of model #" +
                                                                   std::to_string(c.model_id()) +
                                                                   ", solution of model #" + std::to_string(model_id_));
        if (c.index() < 0 || static_cast<std::size_t>(c.index()) >= duals_.size())
            throw invalid_argument("model.no_duals", "solution::dual: no dual value for constraint " +
                                                         std::to_string(c.index()) + " (status " +
                                                         std::string(to_string(status_)) + ")");
        return duals_[static_cast<std::size_t>(c.index())];
    }

private:
    void check_model(std::uint32_t id, std::string_view where) const {
        if (id != model_id_)
            throw invalid_argument("model.foreign_var", std::string(where) + ": variable of model #" +
                                                            std::to_string(id) + ", solution of model #" +
                                                            std::to_string(model_id_));
    }
    invalid_argument no_value() const {
        return invalid_argument("model.no_value", "solution::value: no primal value (status " +
                                                      std::string(to_string(status_)) + ")");
    }

    std::uint32_t model_id_ = 0;
    termination status_ = termination::not_solved;
    double objective_ = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> primal_;
    std::vector<double> duals_;
    double bound_ = std::numeric_limits<double>::quiet_NaN();
    std::int64_t nodes_ = 0;
    double gap_ = std::numeric_limits<double>::infinity();
    double root_bound_ = std::numeric_limits<double>::quiet_NaN();
};

} // namespace scanplan
