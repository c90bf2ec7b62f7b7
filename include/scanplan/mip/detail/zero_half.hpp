// Zero-half cuts ({0,1/2}-Chvatal-Gomory cuts, Caprara and Fischetti 1996): half the sum of integer model rows
// and bound rows whose coefficients all come out even and whose right-hand side odd, rounded down to an integer.
#pragma once

#include "../../lp/lp_problem.hpp"
#include "../cut.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <span>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace scanplan::mip::detail {

/// One side of a model row as  sum_k coef[k] x_{col[k]} <= rhs  with integer coefficients on integer
/// columns (the row scaled by a small integer when that makes it integral, fixed columns moved into rhs,
/// rhs rounded down: the left side is an integer at every integer point).
struct zero_half_row {
    std::vector<int> col;
    std::vector<std::int64_t> coef;
    std::int64_t rhs = 0;
};

/// Limits of the zero-half separation.
struct zero_half_settings {
    double min_violation = 1e-3; ///< a cut's violation (1 - slack of its combination) / 2 must exceed this
    int max_rows = 3000;         ///< rows of the reduced mod-2 system kept, least slack first
    double at_bound = 1e-9;      ///< a column this close to a bound is at it (its bound row has no slack)
};

namespace zero_half_detail {

inline bool integral(double v, double& rounded) {
    rounded = std::round(v);
    return std::abs(v - rounded) <= 1e-9 * std::max(1.0, std::abs(v));
}

/// The <= row  sum vals x <= rhs  over cols made integral, or false when some column is continuous (not
/// fixed) or no scale in 1..12 makes every coefficient an integer of magnitude below 2^40.
inline bool integral_row(std::span<const int> cols, std::span<const double> vals, double rhs,
                         std::span<const double> lo, std::span<const double> up, std::span<const char> is_int,
                         zero_half_row& out) {
    static constexpr int scales[] = {1, 2, 3, 4, 5, 6, 8, 10, 12};
    constexpr double largest = 1099511627776.0; // 2^40: sums of a few thousand rows stay far inside int64
    for (int s : scales) {
        out = {};
        double r = s * rhs;
        bool ok = true;
        for (std::size_t t = 0; t < cols.size() && ok; ++t) {
            const int j = cols[t];
            const double a = s * vals[t];
            if (a == 0.0) continue;
            double ar = 0.0;
            if (!integral(a, ar) || std::abs(ar) >= largest) {
                ok = false;
                break;
            }
            if (lo[j] == up[j]) { // fixed: moves into the right-hand side (an integer column's value is integral)
                double v = 0.0;
                if (!is_int[j] || !integral(lo[j], v)) {
                    ok = false;
                    break;
                }
                r -= ar * v;
                continue;
            }
            if (!is_int[j]) return false; // no scale helps a continuous column
            out.col.push_back(j);
            out.coef.push_back(static_cast<std::int64_t>(ar));
        }
        if (!ok) continue;
        if (out.col.empty() || !std::isfinite(r) || std::abs(r) >= largest) return false;
        out.rhs = static_cast<std::int64_t>(std::floor(r + 1e-9 * std::max(1.0, std::abs(r))));
        return true;
    }
    return false;
}

/// A set of reduced-system rows or columns as bits.
struct bitset {
    std::vector<std::uint64_t> w;
    explicit bitset(int n = 0) : w((static_cast<std::size_t>(n) + 63) / 64, 0) {}
    void flip(int i) { w[i >> 6] ^= std::uint64_t{1} << (i & 63); }
    bool test(int i) const { return (w[i >> 6] >> (i & 63)) & 1u; }
    void xor_with(const bitset& o) {
        for (std::size_t k = 0; k < w.size(); ++k) w[k] ^= o.w[k];
    }
    bool none() const {
        for (std::uint64_t v : w)
            if (v) return false;
        return true;
    }
    template <class F>
    void for_each(F&& f) const {
        for (std::size_t k = 0; k < w.size(); ++k)
            for (std::uint64_t v = w[k]; v; v &= v - 1) f(static_cast<int>(k * 64 + std::countr_zero(v)));
    }
    std::uint64_t hash() const {
        std::uint64_t h = 1469598103934665603ull;
        for (std::uint64_t v : w) h = (h ^ v) * 1099511628211ull;
        return h;
    }
    bool operator==(const bitset&) const = default;
};

} // namespace zero_half_detail

