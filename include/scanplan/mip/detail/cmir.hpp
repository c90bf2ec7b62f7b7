// Complemented mixed-integer rounding (c-MIR) cuts after Marchand and Wolsey (2001): model rows aggregated to
// eliminate continuous columns, simple and variable bounds substituted, integers complemented, MIR-rounded.
#pragma once

#include "../../lp/lp_problem.hpp"
#include "../cut.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <span>
#include <unordered_set>
#include <vector>

namespace scanplan::mip::detail {

/// A variable bound of a continuous column x: x <= coef y + constant (upper) or x >= coef y + constant
/// (lower), y an integer column with finite bounds. Read off a model row holding just x and y, so it holds
/// at every point of the LP relaxation (whatever the values of y).
struct variable_bound {
    int col = -1; ///< y
    double coef = 0.0;
    double constant = 0.0;
    double at(std::span<const double> x) const { return coef * x[col] + constant; }
};

/// The variable bounds of every continuous column, from the rows with exactly one continuous and one
/// integer column (the integer column bounded on both sides): a x + b y <= U gives x <= (U - b y) / a when
/// a > 0 and x >= (U - b y) / a when a < 0; a lower side L <= a x + b y likewise.
struct variable_bounds {
    std::vector<std::vector<variable_bound>> lower, upper; ///< by column
};

inline variable_bounds find_variable_bounds(const lp::lp_problem& p, std::span<const double> lo,
                                            std::span<const double> up, std::span<const char> is_int) {
    const int m = p.num_rows(), n = p.num_cols();
    std::vector<int> count(m, 0), cont(m, -1), integer(m, -1);
    std::vector<double> cont_val(m, 0.0), int_val(m, 0.0);
    for (int j = 0; j < n; ++j)
        for (int t = p.matrix.start[j]; t < p.matrix.start[j + 1]; ++t) {
            const int i = p.matrix.index[t];
            const double v = p.matrix.value[t];
            if (v == 0.0) continue;
            ++count[i];
            if (is_int[j]) {
                integer[i] = j;
                int_val[i] = v;
            } else {
                cont[i] = j;
                cont_val[i] = v;
            }
        }
    variable_bounds vb;
    vb.lower.resize(n);
    vb.upper.resize(n);
    for (int i = 0; i < m; ++i) {
        if (count[i] != 2 || cont[i] < 0 || integer[i] < 0) continue;
        const int x = cont[i], y = integer[i];
        if (!std::isfinite(lo[y]) || !std::isfinite(up[y]) || lo[y] == up[y]) continue;
        const double a = cont_val[i], b = int_val[i];
        auto add = [&](double side, bool side_is_upper) { // a x <= side - b y (upper side) or a x >= side - b y
            const variable_bound bound{y, -b / a, side / a};
            if (!std::isfinite(bound.coef) || !std::isfinite(bound.constant)) return;
            const bool gives_upper = side_is_upper == (a > 0);
            (gives_upper ? vb.upper : vb.lower)[x].push_back(bound);
        };
        if (std::isfinite(p.row_upper[i])) add(p.row_upper[i], true);
        if (std::isfinite(p.row_lower[i])) add(p.row_lower[i], false);
    }
    return vb;
}

/// Limits of the c-MIR separation.
struct cmir_settings {
    int max_aggregations = 5;       ///< rows added to a start row, one per eliminated continuous column
    int max_starts = 1000;          ///< start rows (a side each) tried per call, tightest first
    int max_row_length = 1000;      ///< an aggregation longer than this is not extended
    int max_deltas = 12;            ///< divisors tried per aggregation before delta / 2, / 4, / 8
    double min_f0 = 0.01;           ///< the fractional part f0 of beta / delta is kept in [min_f0, max_f0]:
    double max_f0 = 0.99;           ///< its floor is then far from a rounding error, and 1 / (1 - f0) <= 100
    double min_efficacy = 1e-4;     ///< violation over the coefficient norm of a returned cut
    double max_dynamism = 1e6;      ///< largest over smallest coefficient magnitude of a returned cut
    double max_parallelism = 0.9;   ///< a cut whose cosine with a better one returned is above this is left out
    double bound_distance = 1e-6;   ///< a value this close to a bound counts as at it
};

/// Sparse vector over the columns with a dense scatter array: add, read, clear in O(nonzeros).
class sparse_accumulator {
public:
    explicit sparse_accumulator(int n = 0) : value_(n, 0.0), used_(n, 0) {}
    void add(int j, double v) {
        if (!used_[j]) {
            used_[j] = 1;
            nonzeros_.push_back(j);
        }
        value_[j] += v;
    }
    void set(int j, double v) {
        add(j, 0.0);
        value_[j] = v;
    }
    double operator[](int j) const { return value_[j]; }
    const std::vector<int>& nonzeros() const { return nonzeros_; } ///< touched columns (some may be 0)
    void clear() {
        for (int j : nonzeros_) {
            value_[j] = 0.0;
            used_[j] = 0;
        }
        nonzeros_.clear();
    }

private:
    std::vector<double> value_;
    std::vector<char> used_;
    std::vector<int> nonzeros_;
};

/// c-MIR cuts of a problem's rows over its global bounds (integer columns rounded inwards), so valid at
/// every node. One separate() call:
///
/// 1. Start rows: each finite side of each row, written  a x <= b  (a lower side negated), that holds an
///    integer column with a fractional value, a continuous column strictly between its bounds at x*, or
///    one with a variable bound on a fractional integer, tightest first (by slack over the largest coefficient).
/// 2. Aggregation: rows are added to the start row, each used as the equation  r x + s = U  or
///    r x - s = L  with a slack s >= 0 (so any multiplier is allowed): a side whose slack comes with a
///    positive coefficient is the inequality itself, the slack dropped; otherwise (the needed side is
///    infinite) the slack stays as a continuous term. A step eliminates the continuous column farthest
///    from its (simple or variable) bounds at x* by the tightest unused row holding it; at most
///    max_aggregations steps, stopped by the first cut.
/// 3. Bound substitution: each continuous x_j becomes lb + t, ub - t, c y + d + t (a variable lower bound)
///    or c y + d - t (variable upper), t >= 0, by the bound closest to x*_j; y's coefficient absorbs a_j c.
///    Terms a t with a > 0 are dropped (t >= 0), the others kept. Integer columns are complemented,
///    z = x - lo or up - x, by the nearer bound. This gives the mixed knapsack
///        sum alpha_j z_j - s <= beta,   z_j integer >= 0, s = sum |gamma_k| t_k >= 0.
/// 4. MIR: for delta > 0 and f0 = frac(beta / delta), with F(q) = floor(q) + max(0, frac(q) - f0) / (1 - f0),
///        sum delta F(alpha_j / delta) z_j - s / (1 - f0) <= delta floor(beta / delta)
///    is valid. delta is the |alpha_j| of a z_j strictly inside its range, or the best of them halved
///    1, 2, 3 times; then complementing further columns the other way is kept while it raises the
///    efficacy. The cut is mapped back to the model's columns (z, t and the slacks written in x), tiny
///    coefficients relaxed by their bounds, its right-hand side raised by a rounding margin, and kept
///    when its efficacy at x* is at least min_efficacy and its dynamism at most max_dynamism.
/// 5. Selection: at most one cut per start row; the most efficacious first, leaving out any cut nearly
///    parallel to one already taken.
class cmir_separator {
public:
    cmir_separator() = default;
    cmir_separator(const lp::lp_problem& p, std::span<const double> lo, std::span<const double> up,
                   std::span<const char> is_int, cmir_settings settings = {})
        : set_(settings), n_(p.num_cols()), m_(p.num_rows()), lo_(lo.begin(), lo.end()), up_(up.begin(), up.end()),
          is_int_(is_int.begin(), is_int.end()), row_lower_(p.row_lower), row_upper_(p.row_upper),
          col_start_(p.matrix.start), col_row_(p.matrix.index), col_val_(p.matrix.value),
          vb_(find_variable_bounds(p, lo, up, is_int)) {
        for (int j = 0; j < n_; ++j) // complementing needs integral bounds: z = x - lo, up - x integer
            if (is_int_[j]) {
                lo_[j] = std::ceil(lo_[j] - 1e-9);
                up_[j] = std::floor(up_[j] + 1e-9);
            }
        row_start_.assign(m_ + 1, 0);
        for (int t = 0; t < static_cast<int>(col_row_.size()); ++t) ++row_start_[col_row_[t] + 1];
        for (int i = 0; i < m_; ++i) row_start_[i + 1] += row_start_[i];
        row_col_.resize(col_row_.size());
        row_val_.resize(col_row_.size());
        std::vector<int> next(row_start_.begin(), row_start_.end() - 1);
        for (int j = 0; j < n_; ++j)
            for (int t = col_start_[j]; t < col_start_[j + 1]; ++t) {
                const int k = next[col_row_[t]]++;
                row_col_[k] = j;
                row_val_[k] = col_val_[t];
            }
        row_max_.assign(m_, 0.0);
        for (int i = 0; i < m_; ++i)
            for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) row_max_[i] = std::max(row_max_[i], std::abs(row_val_[k]));
    }

