// Basis and factor management of the simplex: B from the basic columns, refactorization
// (a singular basis repaired with logicals), FTRAN/BTRAN wrappers, primal values and duals.
#pragma once

#include "basis_factor.hpp"
#include "simplex_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace scanplan::lp::detail {

/// Thrown inside simplex_solver::solve() when a basis cannot be repaired.
struct singular_basis {};
/// Thrown inside simplex_solver::solve() when the time budget runs out in a factorization.
struct factor_interrupted {};

inline constexpr double factor_accuracy = 1e-6; ///< residual a fresh factorization must meet

/// The basis matrix B: column k is the column of head[k].
inline basis_factor::sparse basis_matrix(const simplex_state& st) {
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < st.m; ++k) {
        const int j = st.head[k];
        if (j >= st.n)
            t.emplace_back(j - st.n, k, -1.0);
        else
            for (auto [i, a] : st.col[j]) t.emplace_back(i, k, a);
    }
    basis_factor::sparse b(st.m, st.m);
    b.setFromTriplets(t.begin(), t.end());
    b.makeCompressed();
    return b;
}

/// A fresh factorization of B. A singular or ill-conditioned B is repaired
/// (basis_factor::repair): the columns it picks go nonbasic (to their nearer bound), the
/// logicals of its rows take their positions. Throws singular_basis when the repair fails,
/// factor_interrupted when the time budget (st.opt.lim.time) runs out in a factorization.
inline void refactor(simplex_state& st) {
    ++st.stats.factorizations;
    const budget* time = &st.opt.lim.time;
    auto b = basis_matrix(st);
    if (st.factor.factorize(b, factor_accuracy, time)) {
        st.need_refactor = false;
        return;
    }
    if (st.factor.interrupted()) throw factor_interrupted{};
    ++st.stats.basis_repairs;
    std::vector<std::pair<int, int>> swaps;
    const bool repaired = st.factor.repair(b, factor_accuracy, swaps, time);
    for (auto [pos, row] : swaps) { // in order: a position may be swapped twice
        const int out = st.head[pos];
        const int in = st.n + row;
        if (st.stat[in] == basis_status::basic) throw singular_basis{}; // repair never picks these
        st.stat[out] = basis_status::at_lower;
        st.place_nonbasic(out, std::abs(st.x[out] - st.lo[out]) <= std::abs(st.x[out] - st.up[out])
                                   ? basis_status::at_lower
                                   : basis_status::at_upper);
        st.head[pos] = in;
        st.stat[in] = basis_status::basic;
    }
    std::fill(st.dse.begin(), st.dse.end(), 1.0);
    if (st.factor.interrupted()) throw factor_interrupted{};
    if (!repaired) throw singular_basis{};
    st.need_refactor = false;
}

/// Refactorizes unless the factor is valid for the current basis size and no change asked for one.
inline void ensure_factor(simplex_state& st) {
    if (st.need_refactor || !st.factor.valid() || st.factor.size() != st.m) refactor(st);
}

/// alpha = B^{-1} a_q (FTRAN of the column of variable q).
inline vec ftran_column(const simplex_state& st, int q) {
    vec alpha = st.column(q);
    st.factor.ftran(alpha);
    return alpha;
}

/// rho = e_r^T B^{-1} (BTRAN of a unit vector): row r of B^{-1}.
inline vec btran_unit(const simplex_state& st, int r) {
    vec rho = vec::Zero(st.m);
    rho[r] = 1.0;
    st.factor.btran(rho);
    return rho;
}

/// Basic values from the nonbasic ones: x_B = B^{-1} (-N x_N).
inline void compute_primal(simplex_state& st) {
    vec rhs = vec::Zero(st.m);
    for (int j = 0; j < st.n + st.m; ++j)
        if (st.stat[j] != basis_status::basic && st.x[j] != 0.0) st.add_column_to(j, -st.x[j], rhs);
    st.factor.ftran(rhs);
    for (int i = 0; i < st.m; ++i) st.x[st.head[i]] = rhs[i];
}

/// Duals y = B^{-T} c_B and reduced costs d = c - [A -I]^T y (0 on basics) for costs `c`.
inline void compute_duals(simplex_state& st, const std::vector<double>& c) {
    vec cb(st.m);
    for (int i = 0; i < st.m; ++i) cb[i] = c[st.head[i]];
    st.factor.btran(cb);
    st.y = cb;
    for (int j = 0; j < st.n + st.m; ++j)
        st.d[j] = st.stat[j] == basis_status::basic ? 0.0 : c[j] - st.dot_column(j, st.y);
}

/// The basis change at position r: q enters (alpha = B^{-1} a_q), the old
/// basic variable has already been given its nonbasic status and value.
inline void replace_basic(simplex_state& st, int r, int q, const vec& alpha) {
    st.head[r] = q;
    st.stat[q] = basis_status::basic;
    st.factor.update(r, alpha, st.opt.tol.zero);
}

} // namespace scanplan::lp::detail