/// The zero-half cuts of a problem's integer rows. At an LP point x, each row has the slack rhs - a x, each
/// integer column j the distance d_j of x_j to its nearer finite bound beta_j (the slack of the bound row
/// x_j >= beta_j or x_j <= beta_j). Writing x_j = beta_j +- y_j (y_j >= 0), half a sum of rows whose rhs is
/// odd, rounded down, is violated by (1 - slack of the rows - sum of d_j over the columns with an odd
/// coefficient) / 2: a search over the rows mod 2 for an odd right-hand side with total weight below 1.
/// Columns at a bound cost nothing and leave the system; rows of slack near 1 or more cannot take part.
/// The search is Gaussian elimination mod 2 (after Koster, Zymolka and Kutschka 2009) on the reduced
/// system: each column (most fractional first) is eliminated with the row of least slack that holds it, and
/// every row of the elimination is checked for a violated cut along the way.
class zero_half_separator {
public:
    zero_half_separator() = default;
    /// The integer rows of p (each finite side) under the global bounds lo, up (integer columns rounded).
    zero_half_separator(const lp::lp_problem& p, std::span<const double> lo, std::span<const double> up,
                        std::span<const char> is_int, zero_half_settings settings = {})
        : settings_(settings), lo_(lo.begin(), lo.end()), up_(up.begin(), up.end()), is_int_(is_int.begin(), is_int.end()) {
        zero_half_row r;
        lp::for_each_upper_side(p, lp::rows_of(p), [&](int, std::span<const int> cols, std::span<const double> vals, double rhs) {
            if (zero_half_detail::integral_row(cols, vals, rhs, lo, up, is_int, r)) rows_.push_back(r);
        });
    }

    bool empty() const { return rows_.empty(); }
    const std::vector<zero_half_row>& rows() const { return rows_; }

    /// The zero-half rows of a globally valid row  lower <= a'x <= upper  (a cut or lazy row of the LP): each
    /// finite side that is integral on integer columns, appended to `out`.
    void append_rows_of(const cut& c, std::vector<zero_half_row>& out) const {
        zero_half_row r;
        if (std::isfinite(c.upper) && zero_half_detail::integral_row(c.index, c.value, c.upper, lo_, up_, is_int_, r))
            out.push_back(r);
        if (std::isfinite(c.lower)) {
            std::vector<double> neg(c.value.begin(), c.value.end());
            for (double& v : neg) v = -v;
            if (zero_half_detail::integral_row(c.index, neg, -c.lower, lo_, up_, is_int_, r)) out.push_back(r);
        }
    }

