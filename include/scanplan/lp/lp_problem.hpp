// lp_problem: a linear (or mixed-integer) program as plain data, the common
// currency between the readers, the modelling layer and the solvers.
#pragma once

#include "../core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <vector>

namespace scanplan::lp {

inline constexpr double inf = std::numeric_limits<double>::infinity();

enum class objective_sense { minimize, maximize };

/// Column kind. A binary variable is an integer column with bounds [0, 1].
enum class var_kind : unsigned char { continuous, integer };

/// One nonzero of a matrix given by coordinates.
struct triplet {
    int row;
    int col;
    double value;
};

/// Column-compressed sparse matrix (rows sorted within each column).
struct csc_matrix {
    int num_rows = 0;
    int num_cols = 0;
    std::vector<int> start{0}; ///< size num_cols + 1
    std::vector<int> index;    ///< row of each nonzero
    std::vector<double> value;

    std::size_t nonzeros() const { return index.size(); }

    /// Builds from coordinates; entries at the same (row, col) are summed,
    /// exact zeros are dropped.
    static csc_matrix from_triplets(int rows, int cols, std::vector<triplet> entries) {
        std::sort(entries.begin(), entries.end(), [](const triplet& a, const triplet& b) {
            return a.col != b.col ? a.col < b.col : a.row < b.row;
        });
        csc_matrix m;
        m.num_rows = rows;
        m.num_cols = cols;
        m.start.assign(static_cast<std::size_t>(cols) + 1, 0);
        for (std::size_t k = 0; k < entries.size();) {
            const triplet& t = entries[k];
            if (t.row < 0 || t.row >= rows || t.col < 0 || t.col >= cols)
                throw invalid_argument("lp.matrix_index", "matrix entry (" + std::to_string(t.row) + ", " +
                                                              std::to_string(t.col) + ") outside " +
                                                              std::to_string(rows) + " x " + std::to_string(cols));
            double v = 0;
            std::size_t k2 = k;
            while (k2 < entries.size() && entries[k2].row == t.row && entries[k2].col == t.col) v += entries[k2++].value;
            if (v != 0.0) {
                m.index.push_back(t.row);
                m.value.push_back(v);
                ++m.start[static_cast<std::size_t>(t.col) + 1];
            }
            k = k2;
        }
        std::partial_sum(m.start.begin(), m.start.end(), m.start.begin());
        return m;
    }

    std::vector<triplet> to_triplets() const {
        std::vector<triplet> out;
        out.reserve(nonzeros());
        for (int j = 0; j < num_cols; ++j)
            for (int k = start[j]; k < start[j + 1]; ++k) out.push_back({index[k], j, value[k]});
        return out;
    }
};

/// min/max  cost'x + objective_offset
/// s.t.     row_lower <= A x <= row_upper,  col_lower <= x <= col_upper,
///          x_j integer where col_kind[j] == integer.
/// Infinite bounds are +-inf. Names may be empty (readers and writers then make them up).
struct lp_problem {
    std::string name;
    objective_sense sense = objective_sense::minimize;
    std::string objective_name;
    double objective_offset = 0.0;

    std::vector<double> cost;
    std::vector<double> col_lower;
    std::vector<double> col_upper;
    std::vector<var_kind> col_kind;
    std::vector<std::string> col_names;

    std::vector<double> row_lower;
    std::vector<double> row_upper;
    std::vector<std::string> row_names;

    csc_matrix matrix; ///< num_rows() x num_cols()

    int num_rows() const { return static_cast<int>(row_lower.size()); }
    int num_cols() const { return static_cast<int>(cost.size()); }

    bool is_mip() const {
        return std::any_of(col_kind.begin(), col_kind.end(), [](var_kind k) { return k == var_kind::integer; });
    }

