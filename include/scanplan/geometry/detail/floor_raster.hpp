// The floor raster of the floor faces (`observe_floor`): each range-limited
// visibility polygon V(p) as a bit mask of the cell centres it contains.
#pragma once

#include "../point.hpp"

#include <algorithm>
#include <bit>
#include <utility>
#include <cmath>
#include <cstdint>
#include <vector>

namespace scanplan::geometry::detail {

struct floor_mask {
    long row0 = 0, rows = 0;   ///< first row, number of rows
    long word0 = 0, words = 0; ///< first 64-bit column word, words per row
    std::vector<std::uint64_t> bits;
    long count = 0;            ///< number of cells set
};

class floor_raster {
public:
    floor_raster() = default;
    floor_raster(double minx, double miny, double cell) : minx_(minx), miny_(miny), cell_(cell) {}

    double cell() const { return cell_; }
    point centre(long col, long row) const { return {minx_ + (col + 0.5) * cell_, miny_ + (row + 0.5) * cell_}; }

    /// The x-spans of V(p) within the annulus dmin <= |x - p| <= dmax on the
    /// horizontal line y = yc (appended to out, sorted).
    static void row_spans(const ring& vis, point p, double dmin, double dmax, double yc, std::vector<double>& xs,
                          std::vector<double>& out) {
        const double dy = yc - p.y;
        if (std::abs(dy) > dmax) return;
        xs.clear();
        for (std::size_t i = 0, n = vis.size(); i < n; ++i) {
            const point a = vis[i], b = vis[(i + 1) % n];
            if ((a.y <= yc) != (b.y <= yc)) xs.push_back(a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y));
        }
        std::sort(xs.begin(), xs.end());
        const double hw = std::sqrt(dmax * dmax - dy * dy);
        const double hole = std::abs(dy) < dmin ? std::sqrt(dmin * dmin - dy * dy) : -1;
        auto put = [&](double s0, double s1) {
            if (s0 < s1) out.push_back(s0), out.push_back(s1);
        };
        for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
            const double s0 = std::max(xs[k], p.x - hw), s1 = std::min(xs[k + 1], p.x + hw);
            if (hole < 0) {
                put(s0, s1);
            } else {
                put(s0, std::min(s1, p.x - hole));
                put(std::max(s0, p.x + hole), s1);
            }
        }
    }

    /// Rows of the raster that V(p) within range can meet: [r0, r1].
    std::pair<long, long> row_range(const ring& vis, point p, double dmax) const {
        if (vis.size() < 3) return {0, -1};
        double y0 = vis[0].y, y1 = y0;
        for (const point& v : vis) y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
        y0 = std::max(y0, p.y - dmax), y1 = std::min(y1, p.y + dmax);
        return {static_cast<long>(std::ceil((y0 - miny_) / cell_ - 0.5)), static_cast<long>(std::floor((y1 - miny_) / cell_ - 0.5))};
    }

    /// Cells whose centre lies in the star-shaped polygon `vis` around p and
    /// within the annulus dmin <= |x - p| <= dmax.
    floor_mask rasterize(const ring& vis, point p, double dmin, double dmax) const {
        floor_mask m;
        if (vis.size() < 3) return m;
        const auto [r0, r1] = row_range(vis, p, dmax);
        double x0 = vis[0].x, x1 = x0;
        for (const point& v : vis) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
        x0 = std::max(x0, p.x - dmax), x1 = std::min(x1, p.x + dmax);
        const long c0 = static_cast<long>(std::ceil((x0 - minx_) / cell_ - 0.5)), c1 = static_cast<long>(std::floor((x1 - minx_) / cell_ - 0.5));
        if (r1 < r0 || c1 < c0) return m;
        m.row0 = r0, m.rows = r1 - r0 + 1;
        m.word0 = floor_div(c0, 64), m.words = floor_div(c1, 64) - m.word0 + 1;
        m.bits.assign(static_cast<std::size_t>(m.rows * m.words), 0);
        std::vector<double> xs, sp;
        for (long r = r0; r <= r1; ++r) {
            sp.clear();
            row_spans(vis, p, dmin, dmax, miny_ + (r + 0.5) * cell_, xs, sp);
            for (std::size_t k = 0; k + 1 < sp.size(); k += 2) fill(m, r, sp[k], sp[k + 1]);
        }
        for (auto w : m.bits) m.count += std::popcount(w);
        return m;
    }

    /// Number of cells set in both masks.
    static long common(const floor_mask& a, const floor_mask& b) {
        const long r0 = std::max(a.row0, b.row0), r1 = std::min(a.row0 + a.rows, b.row0 + b.rows);
        const long w0 = std::max(a.word0, b.word0), w1 = std::min(a.word0 + a.words, b.word0 + b.words);
        long n = 0;
        for (long r = r0; r < r1; ++r) {
            const std::uint64_t* pa = a.bits.data() + (r - a.row0) * a.words - a.word0;
            const std::uint64_t* pb = b.bits.data() + (r - b.row0) * b.words - b.word0;
            for (long w = w0; w < w1; ++w) n += std::popcount(pa[w] & pb[w]);
        }
        return n;
    }

    static bool test(const floor_mask& m, long col, long row) {
        const long w = floor_div(col, 64);
        if (row < m.row0 || row >= m.row0 + m.rows || w < m.word0 || w >= m.word0 + m.words) return false;
        return (m.bits[(row - m.row0) * m.words + (w - m.word0)] >> (col - w * 64)) & 1u;
    }

private:
    static long floor_div(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
    void fill(floor_mask& m, long r, double s0, double s1) const {
        if (!(s0 <= s1)) return;
        long c0 = static_cast<long>(std::ceil((s0 - minx_) / cell_ - 0.5));
        long c1 = static_cast<long>(std::floor((s1 - minx_) / cell_ - 0.5));
        c0 = std::max(c0, m.word0 * 64), c1 = std::min(c1, (m.word0 + m.words) * 64 - 1);
        std::uint64_t* row = m.bits.data() + (r - m.row0) * m.words;
        for (long c = c0; c <= c1; ++c) {
            const long w = floor_div(c, 64);
            row[w - m.word0] |= std::uint64_t{1} << (c - w * 64);
        }
    }
    double minx_ = 0, miny_ = 0, cell_ = 1;
};

} // namespace scanplan::geometry::detail