    /// At most max_cuts zero-half cuts violated by x by more than settings.min_violation, most efficacious first,
    /// from the problem's rows and the globally valid `extra` rows (e.g. append_rows_of the LP's cuts).
    std::vector<cut> separate(std::span<const double> x, int max_cuts, std::span<const zero_half_row> extra = {}) const {
        using zero_half_detail::bitset;
        std::vector<cut> cuts;
        if ((rows_.empty() && extra.empty()) || max_cuts <= 0) return cuts;
        std::vector<const zero_half_row*> source;
        source.reserve(rows_.size() + extra.size());
        for (const zero_half_row& r : rows_) source.push_back(&r);
        for (const zero_half_row& r : extra) source.push_back(&r);
        const double max_weight = 1.0 - 2.0 * settings_.min_violation;
        const int n = static_cast<int>(lo_.size());

        // Columns: the nearer finite bound beta_j and the distance d_j to it; fractional ones get a bit index.
        std::vector<double> beta(n, 0.0), dist(n, 0.0);
        std::vector<int> bit(n, -1);
        std::vector<char> seen(n, 0);
        std::vector<int> frac_cols; // bit index -> column
        for (const zero_half_row* r : source)
            for (int j : r->col) {
                if (seen[j]) continue;
                seen[j] = 1;
                const double dl = x[j] - lo_[j], du = up_[j] - x[j];
                const bool lower = std::isfinite(dl) && (!std::isfinite(du) || dl <= du);
                if (!std::isfinite(dl) && !std::isfinite(du)) {
                    beta[j] = 0.0;
                    dist[j] = lp::inf; // never odd in a cut
                } else {
                    beta[j] = lower ? lo_[j] : up_[j];
                    dist[j] = std::max(0.0, lower ? dl : du);
                }
                if (dist[j] > settings_.at_bound) {
                    bit[j] = static_cast<int>(frac_cols.size());
                    frac_cols.push_back(j);
                }
            }
        const int nbits = static_cast<int>(frac_cols.size());

        // Reduced rows: slack under max_weight, the parity of each coefficient on the fractional columns and of
        // rhs - sum a_j beta_j (the right-hand side in y). Duplicates (same parities) keep the least slack.
        struct reduced {
            int source;
            double slack;
            bitset parity;
            bool odd_rhs;
        };
        std::vector<reduced> red;
        std::unordered_map<std::uint64_t, std::vector<int>> by_hash;
        for (int s = 0; s < static_cast<int>(source.size()); ++s) {
            const zero_half_row& r = *source[s];
            double act = 0.0;
            for (std::size_t k = 0; k < r.col.size(); ++k) act += static_cast<double>(r.coef[k]) * x[r.col[k]];
            const double slack = std::max(0.0, static_cast<double>(r.rhs) - act);
            if (!(slack < max_weight)) continue;
            bitset par(nbits);
            std::int64_t rhs_parity = r.rhs & 1;
            bool finite = true;
            for (std::size_t k = 0; k < r.col.size(); ++k) {
                const int j = r.col[k];
                if ((r.coef[k] & 1) == 0) continue;
                if (!std::isfinite(dist[j])) {
                    finite = false;
                    break;
                }
                rhs_parity ^= static_cast<std::int64_t>(std::llround(beta[j])) & 1;
                if (bit[j] >= 0) par.flip(bit[j]);
            }
            if (!finite) continue;
            const bool odd = rhs_parity != 0;
            const std::uint64_t h = par.hash() ^ (odd ? 0x9e3779b97f4a7c15ull : 0);
            auto& bucket = by_hash[h];
            bool duplicate = false;
            for (int t : bucket)
                if (red[t].odd_rhs == odd && red[t].parity == par) {
                    if (slack < red[t].slack) red[t] = {s, slack, par, odd};
                    duplicate = true;
                    break;
                }
            if (duplicate) continue;
            bucket.push_back(static_cast<int>(red.size()));
            red.push_back({s, slack, std::move(par), odd});
        }
        if (red.empty()) return cuts;
        if (static_cast<int>(red.size()) > settings_.max_rows) {
            std::stable_sort(red.begin(), red.end(), [](const reduced& a, const reduced& b) { return a.slack < b.slack; });
            red.resize(settings_.max_rows);
        }
        const int nred = static_cast<int>(red.size());

        // Elimination rows: a combination (bits over red), its parity over the fractional columns and rhs.
        struct combo {
            bitset members;
            bitset parity;
            bool odd_rhs;
            double slack; // of the members, each once
        };
        std::vector<combo> work;
        work.reserve(nred);
        for (int t = 0; t < nred; ++t) {
            bitset mem(nred);
            mem.flip(t);
            work.push_back({std::move(mem), red[t].parity, red[t].odd_rhs, red[t].slack});
        }
        std::unordered_set<std::uint64_t> tried, emitted;
        std::vector<double> score;
        auto weight = [&](const combo& c) {
            double w = c.slack;
            c.parity.for_each([&](int b) { w += dist[frac_cols[b]]; });
            return w;
        };
        auto consider = [&](const combo& c) {
            if (!c.odd_rhs || !(c.slack < max_weight) || !(weight(c) < max_weight)) return;
            if (!tried.insert(c.members.hash()).second) return;
            std::vector<const zero_half_row*> rows;
            c.members.for_each([&](int t) { rows.push_back(source[red[t].source]); });
            if (auto cu = cut_of(rows, x)) {
                if (!emitted.insert(cu->fingerprint()).second) return;
                score.push_back(cu->efficacy(x));
                cuts.push_back(std::move(*cu));
            }
        };
        for (const combo& c : work) consider(c);

        // Gaussian elimination mod 2, most fractional column first, pivot: least slack holding it.
        std::vector<int> order(nbits);
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return dist[frac_cols[a]] > dist[frac_cols[b]]; });
        std::vector<char> alive(nred, 1);
        for (int b : order) {
            int pivot = -1;
            for (int t = 0; t < nred; ++t)
                if (alive[t] && work[t].parity.test(b) && (pivot < 0 || work[t].slack < work[pivot].slack)) pivot = t;
            if (pivot < 0) continue;
            alive[pivot] = 0;
            const combo& p = work[pivot];
            for (int t = 0; t < nred; ++t) {
                if (!alive[t] || !work[t].parity.test(b)) continue;
                combo& c = work[t];
                double shared = 0.0; // slack of members in both: they leave the combination
                for (std::size_t k = 0; k < c.members.w.size(); ++k)
                    for (std::uint64_t v = c.members.w[k] & p.members.w[k]; v; v &= v - 1)
                        shared += red[k * 64 + std::countr_zero(v)].slack;
                c.members.xor_with(p.members);
                c.parity.xor_with(p.parity);
                c.odd_rhs = c.odd_rhs != p.odd_rhs;
                c.slack = std::max(0.0, c.slack + p.slack - 2.0 * shared);
                if (!(c.slack < max_weight) || c.members.none()) {
                    alive[t] = 0;
                    continue;
                }
                consider(c);
            }
        }

        if (static_cast<int>(cuts.size()) <= max_cuts) return cuts;
        std::vector<int> by_score(cuts.size());
        std::iota(by_score.begin(), by_score.end(), 0);
        std::stable_sort(by_score.begin(), by_score.end(), [&](int a, int b) { return score[a] > score[b]; });
        std::vector<cut> best;
        for (int t = 0; t < max_cuts; ++t) best.push_back(std::move(cuts[by_score[t]]));
        return best;
    }

    /// The cut of `rows` (each once): their sum, plus for each column with an odd coefficient the bound row
    /// of its nearer bound at x, halved and rounded down. Nothing unless every coefficient of the sum is
    /// even, its right-hand side odd, and x violates the cut by more than settings.min_violation.
    std::optional<cut> cut_of(std::span<const zero_half_row* const> rows, std::span<const double> x) const {
        std::unordered_map<int, std::int64_t> sum;
        std::int64_t rhs = 0;
        for (const zero_half_row* row : rows) {
            const zero_half_row& r = *row;
            for (std::size_t k = 0; k < r.col.size(); ++k) sum[r.col[k]] += r.coef[k];
            rhs += r.rhs;
        }
        for (auto& [j, a] : sum) {
            if ((a & 1) == 0) continue;
            const double dl = x[j] - lo_[j], du = up_[j] - x[j];
            const bool lower = std::isfinite(dl) && (!std::isfinite(du) || dl <= du);
            if (lower) { // - x_j <= - lo_j
                if (!std::isfinite(lo_[j])) return std::nullopt;
                a -= 1;
                rhs -= static_cast<std::int64_t>(std::llround(lo_[j]));
            } else { // x_j <= up_j
                if (!std::isfinite(up_[j])) return std::nullopt;
                a += 1;
                rhs += static_cast<std::int64_t>(std::llround(up_[j]));
            }
        }
        if ((rhs & 1) == 0) return std::nullopt;
        cut c;
        std::vector<int> cols;
        for (const auto& [j, a] : sum)
            if (a != 0) cols.push_back(j);
        std::sort(cols.begin(), cols.end());
        for (int j : cols) {
            c.index.push_back(j);
            c.value.push_back(static_cast<double>(sum[j] / 2)); // even: exact
        }
        c.upper = static_cast<double>((rhs - 1) / 2); // floor(rhs / 2): rhs - 1 is even
        if (c.index.empty() || c.violation(x) <= settings_.min_violation) return std::nullopt;
        return c;
    }

private:
    zero_half_settings settings_{};
    std::vector<zero_half_row> rows_;
    std::vector<double> lo_, up_;
    std::vector<char> is_int_;
};

} // namespace scanplan::mip::detail