    const variable_bounds& bounds() const { return vb_; }
    const cmir_settings& settings() const { return set_; }

    /// What one separate() call did, for tests and tuning: the cuts found (before the max_cuts choice) and
    /// how many of them came from an aggregation of several rows, used a variable bound, kept a row slack,
    /// or complemented an integer column against the nearer bound.
    struct trace {
        int starts = 0, cuts = 0, aggregated = 0, variable_bound = 0, slack = 0, flipped = 0;
    };

    /// At most `max_cuts` c-MIR cuts violated at x, most efficacious first, without duplicates or
    /// nearly parallel pairs.
    std::vector<cut> separate(std::span<const double> x, int max_cuts, trace* tr = nullptr) const {
        if (n_ == 0 || m_ == 0 || max_cuts <= 0) return {};
        work w(n_);
        w.activity.assign(m_, 0.0);
        for (int i = 0; i < m_; ++i)
            for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) w.activity[i] += row_val_[k] * x[row_col_[k]];
        // A row can give a violated cut when it holds a fractional integer column, a continuous column strictly
        // between its bounds (to be aggregated away) or one whose variable bound brings in a fractional integer.
        std::vector<char> fractional(n_, 0), interesting(n_, 0);
        for (int j = 0; j < n_; ++j) fractional[j] = is_int_[j] && std::abs(x[j] - std::round(x[j])) > set_.bound_distance;
        for (int j = 0; j < n_; ++j) {
            if (is_int_[j]) {
                interesting[j] = fractional[j];
                continue;
            }
            interesting[j] = bound_gap(j, x) > set_.bound_distance;
            for (const auto* list : {&vb_.lower[j], &vb_.upper[j]})
                for (const variable_bound& b : *list) interesting[j] = interesting[j] || fractional[b.col];
        }
        struct start {
            int row;
            bool upper;
            double score;
        };
        std::vector<start> starts;
        for (int i = 0; i < m_; ++i) {
            if (row_start_[i] == row_start_[i + 1] || row_start_[i + 1] - row_start_[i] > set_.max_row_length) continue;
            bool any = false;
            for (int k = row_start_[i]; k < row_start_[i + 1] && !any; ++k) any = interesting[row_col_[k]] != 0;
            if (!any) continue;
            const double scale = std::max(row_max_[i], 1e-9);
            if (std::isfinite(row_upper_[i])) starts.push_back({i, true, (row_upper_[i] - w.activity[i]) / scale});
            if (std::isfinite(row_lower_[i])) starts.push_back({i, false, (w.activity[i] - row_lower_[i]) / scale});
        }
        std::stable_sort(starts.begin(), starts.end(), [](const start& a, const start& b) { return a.score < b.score; });
        if (static_cast<int>(starts.size()) > set_.max_starts) starts.resize(set_.max_starts);
        if (tr) tr->starts += static_cast<int>(starts.size());