    /// Appends a column with its nonzeros; returns its index. O(nnz of the column).
    int add_column(double c, double lower, double upper, std::span<const int> rows = {},
                   std::span<const double> values = {}, std::string col_name = {},
                   var_kind kind = var_kind::continuous) {
        if (rows.size() != values.size())
            throw invalid_argument("lp.add_column", "rows and values differ in length");
        std::vector<std::pair<int, double>> entries;
        for (std::size_t k = 0; k < rows.size(); ++k) {
            if (rows[k] < 0 || rows[k] >= num_rows())
                throw invalid_argument("lp.add_column", "row index " + std::to_string(rows[k]) + " out of range");
            if (values[k] != 0.0) entries.emplace_back(rows[k], values[k]);
        }
        std::sort(entries.begin(), entries.end());
        for (std::size_t k = 1; k < entries.size(); ++k)
            if (entries[k].first == entries[k - 1].first)
                throw invalid_argument("lp.add_column", "row " + std::to_string(entries[k].first) + " given twice");
        for (auto& [r, v] : entries) {
            matrix.index.push_back(r);
            matrix.value.push_back(v);
        }
        matrix.start.push_back(static_cast<int>(matrix.index.size()));
        ++matrix.num_cols;
        matrix.num_rows = num_rows();
        cost.push_back(c);
        col_lower.push_back(lower);
        col_upper.push_back(upper);
        col_kind.push_back(kind);
        col_names.resize(cost.size() - 1); // names may have been left empty
        col_names.push_back(std::move(col_name));
        return num_cols() - 1;
    }

    /// Appends a row; returns its index. Rebuilds the column storage: O(nnz).
    /// Build large problems with problem_builder (or column by column).
    int add_row(double lower, double upper, std::span<const int> cols = {}, std::span<const double> values = {},
                std::string row_name = {}) {
        if (cols.size() != values.size()) throw invalid_argument("lp.add_row", "cols and values differ in length");
        std::vector<triplet> t = matrix.to_triplets();
        std::vector<int> seen(cols.begin(), cols.end());
        std::sort(seen.begin(), seen.end());
        if (std::adjacent_find(seen.begin(), seen.end()) != seen.end())
            throw invalid_argument("lp.add_row", "a column is given twice in one row");
        for (std::size_t k = 0; k < cols.size(); ++k) {
            if (cols[k] < 0 || cols[k] >= num_cols())
                throw invalid_argument("lp.add_row", "column index " + std::to_string(cols[k]) + " out of range");
            t.push_back({num_rows(), cols[k], values[k]});
        }
        row_names.resize(row_lower.size()); // names may have been left empty
        row_lower.push_back(lower);
        row_upper.push_back(upper);
        row_names.push_back(std::move(row_name));
        matrix = csc_matrix::from_triplets(num_rows(), num_cols(), std::move(t));
        return num_rows() - 1;
    }

    /// Checks sizes, NaNs and crossed bounds; throws invalid_argument naming the culprit.
    void validate() const {
        const auto n = static_cast<std::size_t>(num_cols());
        const auto m = static_cast<std::size_t>(num_rows());
        if (col_lower.size() != n || col_upper.size() != n || col_kind.size() != n ||
            (!col_names.empty() && col_names.size() != n))
            throw invalid_argument("lp.sizes", "column arrays differ in length");
        if (row_upper.size() != m || (!row_names.empty() && row_names.size() != m))
            throw invalid_argument("lp.sizes", "row arrays differ in length");
        if (matrix.num_rows != num_rows() || matrix.num_cols != num_cols() || matrix.start.size() != n + 1)
            throw invalid_argument("lp.sizes", "matrix shape does not match rows and columns");
        if (std::isnan(objective_offset)) throw invalid_argument("lp.nan", "objective offset is NaN");
        for (std::size_t j = 0; j < n; ++j) {
            if (!std::isfinite(cost[j])) throw invalid_argument("lp.nan", "cost of column " + col_label(j) + " is not finite");
            if (std::isnan(col_lower[j]) || std::isnan(col_upper[j]) || col_lower[j] == inf || col_upper[j] == -inf)
                throw invalid_argument("lp.bounds", "invalid bounds on column " + col_label(j));
        }
        for (std::size_t i = 0; i < m; ++i)
            if (std::isnan(row_lower[i]) || std::isnan(row_upper[i]) || row_lower[i] == inf || row_upper[i] == -inf)
                throw invalid_argument("lp.bounds", "invalid bounds on row " + row_label(i));
        for (double v : matrix.value)
            if (!std::isfinite(v)) throw invalid_argument("lp.nan", "matrix holds a non-finite value");
    }

