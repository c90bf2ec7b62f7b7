// model: the modelling front end that owns variables, constraints and objectives,
// hands out var/constraint handles, and lowers itself to a plain lp::lp_problem.
#pragma once

#include "../core/error.hpp"
#include "../lp/lp_problem.hpp"
#include "constraint.hpp"
#include "linear_expr.hpp"
#include "objective.hpp"
#include "var.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace scanplan {

namespace detail {

/// A process-wide fresh model id, never 0 (0 marks "no model").
inline std::uint32_t next_model_id() noexcept {
    static std::atomic<std::uint32_t> counter{0};
    std::uint32_t id = 0;
    while (id == 0) id = counter.fetch_add(1, std::memory_order_relaxed) + 1;
    return id;
}

} // namespace detail

/// A linear or mixed-integer model:
///
///     scanplan::model m;
///     auto x = m.add_binary("x");
///     auto y = m.add_continuous(0, 10, "y");
///     m.add_constraint(1 <= x + 2 * y <= 8, "c");
///     m.set_objective(3 * x - y, scanplan::objective_sense::maximize);
///     scanplan::lp::lp_problem p = m.lower();
///
/// Each model has a process-unique id that its var and constraint handles
/// carry; handles of another model are rejected with invalid_argument
/// "model.foreign_var" / "model.foreign_constraint". Not copyable (copying
/// would silently duplicate the id); `clone()` makes an independent copy with
/// a new id. Moving transfers the id; the moved-from model becomes empty with
/// a fresh id, so old handles never match it.
///
/// Variable and constraint bounds are stored as given; crossed bounds
/// (lb > ub) are accepted and make the model infeasible. NaN bounds, a lower
/// bound of +inf or an upper bound of -inf are misuse ("model.bounds").
class model {
public:
    model() : id_(detail::next_model_id()) {}
    explicit model(std::string name) : id_(detail::next_model_id()), name_(std::move(name)) {}

    model(const model&) = delete;
    model& operator=(const model&) = delete;
    model(model&& o) noexcept
        : id_(std::exchange(o.id_, detail::next_model_id())), name_(std::move(o.name_)),
          col_lower_(std::move(o.col_lower_)), col_upper_(std::move(o.col_upper_)),
          col_type_(std::move(o.col_type_)), col_name_(std::move(o.col_name_)), rows_(std::move(o.rows_)),
          objectives_(std::move(o.objectives_)), start_(std::move(o.start_)) {
        o.clear_contents();
    }
    model& operator=(model&& o) noexcept {
        if (this != &o) {
            id_ = std::exchange(o.id_, detail::next_model_id());
            name_ = std::move(o.name_);
            col_lower_ = std::move(o.col_lower_);
            col_upper_ = std::move(o.col_upper_);
            col_type_ = std::move(o.col_type_);
            col_name_ = std::move(o.col_name_);
            rows_ = std::move(o.rows_);
            objectives_ = std::move(o.objectives_);
            start_ = std::move(o.start_);
            o.clear_contents();
        }
        return *this;
    }
    ~model() = default;

    /// An independent copy with a new id; handles of this model do not apply to it,
    /// but var_at(i) / constraint_at(i) of the clone name the same columns and rows.
    model clone() const {
        model m(name_);
        m.col_lower_ = col_lower_;
        m.col_upper_ = col_upper_;
        m.col_type_ = col_type_;
        m.col_name_ = col_name_;
        m.rows_ = rows_;
        m.objectives_ = objectives_;
        m.start_ = start_;
        for (row& r : m.rows_) r.expr.rebind(m.id_);
        for (objective& o : m.objectives_) o.expr.rebind(m.id_);
        return m;
    }

    std::uint32_t id() const noexcept { return id_; }
    const std::string& name() const noexcept { return name_; }
    void set_name(std::string name) { name_ = std::move(name); }

    void reserve(std::size_t vars, std::size_t constraints) {
        col_lower_.reserve(vars);
        col_upper_.reserve(vars);
        col_type_.reserve(vars);
        col_name_.reserve(vars);
        rows_.reserve(constraints);
    }

    // --- variables ---------------------------------------------------------------

