// Plan drawing (SVG) in the style of the paper's figures: P and obstacles grey,
// restricted areas hatched, candidates, route, registration edges, numbered
// standpoints, uncoverable walls in red and a legend with the summary. CGAL-free.
#pragma once

#include "plan_writer.hpp"

#include <scanplan/core/status.hpp>
#include <scanplan/geometry/scene_geometry.hpp>
#include <scanplan/scan/plan.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace scanplan::io {

struct plan_svg_options {
    double width_px = 1000;  ///< width of the drawing (the legend adds to it)
    std::string title;       ///< first legend line (e.g. the scene name); empty: none
    bool candidates = true;  ///< draw the candidates
};

namespace detail {

inline std::string xml_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

inline std::string fixed_number(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

} // namespace detail

/// Draws the plan (local metric frame; north up).
inline void write_plan_svg(std::ostream& os, const scan::plan& p, const geometry::scene_geometry& g,
                           const plan_svg_options& opt = {}) {
    using geometry::point;
    const bool infeasible = p.status == termination::infeasible;
    // Extent: P, the dropped pieces and the candidates.
    double minx = 0, miny = 0, maxx = 1, maxy = 1;
    bool first = true;
    auto grow = [&](point q) {
        if (first) minx = maxx = q.x, miny = maxy = q.y, first = false;
        minx = std::min(minx, q.x), maxx = std::max(maxx, q.x), miny = std::min(miny, q.y), maxy = std::max(maxy, q.y);
    };
    for (const auto& q : g.region.outer) grow(q);
    for (const auto& d : g.dropped)
        for (const auto& q : d.outer) grow(q);
    for (const auto& q : g.candidates) grow(q);
    const double w = std::max(maxx - minx, 1e-9), h = std::max(maxy - miny, 1e-9);
    const double margin_px = 20, legend_px = 250;
    const double scale = (opt.width_px - 2 * margin_px) / std::max(w, h);
    const double draw_w = w * scale + 2 * margin_px, draw_h = h * scale + 2 * margin_px;
    const double total_w = draw_w + legend_px, total_h = std::max(draw_h, 330.0);
    auto X = [&](double x) { return detail::fixed_number((x - minx) * scale + margin_px, 2); };
    auto Y = [&](double y) { return detail::fixed_number((maxy - y) * scale + margin_px, 2); }; // y flipped: north up
    auto ring_path = [&](const geometry::ring& r) {
        std::string d;
        for (std::size_t k = 0; k < r.size(); ++k) d += detail::cat({k ? " L" : "M", X(r[k].x), " ", Y(r[k].y)});
        if (!r.empty()) d += " Z ";
        return d;
    };
    auto line = [&](point a, point b, const std::string& style) {
        return detail::cat({"<line x1=\"", X(a.x), "\" y1=\"", Y(a.y), "\" x2=\"", X(b.x), "\" y2=\"", Y(b.y), "\" ", style, "/>"});
    };

    os << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << detail::fixed_number(total_w, 2) << ' '
       << detail::fixed_number(total_h, 2) << "\" width=\"" << detail::fixed_number(total_w, 0) << "\" height=\""
       << detail::fixed_number(total_h, 0) << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
    os << "<defs><pattern id=\"hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\">"
          "<rect width=\"8\" height=\"8\" fill=\"#f6d0d0\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#d04040\" stroke-width=\"1.5\"/>"
          "</pattern></defs>\n";
    os << "<rect x=\"0\" y=\"0\" width=\"" << detail::fixed_number(total_w, 2) << "\" height=\"" << detail::fixed_number(total_h, 2)
       << "\" fill=\"white\"/>\n";

    // P (light grey) and its holes, the obstacles (grey).
    os << "<g id=\"P\"><path d=\"" << ring_path(g.region.outer) << "\" fill=\"#ececec\" stroke=\"none\"/></g>\n";
    os << "<g id=\"obstacles\">";
    for (const auto& hole : g.region.holes) os << "<path d=\"" << ring_path(hole) << "\" fill=\"#9e9e9e\"/>";
    os << "</g>\n<g id=\"dropped\">";
    for (const auto& d : g.dropped) {
        std::string path = ring_path(d.outer);
        for (const auto& hole : d.holes) path += ring_path(hole);
        os << "<path d=\"" << path << "\" fill=\"#d8d8d8\" fill-rule=\"evenodd\" stroke=\"#aaa\" stroke-dasharray=\"4 3\"/>";
    }
    os << "</g>\n<g id=\"restricted\">";
    for (const auto& r : g.restricted) {
        std::string path = ring_path(r.outer);
        for (const auto& hole : r.holes) path += ring_path(hole);
        os << "<path d=\"" << path << "\" fill=\"url(#hatch)\" fill-rule=\"evenodd\" stroke=\"#d04040\" stroke-width=\"1\"/>";
    }
    os << "</g>\n";

    // Walls: observed ones dark, the others thin grey; uncoverable parts red.
    os << "<g id=\"walls\" stroke-linecap=\"round\">";
    for (const auto& wl : g.walls)
        os << line(wl.a, wl.b, wl.observe ? "stroke=\"#333\" stroke-width=\"2\"" : "stroke=\"#888\" stroke-width=\"1\"");
    os << "</g>\n<g id=\"uncoverable\" stroke=\"#e00000\" stroke-width=\"4\" stroke-linecap=\"round\">";
    for (const auto& s : g.uncoverable) os << line(s.a, s.b, "");
    for (const auto& [a, b] : g.dropped_walls) os << line(a, b, "");
    os << "</g>\n";

    if (opt.candidates) {
        os << "<g id=\"candidates\" fill=\"#777\" fill-opacity=\"0.45\">";
        for (const auto& c : g.candidates) os << "<circle cx=\"" << X(c.x) << "\" cy=\"" << Y(c.y) << "\" r=\"1.5\"/>";
        os << "</g>\n";
    }

    if (infeasible) { // the walls the best registrability component misses
        const auto d = diagnose_infeasible(g);
        os << "<g id=\"conflict\" stroke=\"#ff8c00\" stroke-width=\"4\" stroke-dasharray=\"8 4\" stroke-linecap=\"round\">";
        for (int k : d.conflict_segments) os << line(g.segments[k].a, g.segments[k].b, "");
        os << "</g>\n";
        if (!d.conflict_floor_faces.empty()) { // floor faces it misses: one marker each
            os << "<g id=\"conflict-floor\" fill=\"#ff8c00\" fill-opacity=\"0.8\">";
            for (int k : d.conflict_floor_faces) {
                const geometry::point q = g.floor_faces[k].representative;
                os << "<circle cx=\"" << X(q.x) << "\" cy=\"" << Y(q.y) << "\" r=\"3\"/>";
            }
            os << "</g>\n";
        }
    } else {
        if (!p.standpoints.empty()) {
            std::string pts;
            for (const auto& q : detail::route_polyline(p, g)) pts += detail::cat({X(q.x), ",", Y(q.y), " "});
            os << "<g id=\"route\"><polyline points=\"" << pts
               << "\" fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"2.5\" stroke-linejoin=\"round\"/></g>\n";
        }
        os << "<g id=\"registration\" stroke=\"#2e8b3e\" stroke-width=\"2\" stroke-dasharray=\"6 4\">";
        for (const auto& l : p.registration)
            os << line(detail::position_of(p, g, l.a), detail::position_of(p, g, l.b), "");
        os << "</g>\n";
        os << "<g id=\"standpoints\" font-size=\"10\" text-anchor=\"middle\">";
        for (std::size_t k = 0; k < p.standpoints.size(); ++k) {
            const point q = detail::standpoint_position(p, g, k);
            os << "<g class=\"standpoint\"><circle cx=\"" << X(q.x) << "\" cy=\"" << Y(q.y)
               << "\" r=\"9\" fill=\"white\" stroke=\"#1f4e9c\" stroke-width=\"2\"/><text x=\"" << X(q.x) << "\" y=\""
               << detail::fixed_number((maxy - q.y) * scale + margin_px + 3.5, 2) << "\">" << k + 1 << "</text></g>";
        }
        os << "</g>\n";
    }

    // Legend: the summary, then a key of the symbols.
    const double lx = draw_w + 10, lw = legend_px - 20;
    std::vector<std::string> rows;
    if (!opt.title.empty()) rows.push_back(opt.title);
    rows.push_back(detail::cat({"method: ", scan::to_string(p.method)}));
    if (!p.stage.empty()) rows.push_back(detail::cat({"plan from stage: ", p.stage})); // auto: which stage found it
    if (infeasible) {
        rows.push_back("status: infeasible (no plan)");
        rows.push_back("conflict walls: dashed orange");
    } else {
        rows.push_back(detail::cat({"standpoints: ", std::to_string(p.standpoints.size())}));
        rows.push_back(detail::cat({"tour length: ", detail::fixed_number(p.tour_length, 1), " m", p.closed_tour ? "" : " (open)"}));
        if (p.refined)
            rows.push_back(detail::cat({"on the grid: ", detail::fixed_number(p.refined->tour_length_grid, 1), " m (refined)"}));
        rows.push_back(detail::cat({"optimal: ", p.optimal ? "yes" : "no"}));
        if (!p.optimal) rows.push_back(detail::cat({"status: ", to_string(p.status)}));
    }
    rows.push_back(detail::cat({"redundancy: ", std::to_string(p.redundancy)}));
    if (g.uncoverable_length > 0) rows.push_back(detail::cat({"uncoverable: ", detail::fixed_number(g.uncoverable_length, 1), " m"}));
    const double key_top = 20 + 18.0 * static_cast<double>(rows.size()) + 10;
    const double box_h = key_top + 6 * 20 + 10 - 10;
    os << "<g id=\"legend\" font-size=\"13\"><rect x=\"" << lx << "\" y=\"10\" width=\"" << lw << "\" height=\"" << box_h
       << "\" fill=\"white\" stroke=\"#444\" rx=\"4\"/>";
    for (std::size_t r = 0; r < rows.size(); ++r)
        os << "<text x=\"" << lx + 10 << "\" y=\"" << 30 + 18.0 * static_cast<double>(r) << "\""
           << (r == 0 && !opt.title.empty() ? " font-weight=\"bold\"" : "") << ">" << detail::xml_escape(rows[r]) << "</text>";
    double ky = key_top + 10;
    auto key = [&](const std::string& symbol, const std::string& label) {
        os << symbol << "<text x=\"" << lx + 45 << "\" y=\"" << ky + 4 << "\" font-size=\"12\">" << label << "</text>";
        ky += 20;
    };
    const std::string x0 = detail::fixed_number(lx + 10, 1), x1 = detail::fixed_number(lx + 35, 1), xm = detail::fixed_number(lx + 22.5, 1);
    auto yk = [&](double dy) { return detail::fixed_number(ky + dy, 1); };
    auto hline = [&](const char* style) {
        return detail::cat({"<line x1=\"", x0, "\" y1=\"", yk(0), "\" x2=\"", x1, "\" y2=\"", yk(0), "\" ", style, "/>"});
    };
    auto dot = [&](const char* r, const char* style) {
        return detail::cat({"<circle cx=\"", xm, "\" cy=\"", yk(0), "\" r=\"", r, "\" ", style, "/>"});
    };
    key(hline("stroke=\"#1f4e9c\" stroke-width=\"2.5\""), "route");
    key(hline("stroke=\"#2e8b3e\" stroke-width=\"2\" stroke-dasharray=\"6 4\""), "registration");
    key(dot("7", "fill=\"white\" stroke=\"#1f4e9c\" stroke-width=\"2\""), "standpoint (route order)");
    key(dot("1.5", "fill=\"#777\""), "candidate");
    key(hline("stroke=\"#e00000\" stroke-width=\"4\""), "uncoverable wall");
    key(detail::cat({"<rect x=\"", x0, "\" y=\"", yk(-6), "\" width=\"25\" height=\"12\" fill=\"url(#hatch)\" stroke=\"#d04040\"/>"}),
        "restricted area");
    os << "</g>\n</svg>\n";
}

/// write_plan_svg to `path` (via `path.tmp` and an atomic rename).
/// Throws scanplan::io_error("plan.svg") on failure; no partial file is left.
inline void write_plan_svg_file(const std::string& path, const scan::plan& p, const geometry::scene_geometry& g,
                                const plan_svg_options& opt = {}) {
    std::ostringstream s;
    write_plan_svg(s, p, g, opt);
    const std::string text = s.str();
    detail::write_file_atomically(path, "plan.svg", [&](std::ostream& os) { os << text; });
}

} // namespace scanplan::io