    std::string col_label(std::size_t j) const {
        if (j < col_names.size() && !col_names[j].empty()) return col_names[j];
        std::string label = "C";
        label += std::to_string(j);
        return label;
    }
    std::string row_label(std::size_t i) const {
        if (i < row_names.size() && !row_names[i].empty()) return row_names[i];
        std::string label = "R";
        label += std::to_string(i);
        return label;
    }
};

/// The constraint matrix of p by rows: per row its columns, in increasing
/// order, and their values (the transpose of the column-major matrix).
struct row_lists {
    std::vector<std::vector<int>> cols;
    std::vector<std::vector<double>> vals;
};

inline row_lists rows_of(const lp_problem& p) {
    const int m = p.num_rows(), n = p.num_cols();
    row_lists r{std::vector<std::vector<int>>(m), std::vector<std::vector<double>>(m)};
    for (int j = 0; j < n; ++j)
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) {
            r.cols[p.matrix.index[k]].push_back(j);
            r.vals[p.matrix.index[k]].push_back(p.matrix.value[k]);
        }
    return r;
}

/// Calls f(row, cols, vals, rhs) for each finite side of each row of p as a
/// row  vals . x[cols] <= rhs : the upper side as it stands, the lower side
/// negated (so >= rows and both sides of equality and ranged rows).
template <class F>
void for_each_upper_side(const lp_problem& p, const row_lists& rows, F&& f) {
    std::vector<double> negated;
    for (int i = 0; i < p.num_rows(); ++i) {
        const std::span<const int> cols = rows.cols[i];
        if (std::isfinite(p.row_upper[i])) f(i, cols, std::span<const double>(rows.vals[i]), p.row_upper[i]);
        if (std::isfinite(p.row_lower[i])) {
            negated.assign(rows.vals[i].begin(), rows.vals[i].end());
            for (double& v : negated) v = -v;
            f(i, cols, std::span<const double>(negated), -p.row_lower[i]);
        }
    }
}

/// Builds an lp_problem row by row and column by column, with the nonzeros
/// given in any order, and makes the column-major matrix once in finish().
/// The way to build large models (lp_problem::add_row rebuilds the matrix).
class problem_builder {
public:
    explicit problem_builder(lp_problem& p) : p_(&p), entries_(p.matrix.to_triplets()) {
        p.row_names.resize(p.row_lower.size());
        p.col_names.resize(p.cost.size());
    }

    int add_row(double lower, double upper, std::string name = {}) {
        p_->row_lower.push_back(lower);
        p_->row_upper.push_back(upper);
        p_->row_names.push_back(std::move(name));
        return p_->num_rows() - 1;
    }
    int add_col(double cost, double lower, double upper, std::string name = {}, var_kind kind = var_kind::continuous) {
        p_->cost.push_back(cost);
        p_->col_lower.push_back(lower);
        p_->col_upper.push_back(upper);
        p_->col_kind.push_back(kind);
        p_->col_names.push_back(std::move(name));
        return p_->num_cols() - 1;
    }
    /// A nonzero A(row, col) = value (entries of one position add up).
    void add(int row, int col, double value) { entries_.push_back({row, col, value}); }
    lp_problem& problem() { return *p_; }
    /// Makes the matrix from every entry so far (may be called again after more).
    void finish() { p_->matrix = csc_matrix::from_triplets(p_->num_rows(), p_->num_cols(), entries_); }

private:
    lp_problem* p_;
    std::vector<triplet> entries_;
};

} // namespace scanplan::lp
