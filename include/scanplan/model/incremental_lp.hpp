// incremental_lp: a model's LP relaxation held live in the simplex, edited in step
// with the model (new constraints, new variables in old rows, bounds), re-solved warm.
#pragma once

#include "../core/error.hpp"
#include "../core/status.hpp"
#include "../lp/simplex.hpp"
#include "../lp/simplex_options.hpp"
#include "constraint.hpp"
#include "cuts.hpp"
#include "linear_expr.hpp"
#include "model.hpp"
#include "objective.hpp"
#include "var.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace scanplan {

/// One entry of a new variable's column: its coefficient in an existing constraint.
struct column_entry {
    constraint row;
    double coef = 0.0;
};

/// The LP relaxation of a model, kept live in an lp::simplex_solver for cut
/// loops and column generation:
///
///     scanplan::incremental_lp lp(m);            // lowers m once (integrality ignored)
///     lp.solve();
///     constraint cut = lp.add_constraint(x + y >= 1);          // a new row
///     var z = lp.add_var(0, 1, var_type::binary, 3.0, {{cut, 1.0}, {deg, 2.0}});
///     lp.solve();                                // warm, from the previous basis
///     double zval = lp.value(z), y_cut = lp.dual(cut);
///
/// Every edit goes to the model and to the live LP together, so the model
/// stays the single source of truth: afterwards `scanplan::solve(m, ...)` solves
/// the edited model (as a MIP if it has integer variables). Edits cost what
/// the simplex's own incremental calls cost (no re-lowering, no copy of the
/// model): a constraint O(its terms), a variable O(its column) in the model
/// plus the simplex's column insertion. The next solve() starts from the
/// current basis: a new row's logical is basic (the basis stays dual feasible,
/// the dual simplex repairs it), a new column is nonbasic at a bound (primal
/// feasible, the primal simplex prices it in).
///
/// The LP's objective is the one `model::lower()` uses (the single objective,
/// or the highest priority one); a new variable's cost goes into it (a model
/// without objectives gets a minimize objective with the first nonzero cost).
///
/// While the incremental_lp lives, edit the model only through it: the model
/// must outlive it and stay in place. An edit made to the model directly that
/// adds a variable or constraint, and a move of the model, are detected
/// (invalid_argument model.lp_out_of_sync); other direct edits (bounds, terms,
/// objectives) are not, and leave the live LP stale. Handles of another model
/// are rejected (model.foreign_var / model.foreign_constraint), as by the model.
///
/// Results (objective, values, duals, reduced costs) are those of the last
/// solve() and are dropped by the next edit, as for solve(model): values
/// after an optimal solve or a limit, duals and reduced costs after an
/// optimal one only; reading them otherwise throws model.no_value / model.no_duals.
class incremental_lp {
public:
    explicit incremental_lp(model& m, lp::simplex_options options = {})
        : m_(&m), id_(m.id()), lp_(m.lower(), std::move(options)) {
        if (m.num_objectives() > 0) objective_ = priority_order(m.objectives()).front();
    }

    incremental_lp(const incremental_lp&) = delete;
    incremental_lp& operator=(const incremental_lp&) = delete;

    /// The model (edit it through this object while it lives).
    const model& get_model() const noexcept { return *m_; }
    /// The simplex options of the next solve() (limits, tolerances, pricing).
    lp::simplex_options& options() { return lp_.options(); }
    /// The live simplex, read-only (iterations, statistics, basis).
    const lp::simplex_solver& solver() const noexcept { return lp_; }

    // --- edits ------------------------------------------------------------------

    /// Adds lb <= expr <= ub to the model and as a row of the live LP; returns
    /// the model's handle. Errors as model::add_constraint.
    constraint add_constraint(bounded_expr c, std::string name = {}) {
        check_sync("incremental_lp::add_constraint");
        const mip::cut row = to_cut(c); // the row over columns, the constant moved into the bounds
        const constraint h = m_->add_constraint(std::move(c), std::move(name)); // checks handles, bounds, coefficients
        lp_.add_row(row.lower, row.upper, row.index, row.value);
        edited();
        return h;
    }

    /// Adds a variable with bounds [lb, ub], objective coefficient `cost` and
    /// the coefficients `column` in existing constraints (a constraint named
    /// twice gets the sum), to the model and as a column of the live LP;
    /// returns the model's handle. Binary variables get bounds intersected
    /// with [0, 1] in the LP, as model::lower() does. Throws model.bounds,
    /// model.nonfinite, model.foreign_constraint, model.invalid_constraint
    /// before changing anything.
    var add_var(double lb, double ub, var_type type, double cost, std::span<const column_entry> column,
                std::string name = {}) {
        constexpr std::string_view where = "incremental_lp::add_var";
        check_sync(where);
        model::check_bounds(lb, ub, where);
        model::check_coef(cost, where);
        std::vector<std::pair<int, double>> entries;
        entries.reserve(column.size());
        for (const column_entry& e : column) {
            entries.emplace_back(static_cast<int>(m_->row_of(e.row, where)), e.coef);
            model::check_coef(e.coef, where);
        }
        if (!std::is_sorted(entries.begin(), entries.end(),
                            [](const auto& a, const auto& b) { return a.first < b.first; }))
            std::stable_sort(entries.begin(), entries.end(),
                             [](const auto& a, const auto& b) { return a.first < b.first; });
        std::vector<int> rows;
        std::vector<double> vals;
        rows.reserve(entries.size());
        vals.reserve(entries.size());
        for (std::size_t k = 0; k < entries.size();) { // merge repeats
            const int i = entries[k].first;
            double s = 0.0;
            for (; k < entries.size() && entries[k].first == i; ++k) s += entries[k].second;
            if (s != 0.0) {
                rows.push_back(i);
                vals.push_back(s);
            }
        }
        const var v = m_->add_var(lb, ub, type, std::move(name));
        for (std::size_t k = 0; k < rows.size(); ++k) m_->add_term(constraint(id_, rows[k]), v, vals[k]); // O(1): v is newest
        if (cost != 0.0) {
            if (objective_ == no_objective) {
                m_->set_objective(linear_expr{}, objective_sense::minimize);
                objective_ = 0;
            }
            m_->add_objective_term(objective_, v, cost);
        }
        const auto [l, u] = lp_bounds(type, lb, ub);
        lp_.add_column(cost, l, u, rows, vals);
        edited();
        return v;
    }
    var add_var(double lb, double ub, var_type type, double cost, std::initializer_list<column_entry> column,
                std::string name = {}) {
        return add_var(lb, ub, type, cost, std::span<const column_entry>(column.begin(), column.size()),
                       std::move(name));
    }

