// RENS and RINS (Berthold 2014; Danna, Rothberg, Le Pape 2005): the sub-MIP of a problem around an LP point, integer
// columns at integral values (RINS: those also equal in the incumbent) fixed, fractional ones confined to their roundings.
#pragma once

#include "../lp/lp_problem.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

namespace scanplan::mip {

/// The RENS neighbourhood of LP point x within bounds [lo, up]: every integer column whose value is
/// integral is fixed there, every fractional one bounded by floor(x) and ceil(x); continuous columns keep
/// [lo, up]. With an incumbent (RINS), only the columns where it agrees with x are fixed, and the fractional
/// ones keep [lo, up]. Every integer-feasible point of the result is one of `p` (only bounds are tightened).
struct rens_neighbourhood {
    lp::lp_problem sub;
    int fixed = 0;    ///< integer columns fixed
    int integers = 0; ///< integer columns in all
    double fixed_fraction() const { return integers > 0 ? static_cast<double>(fixed) / integers : 0.0; }
};

inline rens_neighbourhood rens_subproblem(const lp::lp_problem& p, const std::vector<char>& is_int,
                                          std::span<const double> x, std::span<const double> lo,
                                          std::span<const double> up, double integrality_tol,
                                          std::span<const double> incumbent = {}) {
    rens_neighbourhood r;
    r.sub = p;
    for (int j = 0; j < p.num_cols(); ++j) {
        double l = std::max(p.col_lower[j], lo[j]), u = std::min(p.col_upper[j], up[j]);
        if (is_int[j]) {
            ++r.integers;
            const double v = std::round(x[j]);
            if (std::abs(x[j] - v) <= integrality_tol && (incumbent.empty() || std::abs(incumbent[j] - v) <= integrality_tol)) {
                l = u = l <= u ? std::clamp(v, l, u) : v;
                ++r.fixed;
            } else if (incumbent.empty()) {
                l = std::max(l, std::floor(x[j]));
                u = std::min(u, std::ceil(x[j]));
            }
        }
        r.sub.col_lower[j] = l;
        r.sub.col_upper[j] = u;
    }
    return r;
}

} // namespace scanplan::mip