    var add_var(double lb, double ub, var_type type = var_type::continuous, std::string name = {}) {
        check_bounds(lb, ub, "model::add_var");
        if (col_lower_.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
            throw invalid_argument("model.too_large", "model::add_var: too many variables");
        col_lower_.push_back(lb);
        col_upper_.push_back(ub);
        col_type_.push_back(type);
        col_name_.push_back(std::move(name));
        return var(id_, static_cast<std::int32_t>(col_lower_.size() - 1));
    }
    var add_continuous(double lb = 0.0, double ub = inf, std::string name = {}) {
        return add_var(lb, ub, var_type::continuous, std::move(name));
    }
    var add_integer(double lb, double ub, std::string name = {}) {
        return add_var(lb, ub, var_type::integer, std::move(name));
    }
    var add_binary(std::string name = {}) { return add_var(0.0, 1.0, var_type::binary, std::move(name)); }
    /// n variables with the same bounds and type; with a prefix they are named
    /// "<prefix>_0", "<prefix>_1", ... (otherwise unnamed).
    std::vector<var> add_vars(std::size_t n, double lb, double ub, var_type type = var_type::continuous,
                              std::string_view name_prefix = {}) {
        check_bounds(lb, ub, "model::add_vars");
        std::vector<var> out;
        out.reserve(n);
        reserve(col_lower_.size() + n, rows_.size());
        for (std::size_t k = 0; k < n; ++k)
            out.push_back(add_var(lb, ub, type,
                                  name_prefix.empty() ? std::string()
                                                      : std::string(name_prefix) + "_" + std::to_string(k)));
        return out;
    }

    int num_vars() const noexcept { return static_cast<int>(col_lower_.size()); }
    /// The variable of column i (0 <= i < num_vars()).
    var var_at(int i) const {
        if (i < 0 || i >= num_vars())
            throw invalid_argument("model.invalid_var", "model::var_at: no variable " + std::to_string(i));
        return var(id_, i);
    }
    /// All variables in creation order.
    std::vector<var> vars() const {
        std::vector<var> out;
        out.reserve(col_lower_.size());
        for (int i = 0; i < num_vars(); ++i) out.push_back(var(id_, i));
        return out;
    }

    const std::string& name(var v) const { return col_name_[col(v, "model::name")]; }
    double lower(var v) const { return col_lower_[col(v, "model::lower")]; }
    double upper(var v) const { return col_upper_[col(v, "model::upper")]; }
    var_type type(var v) const { return col_type_[col(v, "model::type")]; }

    void set_lower(var v, double lb) { set_bounds(v, lb, upper(v)); }
    void set_upper(var v, double ub) { set_bounds(v, lower(v), ub); }
    void set_bounds(var v, double lb, double ub) {
        const std::size_t j = col(v, "model::set_bounds");
        check_bounds(lb, ub, "model::set_bounds");
        col_lower_[j] = lb;
        col_upper_[j] = ub;
    }
    void set_type(var v, var_type t) { col_type_[col(v, "model::set_type")] = t; }
    void set_name(var v, std::string name) { col_name_[col(v, "model::set_name")] = std::move(name); }

    // --- constraints ---------------------------------------------------------------

    /// Adds lb <= expr <= ub (bounds on the expression including its constant).
    /// A constraint without terms is kept, so that a violated one such as
    /// `0 >= 1` makes the model infeasible rather than vanish.
    constraint add_constraint(bounded_expr c, std::string name = {}) {
        check_expr(c.expr, "model::add_constraint");
        check_bounds(c.lb, c.ub, "model::add_constraint");
        if (rows_.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
            throw invalid_argument("model.too_large", "model::add_constraint: too many constraints");
        rows_.push_back({std::move(c.expr), c.lb, c.ub, std::move(name)});
        return constraint(id_, static_cast<std::int32_t>(rows_.size() - 1));
    }
    constraint add_constraint(linear_expr e, double lb, double ub, std::string name = {}) {
        return add_constraint(bounded_expr{std::move(e), lb, ub}, std::move(name));
    }

    int num_constraints() const noexcept { return static_cast<int>(rows_.size()); }
    constraint constraint_at(int i) const {
        if (i < 0 || i >= num_constraints())
            throw invalid_argument("model.invalid_constraint",
                                   "model::constraint_at: no constraint " + std::to_string(i));
        return constraint(id_, i);
    }

    const std::string& name(constraint c) const { return rows_[row_of(c, "model::name")].name; }
    double lower(constraint c) const { return rows_[row_of(c, "model::lower")].lb; }
    double upper(constraint c) const { return rows_[row_of(c, "model::upper")].ub; }
    /// The constraint's expression as given (constant included).
    const linear_expr& expression(constraint c) const { return rows_[row_of(c, "model::expression")].expr; }

    void set_lower(constraint c, double lb) { set_bounds(c, lb, upper(c)); }
    void set_upper(constraint c, double ub) { set_bounds(c, lower(c), ub); }
    void set_bounds(constraint c, double lb, double ub) {
        row& r = rows_[row_of(c, "model::set_bounds")];
        check_bounds(lb, ub, "model::set_bounds");
        r.lb = lb;
        r.ub = ub;
    }
    void set_name(constraint c, std::string name) { rows_[row_of(c, "model::set_name")].name = std::move(name); }

    /// Adds coef * v to c's expression: a variable's entry in an existing
    /// constraint, as column generation adds a new variable to old rows.
    /// O(1) amortized when v is the model's newest variable (or has the
    /// largest index in the expression), otherwise O(size of the expression).
    /// Throws model.foreign_var / model.foreign_constraint for a handle of
    /// another model, model.nonfinite for a non-finite coef.
    void add_term(constraint c, var v, double coef) {
        row& r = rows_[row_of(c, "model::add_term")];
        col(v, "model::add_term");
        check_coef(coef, "model::add_term");
        r.expr.add_term(v, coef);
    }

    // --- objectives ------------------------------------------------------------------

    /// Makes e the only objective (priority 0, no tolerances).
    void set_objective(linear_expr e, objective_sense sense = objective_sense::minimize, std::string name = {}) {
        check_expr(e, "model::set_objective");
        objectives_.clear();
        objectives_.push_back({std::move(e), sense, 0, 0.0, 0.0, std::move(name)});
    }
    /// Adds one objective of a lexicographic hierarchy (see `objective`); returns its position.
    std::size_t add_objective(linear_expr e, objective_sense sense, int priority = 0, double abs_tol = 0.0,
                              double rel_tol = 0.0, std::string name = {}) {
        return add_objective({std::move(e), sense, priority, abs_tol, rel_tol, std::move(name)});
    }
    std::size_t add_objective(objective o) {
        check_expr(o.expr, "model::add_objective");
        if (!(o.abs_tol >= 0.0) || !(o.rel_tol >= 0.0))
            throw invalid_argument("model.objective_tol",
                                   "model::add_objective: tolerances must be >= 0 (objective '" + o.name + "')");
        objectives_.push_back(std::move(o));
        return objectives_.size() - 1;
    }
    void clear_objectives() noexcept { objectives_.clear(); }
    /// Adds coef * v to the objective at `position` (the order of objectives()),
    /// e.g. a new variable's cost. O(1) amortized for the newest variable, as
    /// add_term. Throws model.invalid_objective for a position out of range,
    /// model.foreign_var, model.nonfinite as add_term.
    void add_objective_term(std::size_t position, var v, double coef) {
        if (position >= objectives_.size())
            throw invalid_argument("model.invalid_objective", "model::add_objective_term: no objective " +
                                                                  std::to_string(position) + " (the model has " +
                                                                  std::to_string(objectives_.size()) + ")");
        col(v, "model::add_objective_term");
        check_coef(coef, "model::add_objective_term");
        objectives_[position].expr.add_term(v, coef);
    }

    std::size_t num_objectives() const noexcept { return objectives_.size(); }
    /// The objectives in order of addition.
    std::span<const objective> objectives() const noexcept { return objectives_; }
    /// Copies of the objectives by decreasing priority, ties in order of addition.
    std::vector<objective> objectives_by_priority() const {
        std::vector<objective> out;
        out.reserve(objectives_.size());
        for (std::size_t k : priority_order(objectives_)) out.push_back(objectives_[k]);
        return out;
    }

    // ---- MIP start -------------------------------------------------------------

    /// Proposes `value` for v in the MIP start (the first incumbent the
    /// branch-and-cut checks against every constraint and separator, and
    /// keeps when feasible). Variables given no value start at the point of
    /// their bounds nearest 0. Throws model.nonfinite for a non-finite value.
    void set_start(var v, double value) {
        const std::size_t j = col(v, "model::set_start");
        if (!std::isfinite(value)) throw invalid_argument("model.nonfinite", "model::set_start: value is not finite");
        if (start_.size() < col_lower_.size()) start_.resize(col_lower_.size(), std::nan(""));
        start_[j] = value;
    }
    /// The whole MIP start by column (values[j] for var_at(j); size num_vars()).
    /// Throws model.start_size for another size, model.nonfinite for a non-finite value.
    void set_start(std::span<const double> values) {
        if (values.size() != col_lower_.size())
            throw invalid_argument("model.start_size", "model::set_start: " + std::to_string(values.size()) +
                                                           " values for " + std::to_string(col_lower_.size()) + " variables");
        for (double v : values)
            if (!std::isfinite(v)) throw invalid_argument("model.nonfinite", "model::set_start: value is not finite");
        start_.assign(values.begin(), values.end());
    }
    void clear_start() noexcept { start_.clear(); }
    bool has_start() const noexcept { return !start_.empty(); }
    /// The start by column (size num_vars()), or empty without one.
    std::vector<double> start_values() const {
        if (start_.empty()) return {};
        std::vector<double> s(col_lower_.size());
        for (std::size_t j = 0; j < s.size(); ++j)
            s[j] = j < start_.size() && !std::isnan(start_[j]) ? start_[j] : std::min(std::max(0.0, col_lower_[j]), col_upper_[j]); // crossed bounds: the upper
        return s;
    }

    // --- lowering (model/lowering.hpp) --------------------------------------------------

    /// The model as plain data, with its single objective or, if there are
    /// several, the one of highest priority (the first added among equals);
    /// with none, the zero objective (minimize). Defined in model/lowering.hpp.
    lp::lp_problem lower() const;

    /// The model as plain data with obj as its objective. Column j is var_at(j),
    /// row i is constraint_at(i) (every constraint gives a row, empty ones too).
    /// Constants move to the right: a row lb <= e + c <= ub becomes
    /// lb - c <= e <= ub - c, and obj's constant becomes objective_offset.
    /// Binary variables become integer columns with bounds intersected with [0, 1].
    /// O(nonzeros + num_vars + num_constraints). Defined in model/lowering.hpp.
    lp::lp_problem lower(const objective& obj) const;

private:
    friend class incremental_lp; // checks handles with the model's own checks

    struct row {
        linear_expr expr;
        double lb;
        double ub;
        std::string name;
    };

    void clear_contents() noexcept {
        name_.clear();
        col_lower_.clear();
        col_upper_.clear();
        col_type_.clear();
        col_name_.clear();
        rows_.clear();
        objectives_.clear();
        start_.clear();
    }

    /// Column of v, checking it belongs to this model.
    std::size_t col(var v, std::string_view where) const {
        if (v.model_id() != id_) {
            if (v.model_id() == 0)
                throw invalid_argument("model.invalid_var", std::string(where) + ": variable handle refers to no model");
            throw invalid_argument("model.foreign_var", std::string(where) + ": variable of model #" +
                                                            std::to_string(v.model_id()) + " used with model #" +
                                                            std::to_string(id_));
        }
        if (v.index() < 0 || v.index() >= num_vars())
            throw invalid_argument("model.invalid_var",
                                   std::string(where) + ": no variable " + std::to_string(v.index()));
        return static_cast<std::size_t>(v.index());
    }

    std::size_t row_of(constraint c, std::string_view where) const {
        if (c.model_id() != id_) {
            if (c.model_id() == 0)
                throw invalid_argument("model.invalid_constraint",
                                       std::string(where) + ": constraint handle refers to no model");
            throw invalid_argument("model.foreign_constraint", std::string(where) + ": constraint of model #" +
                                                                   std::to_string(c.model_id()) +
                                                                   " used with model #" + std::to_string(id_));
        }
        if (c.index() < 0 || c.index() >= num_constraints())
            throw invalid_argument("model.invalid_constraint",
                                   std::string(where) + ": no constraint " + std::to_string(c.index()));
        return static_cast<std::size_t>(c.index());
    }

    /// e's terms belong to this model and have finite coefficients. O(size of e).
    void check_expr(const linear_expr& e, std::string_view where) const {
        if (!e.empty()) col(e.terms().back().v, where); // terms sorted: the last has the largest index
        if (!std::isfinite(e.constant()))
            throw invalid_argument("model.nonfinite", std::string(where) + ": constant is not finite");
        for (const linear_term& t : e.terms())
            if (!std::isfinite(t.coef))
                throw invalid_argument("model.nonfinite", std::string(where) + ": coefficient of variable " +
                                                              std::to_string(t.v.index()) + " is not finite");
    }

    static void check_coef(double coef, std::string_view where) {
        if (!std::isfinite(coef))
            throw invalid_argument("model.nonfinite", std::string(where) + ": coefficient is not finite");
    }

    static void check_bounds(double lb, double ub, std::string_view where) {
        if (std::isnan(lb) || std::isnan(ub) || lb == inf || ub == -inf)
            throw invalid_argument("model.bounds", std::string(where) + ": invalid bounds [" + std::to_string(lb) +
                                                       ", " + std::to_string(ub) + "]");
    }

    std::uint32_t id_;
    std::string name_;
    std::vector<double> col_lower_;
    std::vector<double> col_upper_;
    std::vector<var_type> col_type_;
    std::vector<std::string> col_name_;
    std::vector<row> rows_;
    std::vector<objective> objectives_;
    std::vector<double> start_; ///< MIP start by column (empty: none); NaN: not given
};

} // namespace scanplan

// model::lower, defined apart from the class (the lowering is its own part).
#include "lowering.hpp"