        std::vector<cut> cuts;
        std::vector<double> score;
        std::unordered_set<std::uint64_t> seen;
        std::vector<int> used_rows;
        for (const start& s : starts) {
            w.agg.clear();
            w.slacks.clear();
            w.rhs = 0.0;
            w.magnitude = 0.0;
            used_rows.assign(1, s.row);
            add_row(w, s.row, s.upper ? 1.0 : -1.0);
            for (int step = 0;; ++step) {
                if (auto c = cut_from_aggregation(w, x)) {
                    c->normalize(0.0);
                    if (seen.insert(c->fingerprint()).second) {
                        score.push_back(c->efficacy(x));
                        cuts.push_back(std::move(*c));
                        if (tr) {
                            ++tr->cuts;
                            tr->aggregated += used_rows.size() > 1;
                            tr->variable_bound += w.used_variable_bound;
                            tr->slack += w.kept_slack;
                            tr->flipped += w.flipped;
                        }
                    }
                    break;
                }
                if (step >= set_.max_aggregations || static_cast<int>(w.agg.nonzeros().size()) > set_.max_row_length) break;
                if (!eliminate_one(w, x, used_rows)) break;
            }
        }
        return select(std::move(cuts), score, max_cuts);
    }

    /// Greedy choice by efficacy: a cut nearly parallel to one already taken (cosine above max_parallelism)
    /// is left out, so the LP gets fewer rows that cut off the same point the same way.
    std::vector<cut> select(std::vector<cut> cuts, const std::vector<double>& score, int max_cuts) const {
        std::vector<int> order(cuts.size());
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[a] > score[b]; });
        std::vector<double> norm(cuts.size()), dense(n_, 0.0);
        for (std::size_t k = 0; k < cuts.size(); ++k) {
            double s2 = 0.0;
            for (double v : cuts[k].value) s2 += v * v;
            norm[k] = std::sqrt(s2);
        }
        std::vector<int> taken;
        for (int k : order) {
            if (static_cast<int>(taken.size()) >= max_cuts) break;
            const cut& c = cuts[k];
            for (std::size_t t = 0; t < c.index.size(); ++t) dense[c.index[t]] = c.value[t];
            bool parallel = false;
            for (int q : taken) {
                double dot = 0.0;
                for (std::size_t t = 0; t < cuts[q].index.size(); ++t) dot += cuts[q].value[t] * dense[cuts[q].index[t]];
                if (dot > set_.max_parallelism * norm[k] * norm[q]) {
                    parallel = true;
                    break;
                }
            }
            for (int j : c.index) dense[j] = 0.0;
            if (!parallel) taken.push_back(k);
        }
        std::vector<cut> out;
        for (int k : taken) out.push_back(std::move(cuts[k]));
        return out;
    }

