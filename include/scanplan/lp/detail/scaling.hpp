// Geometric-mean scaling of an LP matrix with power-of-two factors, so that
// scaling and unscaling are exact in floating point.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace scanplan::lp::detail {

inline double nearest_power_of_two(double v) {
    if (!(v > 0.0) || !std::isfinite(v)) return 1.0;
    return std::exp2(std::round(std::log2(v)));
}

/// Scale factor for a vector of magnitudes |a_k| * other_scale_k: 1/sqrt(min*max).
inline double geometric_factor(double min_abs, double max_abs) {
    if (!(max_abs > 0.0)) return 1.0;
    return nearest_power_of_two(1.0 / std::sqrt(min_abs * max_abs));
}

/// Computes row and column factors R, C so that R_i a_ij C_j is near 1 in
/// magnitude: a few passes of alternating geometric scaling.
/// cols[j] holds (row, value) pairs of column j.
template <class Columns>
void geometric_scaling(const Columns& cols, int num_rows, std::vector<double>& row_scale,
                       std::vector<double>& col_scale, int passes = 6) {
    const int n = static_cast<int>(cols.size());
    row_scale.assign(static_cast<std::size_t>(num_rows), 1.0);
    col_scale.assign(static_cast<std::size_t>(n), 1.0);
    std::vector<double> rmin(num_rows), rmax(num_rows);
    for (int pass = 0; pass < passes; ++pass) {
        std::fill(rmin.begin(), rmin.end(), HUGE_VAL);
        std::fill(rmax.begin(), rmax.end(), 0.0);
        for (int j = 0; j < n; ++j)
            for (auto [i, v] : cols[j]) {
                const double a = std::abs(v) * col_scale[j];
                rmin[i] = std::min(rmin[i], a);
                rmax[i] = std::max(rmax[i], a);
            }
        for (int i = 0; i < num_rows; ++i) row_scale[i] = geometric_factor(rmin[i], rmax[i]);
        for (int j = 0; j < n; ++j) {
            double cmin = HUGE_VAL, cmax = 0.0;
            for (auto [i, v] : cols[j]) {
                const double a = std::abs(v) * row_scale[i];
                cmin = std::min(cmin, a);
                cmax = std::max(cmax, a);
            }
            col_scale[j] = geometric_factor(cmin, cmax);
        }
    }
}

} // namespace scanplan::lp::detail
