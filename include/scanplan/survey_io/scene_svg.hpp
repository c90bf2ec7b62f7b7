// The scene drawing of `scanplan inspect --svg` (SVG): the geometry before planning,
// walls coloured by how many candidates observe them. CGAL-free.
#pragma once

#include <scanplan/geometry/scene_geometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <ostream>
#include <sstream>
#include <string>

namespace scanplan::io {

/// Draws an inspected scene (local metric frame, north up; one SVG unit a
/// metre): P, the dropped pieces, restricted areas, the candidates, fixed
/// points, and the walls coloured by how many candidates observe them
/// (yellow one, blue the most), uncoverable ones red.
inline void write_scene_svg(std::ostream& os, const geometry::scene_geometry& g) {
    double minx = 0, miny = 0, maxx = 1, maxy = 1;
    bool first = true;
    auto grow = [&](geometry::point p) {
        if (first) minx = maxx = p.x, miny = maxy = p.y, first = false;
        minx = std::min(minx, p.x), maxx = std::max(maxx, p.x), miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
    };
    for (const auto& p : g.region.outer) grow(p);
    for (const auto& d : g.dropped)
        for (const auto& p : d.outer) grow(p);
    const double w = maxx - minx, h = maxy - miny, margin = 0.02 * std::max(w, h);
    const double size = std::max(w, h) + 2 * margin;
    const double stroke = size / 400;
    std::ostringstream s;
    s.precision(10);
    auto X = [&](double x) { return x - minx + margin; };
    auto Y = [&](double y) { return maxy - y + margin; };
    auto ring_path = [&](const geometry::ring& r) {
        std::ostringstream o;
        o.precision(10);
        for (std::size_t k = 0; k < r.size(); ++k) o << (k ? " L" : "M") << X(r[k].x) << ' ' << Y(r[k].y);
        o << " Z ";
        return o.str();
    };
    auto poly_path = [&](const geometry::polygon& p) {
        std::string d = ring_path(p.outer);
        for (const auto& hole : p.holes) d += ring_path(hole);
        return d;
    };
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << w + 2 * margin << ' ' << h + 2 * margin
      << "\" width=\"1000\" height=\"" << 1000 * (h + 2 * margin) / (w + 2 * margin) << "\">\n";
    s << "<rect x=\"0\" y=\"0\" width=\"" << w + 2 * margin << "\" height=\"" << h + 2 * margin << "\" fill=\"#555\"/>\n";
    s << "<g id=\"P\"><path d=\"" << poly_path(g.region) << "\" fill=\"#f4f4f4\" fill-rule=\"evenodd\"/></g>\n";
    s << "<g id=\"dropped\">";
    for (const auto& d : g.dropped) s << "<path d=\"" << poly_path(d) << "\" fill=\"#ccc\" fill-rule=\"evenodd\"/>";
    s << "</g>\n<g id=\"restricted\">";
    for (const auto& r : g.restricted) s << "<path d=\"" << poly_path(r) << "\" fill=\"#f0a040\" fill-opacity=\"0.5\" fill-rule=\"evenodd\"/>";
    s << "</g>\n";
    std::size_t most = 1;
    for (const auto& seg : g.segments) most = std::max(most, seg.observers.size());
    auto colour = [&](std::size_t k) {
        const double f = most > 1 ? std::log(static_cast<double>(k)) / std::log(static_cast<double>(most)) : 1.0;
        const int hue = static_cast<int>(50 + 170 * f); // yellow (1 observer) .. blue (most)
        return "hsl(" + std::to_string(hue) + ",80%,40%)";
    };
    s << "<g id=\"walls\" stroke-linecap=\"round\">";
    for (const auto& wl : g.walls)
        if (!wl.observe)
            s << "<line x1=\"" << X(wl.a.x) << "\" y1=\"" << Y(wl.a.y) << "\" x2=\"" << X(wl.b.x) << "\" y2=\"" << Y(wl.b.y)
              << "\" stroke=\"#999\" stroke-width=\"" << stroke << "\"/>";
    for (const auto& seg : g.segments)
        s << "<line x1=\"" << X(seg.a.x) << "\" y1=\"" << Y(seg.a.y) << "\" x2=\"" << X(seg.b.x) << "\" y2=\"" << Y(seg.b.y)
          << "\" stroke=\"" << colour(seg.observers.size()) << "\" stroke-width=\"" << 2 * stroke << "\"><title>"
          << seg.observers.size() << " candidates</title></line>";
    for (const auto& seg : g.uncoverable)
        s << "<line x1=\"" << X(seg.a.x) << "\" y1=\"" << Y(seg.a.y) << "\" x2=\"" << X(seg.b.x) << "\" y2=\"" << Y(seg.b.y)
          << "\" stroke=\"#e00\" stroke-width=\"" << 3 * stroke << "\"><title>uncoverable</title></line>";
    for (const auto& [a, b] : g.dropped_walls)
        s << "<line x1=\"" << X(a.x) << "\" y1=\"" << Y(a.y) << "\" x2=\"" << X(b.x) << "\" y2=\"" << Y(b.y)
          << "\" stroke=\"#e00\" stroke-width=\"" << 3 * stroke << "\"><title>uncoverable (dropped piece)</title></line>";
    s << "</g>\n<g id=\"candidates\" fill=\"#1f5fbf\">";
    for (const auto& c : g.candidates) s << "<circle cx=\"" << X(c.x) << "\" cy=\"" << Y(c.y) << "\" r=\"" << 1.2 * stroke << "\"/>";
    s << "</g>\n<g id=\"fixed\" fill=\"#0a0\">";
    for (int f : g.fixed) s << "<circle cx=\"" << X(g.candidates[f].x) << "\" cy=\"" << Y(g.candidates[f].y) << "\" r=\"" << 3 * stroke << "\"/>";
    s << "</g>\n</svg>\n";
    os << s.str();
}


} // namespace scanplan::io
