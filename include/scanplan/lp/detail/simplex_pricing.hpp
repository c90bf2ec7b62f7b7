// Pricing of the simplex: Devex choice of the entering column (primal) and its reference
// weights, dual steepest-edge choice of the leaving row and its weights, the pivot row.
#pragma once

#include "simplex_basis.hpp"
#include "simplex_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace scanplan::lp::detail {

inline constexpr double devex_reset = 1e6; ///< a Devex weight above this resets all weights to 1
inline constexpr double min_weight = 1e-8; ///< floor of the dual steepest-edge weights

// ---- primal: Devex ----------------------------------------------------------------

/// The entering variable: the largest dual infeasibility^2 / Devex weight; -1 when dual feasible.
inline int devex_price(const simplex_state& st) {
    int q = -1;
    double best = 0.0;
    for (int j = 0; j < st.n + st.m; ++j) {
        const double inf_j = st.dual_infeasibility(j);
        if (inf_j <= 0.0) continue;
        const double score = inf_j * inf_j / st.devex[j];
        if (score > best) {
            best = score;
            q = j;
        }
    }
    return q;
}

// ---- dual: steepest edge ---------------------------------------------------------

/// The leaving row: the largest primal infeasibility^2 / weight; -1 when primal feasible.
inline int dse_price(const simplex_state& st) {
    int r = -1;
    double best = 0.0;
    for (int i = 0; i < st.m; ++i) {
        const double inf_i = st.primal_infeasibility(st.head[i]);
        if (inf_i <= 0.0) continue;
        const double score = inf_i * inf_i / st.dse[i];
        if (score > best) {
            best = score;
            r = i;
        }
    }
    return r;
}

/// Dual steepest-edge weights after the pivot on row r (rho = e_r^T B^{-1},
/// alpha = B^{-1} a_q, both of the basis before the change): Forrest and Goldfarb's
/// update w_i' = w_i - 2 (alpha_i / alpha_r) tau_i + (alpha_i / alpha_r)^2 w_r, tau = B^{-1} rho.
/// Its floor is the exact lower bound (alpha_i / alpha_r)^2 / ||a_p||^2 (a_p the leaving
/// column: the new row i of B^{-1} times a_p is -alpha_i / alpha_r, then Cauchy-Schwarz);
/// without the division by ||a_p||^2 the floor overstates the weights whenever a long
/// structural column leaves, and the pricing then follows wrong norms (fit2p took 8x the pivots).
inline void dse_update(simplex_state& st, int r, const vec& rho, const vec& alpha) {
    vec tau = rho;
    st.factor.ftran(tau);
    const double wr = rho.squaredNorm();
    const double ar = alpha[r];
    const double leaving_norm2 = st.column_squared_norm(st.head[r]);
    for (int i = 0; i < st.m; ++i) {
        if (i == r || alpha[i] == 0.0) continue;
        const double ratio = alpha[i] / ar;
        st.dse[i] = std::max({st.dse[i] - 2.0 * ratio * tau[i] + ratio * ratio * wr, ratio * ratio / leaving_norm2,
                              min_weight});
    }
    st.dse[r] = std::max(wr / (ar * ar), min_weight);
}

// ---- the pivot row -------------------------------------------------------------

/// Work space of pivot_row, sized once per dual simplex run.
struct pivot_row_work {
    std::vector<double> arow; ///< per variable: its entry of the pivot row (valid on `touched`)
    std::vector<int> touched; ///< the variables arow holds this iteration
    std::vector<char> in_row; ///< per structural: already in touched (cleared after use)

    explicit pivot_row_work(const simplex_state& st) : arow(st.n + st.m, 0.0), in_row(st.n, 0) {}
};

/// Pivot row alpha_r = rho^T [A -I] on the nonbasic columns: row-wise over
/// the rows rho touches when that is cheaper (rho is often sparse).
inline void pivot_row(simplex_state& st, const vec& rho, pivot_row_work& w) {
    w.touched.clear();
    st.ensure_rows();
    std::size_t work = 0;
    for (int i = 0; i < st.m; ++i)
        if (rho[i] != 0.0) work += st.row[i].size() + 1;
    if (2 * work < st.row_nnz + static_cast<std::size_t>(st.m)) {
        for (int i = 0; i < st.m; ++i) {
            const double ri = rho[i];
            if (ri == 0.0) continue;
            for (auto [j, a] : st.row[i]) {
                if (!w.in_row[j]) w.in_row[j] = 1, w.arow[j] = 0.0, w.touched.push_back(j);
                w.arow[j] += ri * a;
            }
            w.arow[st.n + i] = -ri;
            w.touched.push_back(st.n + i);
        }
        for (int j : w.touched)
            if (j < st.n) w.in_row[j] = 0;
    } else {
        for (int j = 0; j < st.n + st.m; ++j)
            if (st.stat[j] != basis_status::basic) w.arow[j] = st.dot_column(j, rho), w.touched.push_back(j);
    }
}

// ---- primal: Devex weights from the pivot row ----------------------------------

/// Devex reference weights from the pivot row (w: rho^T [A -I] with
/// rho = e_r^T B^{-1}, q entering with pivot alpha_r); call before the basis change.
inline void devex_update(simplex_state& st, int r, int q, double pivot, const pivot_row_work& w) {
    const int leaving = st.head[r];
    const double wq = st.devex[q];
    for (int j : w.touched) {
        if (st.stat[j] == basis_status::basic || j == q) continue;
        const double a = w.arow[j] / pivot;
        st.devex[j] = std::max(st.devex[j], a * a * wq);
    }
    st.devex[leaving] = std::max(wq / (pivot * pivot), 1.0);
    if (st.devex[leaving] > devex_reset) std::fill(st.devex.begin(), st.devex.end(), 1.0);
}

} // namespace scanplan::lp::detail