    /// Changes v's bounds in the model and the live LP (the basis is kept).
    void set_bounds(var v, double lb, double ub) {
        check_sync("incremental_lp::set_bounds");
        m_->set_bounds(v, lb, ub); // checks the handle and the bounds
        const auto [l, u] = lp_bounds(m_->type(v), lb, ub);
        lp_.set_col_bounds(v.index(), l, u);
        edited();
    }
    /// Changes c's bounds (on its expression, constant included) in the model and the live LP.
    void set_bounds(constraint c, double lb, double ub) {
        check_sync("incremental_lp::set_bounds");
        m_->set_bounds(c, lb, ub);
        const double shift = m_->expression(c).constant();
        lp_.set_row_bounds(c.index(), lb - shift, ub - shift);
        edited();
    }

    // --- solve and results --------------------------------------------------------

    /// Solves the live LP from the current basis (the slack basis the first time).
    termination solve() {
        check_sync("incremental_lp::solve");
        status_ = lp_.solve();
        has_values_ = status_ == termination::optimal || is_limit(status_);
        if (has_values_) {
            objective_value_ = lp_.objective();
            x_ = lp_.primal();
        }
        if (status_ == termination::optimal) {
            y_ = lp_.row_duals();
            d_ = lp_.reduced_costs();
        }
        return status_;
    }

    /// The last solve's status; not_solved before the first and after an edit.
    termination status() const noexcept { return status_; }
    /// Objective value (offset included) of the last solve's point.
    double objective_value() const {
        if (!has_values_) throw no_value("incremental_lp::objective_value");
        return objective_value_;
    }
    /// Primal values by column (`var::index()`), for separators that read a point.
    std::span<const double> values() const {
        if (!has_values_) throw no_value("incremental_lp::values");
        return x_;
    }
    double value(var v) const {
        const std::size_t j = m_->col(v, "incremental_lp::value");
        if (!has_values_) throw no_value("incremental_lp::value");
        return x_[j];
    }
    /// Row duals by constraint index, signed as solution::dual (for a minimization,
    /// >= 0 on a constraint held at its lower bound).
    std::span<const double> duals() const {
        if (status_ != termination::optimal) throw no_duals("incremental_lp::duals");
        return y_;
    }
    double dual(constraint c) const {
        const std::size_t i = m_->row_of(c, "incremental_lp::dual");
        if (status_ != termination::optimal) throw no_duals("incremental_lp::dual");
        return y_[i];
    }
    /// Reduced cost c_j - a_j' y of v (0 when basic).
    double reduced_cost(var v) const {
        const std::size_t j = m_->col(v, "incremental_lp::reduced_cost");
        if (status_ != termination::optimal) throw no_duals("incremental_lp::reduced_cost");
        return d_[j];
    }

private:
    static constexpr std::size_t no_objective = static_cast<std::size_t>(-1);

    static std::pair<double, double> lp_bounds(var_type t, double lb, double ub) {
        if (t == var_type::binary) return {std::max(lb, 0.0), std::min(ub, 1.0)};
        return {lb, ub};
    }

    void check_sync(std::string_view where) const {
        if (m_->id() != id_ || m_->num_vars() != lp_.num_cols() || m_->num_constraints() != lp_.num_rows())
            throw invalid_argument("model.lp_out_of_sync",
                                   std::string(where) + ": the model was moved, or edited other than through "
                                                        "this incremental_lp (" +
                                       std::to_string(m_->num_vars()) + " variables and " +
                                       std::to_string(m_->num_constraints()) + " constraints, the LP " +
                                       std::to_string(lp_.num_cols()) + " and " + std::to_string(lp_.num_rows()) + ")");
    }

    void edited() noexcept {
        status_ = termination::not_solved;
        has_values_ = false;
    }

    invalid_argument no_value(std::string_view where) const {
        return invalid_argument("model.no_value", std::string(where) + ": no point (status " +
                                                      std::string(to_string(status_)) + ")");
    }
    invalid_argument no_duals(std::string_view where) const {
        return invalid_argument("model.no_duals", std::string(where) + ": no duals (status " +
                                                      std::string(to_string(status_)) + ")");
    }

    model* m_;
    std::uint32_t id_;
    lp::simplex_solver lp_;
    std::size_t objective_ = no_objective; ///< position of the LP's objective in the model
    termination status_ = termination::not_solved;
    bool has_values_ = false;
    double objective_value_ = 0.0;
    std::vector<double> x_, y_, d_;
};

} // namespace scanplan