private:
    /// A slack written out in the aggregation: coef * s with s = U - r x (upper) or r x - L (lower), coef < 0.
    struct slack_term {
        int row;
        bool upper;
        double coef;
    };
    /// How a continuous column is substituted: x = lb + t, ub - t, vb(y) + t, vb(y) - t.
    enum class substitution { lower, upper, variable_lower, variable_upper };
    /// A continuous term gamma t (gamma < 0) kept in the mixed knapsack: the column (or slack) it stands for.
    struct kept_term {
        double gamma;
        double t;          ///< its value at x*
        int col;           ///< structural column, or -1 for a slack
        substitution how;  ///< for a column
        variable_bound vb; ///< for a variable bound substitution
        int slack;         ///< index into work::slacks for a slack
    };
    /// An integer term alpha z of the mixed knapsack, z = x - lo (at_upper false) or up - x.
    struct integer_term {
        int col;
        double alpha;
        double z;     ///< value at x*
        double range; ///< up - lo (may be infinite)
        bool at_upper;
    };
    struct work {
        explicit work(int n) : agg(n), ints(n), cut(n) {}
        sparse_accumulator agg; ///< the aggregation  sum agg_j x_j + sum slacks <= rhs
        std::vector<slack_term> slacks;
        double rhs = 0.0;
        double magnitude = 0.0; ///< sum of |terms| that went into rhs, for the rounding margin
        sparse_accumulator ints, cut;
        std::vector<kept_term> kept;
        std::vector<integer_term> terms;
        std::vector<double> activity; ///< r x* by row
        bool used_variable_bound = false, kept_slack = false, flipped = false; ///< of the last cut (for trace)
    };

    /// Tightest lower and upper bound of continuous column j at x (simple or variable), with the index of the
    /// variable bound (-1: the simple one, -2: none).
    struct bound_choice {
        double value;
        int vb;
    };
    bound_choice best_lower(int j, std::span<const double> x) const {
        bound_choice b{lo_[j], std::isfinite(lo_[j]) ? -1 : -2};
        for (int k = 0; k < static_cast<int>(vb_.lower[j].size()); ++k) {
            const double v = vb_.lower[j][k].at(x);
            if (b.vb == -2 || v >= b.value) b = {v, k}; // ties: the variable bound
        }
        return b;
    }
    bound_choice best_upper(int j, std::span<const double> x) const {
        bound_choice b{up_[j], std::isfinite(up_[j]) ? -1 : -2};
        for (int k = 0; k < static_cast<int>(vb_.upper[j].size()); ++k) {
            const double v = vb_.upper[j][k].at(x);
            if (b.vb == -2 || v <= b.value) b = {v, k};
        }
        return b;
    }
    /// Distance of x_j from its nearest bound (simple or variable), +inf when it has none.
    double bound_gap(int j, std::span<const double> x) const {
        const bound_choice l = best_lower(j, x), u = best_upper(j, x);
        const double dl = l.vb == -2 ? lp::inf : x[j] - l.value, du = u.vb == -2 ? lp::inf : u.value - x[j];
        return std::min(dl, du);
    }

    /// Adds mu (r x) of row i to the aggregation: by the side the sign of mu needs when finite (its slack
    /// dropped), else by the other side with its slack kept.
    void add_row(work& w, int i, double mu) const {
        const bool natural_upper = mu > 0;
        const double natural = natural_upper ? row_upper_[i] : row_lower_[i];
        for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) w.agg.add(row_col_[k], mu * row_val_[k]);
        if (std::isfinite(natural)) {
            w.rhs += mu * natural;
            w.magnitude += std::abs(mu * natural);
            return;
        }
        // mu > 0 with only L: r x - s = L, so mu r x - mu s = mu L. mu < 0 with only U: mu r x + mu s = mu U.
        const double other = natural_upper ? row_lower_[i] : row_upper_[i];
        w.rhs += mu * other;
        w.magnitude += std::abs(mu * other);
        w.slacks.push_back({i, !natural_upper, natural_upper ? -mu : mu});
    }

    /// Eliminates the continuous column of the aggregation farthest from its bounds at x with the tightest
    /// unused row holding it; false when there is none.
    bool eliminate_one(work& w, std::span<const double> x, std::vector<int>& used_rows) const {
        struct candidate {
            int col;
            double gap;
        };
        std::vector<candidate> cands;
        for (int j : w.agg.nonzeros())
            if (!is_int_[j] && w.agg[j] != 0.0) {
                const double gap = bound_gap(j, x);
                if (gap > set_.bound_distance) cands.push_back({j, gap});
            }
        std::stable_sort(cands.begin(), cands.end(), [](const candidate& a, const candidate& b) { return a.gap > b.gap; });
        for (const candidate& c : cands) {
            const int j = c.col;
            const double a = w.agg[j];
            int best = -1;
            double best_score = lp::inf, best_value = 0.0;
            int best_len = 0;
            for (int t = col_start_[j]; t < col_start_[j + 1]; ++t) {
                const int i = col_row_[t];
                const double r = col_val_[t];
                if (r == 0.0 || std::abs(r) < 1e-4 * row_max_[i]) continue; // a huge multiplier on the rest of the row
                if (std::find(used_rows.begin(), used_rows.end(), i) != used_rows.end()) continue;
                const int len = row_start_[i + 1] - row_start_[i];
                if (len > set_.max_row_length) continue;
                const double mu = -a / r;
                const double natural = mu > 0 ? row_upper_[i] : row_lower_[i];
                const double other = mu > 0 ? row_lower_[i] : row_upper_[i];
                if (!std::isfinite(natural) && !std::isfinite(other)) continue; // a free row
                // Slack of the side used over the row's scale; a kept slack counts double (it stays in the cut).
                const double slack = std::isfinite(natural) ? std::abs(natural - w.activity[i])
                                                            : 2.0 * std::abs(w.activity[i] - other) + 1e-9;
                const double score = slack / std::max(row_max_[i], 1e-9);
                if (score < best_score || (score == best_score && len < best_len)) {
                    best = i;
                    best_score = score;
                    best_value = r;
                    best_len = len;
                }
            }
            if (best < 0) continue;
            add_row(w, best, -a / best_value);
            w.agg.set(j, 0.0); // exactly eliminated
            used_rows.push_back(best);
            return true;
        }
        return false;
    }

    /// Value at x of slack k of the aggregation.
    double slack_value(const work& w, const slack_term& s) const {
        return s.upper ? row_upper_[s.row] - w.activity[s.row] : w.activity[s.row] - row_lower_[s.row];
    }

    /// Efficacy (in the mixed knapsack's own variables) of the MIR of divisor delta; -inf when f0 is out of range.
    double mir_efficacy(const work& w, double beta, double cont_viol, double cont_norm2, double delta) const {
        if (!(delta > 0.0) || !std::isfinite(delta)) return -lp::inf;
        const double b = beta / delta;
        if (!(std::abs(b) < 1e9)) return -lp::inf;
        const double fb = std::floor(b), f0 = b - fb;
        if (f0 < set_.min_f0 || f0 > set_.max_f0) return -lp::inf;
        const double inv = 1.0 / (1.0 - f0);
        double viol = -delta * fb - cont_viol * inv, norm2 = cont_norm2 * inv * inv;
        for (const integer_term& t : w.terms) {
            const double c = delta * rounded(t.alpha / delta, f0);
            viol += c * t.z;
            norm2 += c * c;
        }
        return norm2 > 0.0 ? viol / std::sqrt(norm2) : -lp::inf;
    }
    /// F(q) = floor(q) + max(0, frac(q) - f0) / (1 - f0): continuous and nondecreasing in q.
    static double rounded(double q, double f0) {
        const double fq = std::floor(q), fj = q - fq;
        return fq + std::max(0.0, fj - f0) / (1.0 - f0);
    }

    /// The c-MIR cut of the current aggregation at x, if one is violated enough (steps 3 and 4 above).
    std::optional<cut> cut_from_aggregation(work& w, std::span<const double> x) const {
        // 3. Bound substitution of the continuous columns; integer coefficients gathered in w.ints.
        w.ints.clear();
        w.kept.clear();
        w.terms.clear();
        w.used_variable_bound = w.kept_slack = w.flipped = false;
        double beta = w.rhs, magnitude = w.magnitude;
        for (int j : w.agg.nonzeros()) {
            const double a = w.agg[j];
            if (a == 0.0) continue;
            if (is_int_[j]) {
                w.ints.add(j, a);
                continue;
            }
            const bound_choice l = best_lower(j, x), u = best_upper(j, x);
            if (l.vb == -2 && u.vb == -2) return std::nullopt; // a free continuous column
            const double dl = l.vb == -2 ? lp::inf : x[j] - l.value, du = u.vb == -2 ? lp::inf : u.value - x[j];
            // The nearer bound; on a tie the one whose t is dropped (a > 0: lower side, a < 0: upper side).
            const bool use_lower = dl < du || (dl == du && a > 0);
            const bound_choice& b = use_lower ? l : u;
            kept_term k{};
            k.col = j;
            k.slack = -1;
            if (b.vb == -1) {
                k.how = use_lower ? substitution::lower : substitution::upper;
                const double bound = use_lower ? lo_[j] : up_[j];
                beta -= a * bound;
                magnitude += std::abs(a * bound);
            } else {
                k.how = use_lower ? substitution::variable_lower : substitution::variable_upper;
                k.vb = (use_lower ? vb_.lower : vb_.upper)[j][b.vb];
                w.ints.add(k.vb.col, a * k.vb.coef);
                w.used_variable_bound = true;
                beta -= a * k.vb.constant;
                magnitude += std::abs(a * k.vb.constant) +
                             std::abs(a * k.vb.coef) * std::max(std::abs(lo_[k.vb.col]), std::abs(up_[k.vb.col]));
            }
            k.gamma = use_lower ? a : -a;
            k.t = use_lower ? dl : du;
            if (k.gamma < 0) w.kept.push_back(k);
        }
        for (int s = 0; s < static_cast<int>(w.slacks.size()); ++s) {
            kept_term k{};
            k.gamma = w.slacks[s].coef;
            k.t = slack_value(w, w.slacks[s]);
            k.col = -1;
            k.slack = s;
            if (k.gamma < 0) w.kept.push_back(k);
            w.kept_slack = w.kept_slack || k.gamma < 0;
        }
        // Integer columns: fixed ones into beta, the others complemented by the nearer bound.
        for (int j : w.ints.nonzeros()) {
            const double a = w.ints[j];
            if (a == 0.0) continue;
            if (lo_[j] == up_[j]) {
                beta -= a * lo_[j];
                magnitude += std::abs(a * lo_[j]);
                continue;
            }
            const bool lo_ok = std::isfinite(lo_[j]), up_ok = std::isfinite(up_[j]);
            if (!lo_ok && !up_ok) return std::nullopt; // an unbounded integer column
            const bool at_upper = up_ok && (!lo_ok || up_[j] - x[j] < x[j] - lo_[j]);
            const double bound = at_upper ? up_[j] : lo_[j];
            beta -= a * bound;
            magnitude += std::abs(a * bound);
            w.terms.push_back({j, at_upper ? -a : a, at_upper ? bound - x[j] : x[j] - bound, up_[j] - lo_[j], at_upper});
        }
        if (w.terms.empty()) return std::nullopt;
        double cont_viol = 0.0, cont_norm2 = 0.0;
        for (const kept_term& k : w.kept) {
            cont_viol += -k.gamma * k.t;
            cont_norm2 += k.gamma * k.gamma;
        }

        // 4. The divisor: the |alpha| of integer terms strictly inside their range, then halvings of the best.
        std::vector<double> deltas;
        double amax = 0.0;
        for (const integer_term& t : w.terms) amax = std::max(amax, std::abs(t.alpha));
        for (const integer_term& t : w.terms) {
            if (!(t.z > set_.bound_distance && t.z < t.range - set_.bound_distance)) continue;
            const double d = std::abs(t.alpha);
            if (d < 1e-6 * amax) continue;
            bool dup = false;
            for (double e : deltas) dup = dup || std::abs(e - d) <= 1e-9 * std::max(e, d);
            if (!dup) deltas.push_back(d);
            if (static_cast<int>(deltas.size()) >= set_.max_deltas) break;
        }
        if (deltas.empty()) return std::nullopt; // every integer at a bound: x* satisfies every MIR of this row
        double best_delta = -1.0, best_eff = 0.0;
        for (double d : deltas) {
            const double e = mir_efficacy(w, beta, cont_viol, cont_norm2, d);
            if (e > best_eff) {
                best_eff = e;
                best_delta = d;
            }
        }
        if (best_delta < 0) return std::nullopt;
        const double base = best_delta;
        for (double div : {2.0, 4.0, 8.0}) {
            const double e = mir_efficacy(w, beta, cont_viol, cont_norm2, base / div);
            if (e > best_eff) {
                best_eff = e;
                best_delta = base / div;
            }
        }
        // Complement further integer columns the other way while that raises the efficacy.
        for (integer_term& t : w.terms) {
            if (!std::isfinite(t.range) || !(t.z > set_.bound_distance && t.z < t.range - set_.bound_distance)) continue;
            // alpha z = alpha (range - z'): alpha' = -alpha, beta' = beta - alpha range.
            const double old_alpha = t.alpha, old_z = t.z, new_beta = beta - old_alpha * t.range;
            t.alpha = -old_alpha;
            t.z = t.range - old_z;
            t.at_upper = !t.at_upper;
            const double e = mir_efficacy(w, new_beta, cont_viol, cont_norm2, best_delta);
            if (e > best_eff) {
                best_eff = e;
                beta = new_beta;
                magnitude += std::abs(old_alpha * t.range);
                w.flipped = true;
            } else {
                t.alpha = old_alpha;
                t.z = old_z;
                t.at_upper = !t.at_upper;
            }
        }
        if (best_eff < set_.min_efficacy) return std::nullopt;

        // The cut in the model's columns:  sum c_j z_j + sum e_k t_k <= delta floor(beta / delta).
        const double delta = best_delta, b = beta / delta, fb = std::floor(b), f0 = b - fb;
        double h = delta * fb;
        w.cut.clear();
        for (const integer_term& t : w.terms) {
            const double c = delta * rounded(t.alpha / delta, f0);
            if (c == 0.0) continue;
            if (t.at_upper) { // z = up - x
                w.cut.add(t.col, -c);
                h -= c * up_[t.col];
                magnitude += std::abs(c * up_[t.col]);
            } else { // z = x - lo
                w.cut.add(t.col, c);
                h += c * lo_[t.col];
                magnitude += std::abs(c * lo_[t.col]);
            }
        }
        for (const kept_term& k : w.kept) {
            const double e = k.gamma / (1.0 - f0); // < 0
            if (k.col < 0) {
                const slack_term& s = w.slacks[k.slack];
                const double sign = s.upper ? -1.0 : 1.0; // s = U - r x or r x - L
                for (int q = row_start_[s.row]; q < row_start_[s.row + 1]; ++q) w.cut.add(row_col_[q], sign * e * row_val_[q]);
                const double side = s.upper ? row_upper_[s.row] : row_lower_[s.row];
                h += sign * e * side;
                magnitude += std::abs(e * side);
                continue;
            }
            switch (k.how) {
            case substitution::lower: // t = x - lb
                w.cut.add(k.col, e);
                h += e * lo_[k.col];
                magnitude += std::abs(e * lo_[k.col]);
                break;
            case substitution::upper: // t = ub - x
                w.cut.add(k.col, -e);
                h -= e * up_[k.col];
                magnitude += std::abs(e * up_[k.col]);
                break;
            case substitution::variable_lower: // t = x - c y - d
                w.cut.add(k.col, e);
                w.cut.add(k.vb.col, -e * k.vb.coef);
                h += e * k.vb.constant;
                magnitude += std::abs(e * k.vb.constant);
                break;
            case substitution::variable_upper: // t = c y + d - x
                w.cut.add(k.col, -e);
                w.cut.add(k.vb.col, e * k.vb.coef);
                h -= e * k.vb.constant;
                magnitude += std::abs(e * k.vb.constant);
                break;
            }
        }
        return finish_cut(w, x, h, magnitude);
    }

    /// Drops tiny coefficients (relaxed by their bounds: g x >= g lo for g > 0), adds the rounding margin to
    /// the right-hand side, and keeps the cut when its dynamism and efficacy at x pass.
    std::optional<cut> finish_cut(work& w, std::span<const double> x, double h, double magnitude) const {
        double gmax = 0.0;
        for (int j : w.cut.nonzeros()) gmax = std::max(gmax, std::abs(w.cut[j]));
        if (!(gmax > 0.0) || !std::isfinite(gmax) || !std::isfinite(h)) return std::nullopt;
        cut c;
        double gmin = lp::inf;
        for (int j : w.cut.nonzeros()) {
            const double g = w.cut[j];
            if (g == 0.0) continue;
            if (std::abs(g) < gmax / set_.max_dynamism) {
                const double bound = g > 0 ? lo_[j] : up_[j]; // the least value of g x_j
                if (std::isfinite(bound)) {
                    h -= g * bound;
                    magnitude += std::abs(g * bound);
                    continue;
                }
            }
            c.index.push_back(j);
            c.value.push_back(g);
            gmin = std::min(gmin, std::abs(g));
        }
        if (c.index.empty() || gmax / gmin > set_.max_dynamism) return std::nullopt;
        // Rounding margin. Every term that went into h was computed to about 1e-16 of its size, and a
        // coefficient error grows at most by 1 / (1 - f0) <= 100 in the rounding, so the activity of the cut
        // at any point within the bounds is off by about 1e-14 of `magnitude` (the sum of |terms|, each a
        // coefficient times a bound). 1e-11 of it, and 1e-9 of |h|, leave a factor of 1000 on the safe side;
        // a larger margin weakens cuts on columns with large bounds (bell5: 10^4) measurably.
        h += 1e-11 * magnitude + 1e-9 * std::max(1.0, std::abs(h));
        c.lower = -lp::inf;
        c.upper = h;
        if (c.efficacy(x) < set_.min_efficacy) return std::nullopt;
        return c;
    }

    cmir_settings set_{};
    int n_ = 0, m_ = 0;
    std::vector<double> lo_, up_;
    std::vector<char> is_int_;
    std::vector<double> row_lower_, row_upper_;
    std::vector<int> col_start_, col_row_;
    std::vector<double> col_val_;
    std::vector<int> row_start_, row_col_;
    std::vector<double> row_val_, row_max_;
    variable_bounds vb_;
};

} // namespace scanplan::mip::detail
