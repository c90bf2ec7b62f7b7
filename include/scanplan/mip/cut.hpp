// A cut or lazy constraint: one sparse row  lower <= a'x <= upper  over the
// model's columns, valid everywhere (global). Normalized for deduplication.
#pragma once

#include "../lp/lp_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace scanplan::mip {

struct cut {
    std::vector<int> index;    ///< column indices, strictly increasing after normalize()
    std::vector<double> value; ///< coefficients
    double lower = -lp::inf;
    double upper = lp::inf;

    /// Activity a'x.
    double activity(std::span<const double> x) const {
        double s = 0.0;
        for (std::size_t k = 0; k < index.size(); ++k) s += value[k] * x[index[k]];
        return s;
    }
    /// How far x is outside [lower, upper] (0 when satisfied).
    double violation(std::span<const double> x) const {
        const double a = activity(x);
        return std::max({lower - a, a - upper, 0.0});
    }
    /// Relative violation: the violation divided by the coefficient norm.
    double efficacy(std::span<const double> x) const {
        double norm = 0.0;
        for (double v : value) norm += v * v;
        return norm > 0.0 ? violation(x) / std::sqrt(norm) : 0.0;
    }

    /// Sorts the terms, merges duplicates and drops zeros.
    void normalize(double zero) {
        std::vector<std::size_t> order(index.size());
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return index[a] < index[b]; });
        std::vector<int> idx;
        std::vector<double> val;
        for (std::size_t k : order) {
            if (!idx.empty() && idx.back() == index[k])
                val.back() += value[k];
            else {
                idx.push_back(index[k]);
                val.push_back(value[k]);
            }
        }
        index.clear();
        value.clear();
        for (std::size_t k = 0; k < idx.size(); ++k)
            if (std::abs(val[k]) > zero) {
                index.push_back(idx[k]);
                value.push_back(val[k]);
            }
    }

    /// Hash of the support, coefficients and bounds scaled by the largest
    /// coefficient magnitude, so that positive multiples of one row hash alike.
    std::uint64_t fingerprint() const {
        double scale = 0.0;
        for (double v : value) scale = std::max(scale, std::abs(v));
        std::uint64_t h = 1469598103934665603ull;
        auto mix = [&h](std::uint64_t v) {
            h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        };
        auto quantize = [scale](double v) {
            return std::isfinite(v) ? static_cast<std::uint64_t>(std::llround(v / scale * 1e9)) : 0x7ff0ull;
        };
        for (std::size_t k = 0; k < index.size(); ++k) {
            mix(static_cast<std::uint64_t>(index[k]));
            mix(quantize(value[k]));
        }
        mix(quantize(lower));
        mix(quantize(upper));
        return h;
    }
};

} // namespace scanplan::mip
