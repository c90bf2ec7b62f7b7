// Building footprints from OpenStreetMap XML or GeoJSON, and the scene made of
// them: repaired, merged obstacles in a boundary box grown by a margin.
#pragma once

#include "../io/detail/atomic_file.hpp"
#include "detail/local_projection.hpp"
#include "detail/ring_repair.hpp"
#include "../io/detail/text_source.hpp"
#include "geojson_footprints.hpp"
#include "osm_footprints.hpp"
#include "scene.hpp"

#include <scanplan/core/error.hpp>
#include <scanplan/geometry/footprints.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace scanplan::io {

/// Reads footprints from a file (gzip-compressed or not): OpenStreetMap XML when
/// its first non-blank byte is '<', GeoJSON otherwise. Throws io_error when it
/// cannot be read, parse_error when it is malformed.
inline footprint_file read_footprints(const std::string& path, footprint_coordinates coords = footprint_coordinates::automatic) {
    const std::string text = detail::read_text_file(path);
    std::size_t k = 0;
    if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
        static_cast<unsigned char>(text[2]) == 0xBF)
        k = 3; // UTF-8 byte order mark
    while (k < text.size() && (text[k] == ' ' || text[k] == '\t' || text[k] == '\n' || text[k] == '\r')) ++k;
    if (k >= text.size()) throw parse_error("footprints.empty", path, 0, "the file is empty");
    if (text[k] == '<') {
        if (coords == footprint_coordinates::metric)
            throw invalid_argument("footprints.bad_coordinates", path + ": OpenStreetMap coordinates are always longitude/latitude");
        return parse_osm_footprints(text, path); // the XML reader skips what precedes the first tag
    }
    return parse_geojson_footprints(text, path, coords);
}

// ---------------------------------------------------------------------------
// The scene.

struct footprint_options {
    double margin = 10; ///< [m] the boundary is the footprints' bounding box grown by this much
    std::vector<std::string> select; ///< source ids to keep ("way/123" or just "123"); empty: all
    std::optional<std::array<double, 4>> bbox; ///< keep footprints whose bounding box meets minx, miny, maxx, maxy (file coordinates)
    bool strict = false; ///< a building that has to be rejected is an error
    bool keep_courtyards = false; ///< keep holes enclosed by buildings (else they are filled in)
    std::string name;    ///< the scene's name (empty: none)
};

struct footprint_report {
    std::size_t read = 0;       ///< buildings in the file (usable or not)
    std::size_t selected = 0;   ///< of those, kept by the selection
    std::size_t repaired = 0;   ///< buildings with a repaired ring
    std::size_t reoriented = 0; ///< GeoJSON buildings with a ring the wrong way round (reversed)
    std::size_t rejected = 0;   ///< buildings left out (see `problems`)
    std::size_t merged_parts = 0; ///< buildings that went into the obstacles
    std::size_t obstacles = 0;
    std::size_t courtyards = 0; ///< holes filled in (or kept, with keep_courtyards)
    std::size_t skipped = 0;    ///< features that are not footprints
    double width = 0, height = 0; ///< boundary size [m]
    bool geographic = false;
    std::vector<footprint_problem> problems;
    std::vector<std::string> warnings; ///< repairs and rejections, one line each
};

struct footprint_scene {
    nlohmann::json json;           ///< the scene FeatureCollection
    footprint_report report;
};

namespace detail {

inline bool footprint_selected(const std::string& id, const std::set<std::string>& wanted) {
    if (wanted.count(id)) return true;
    const auto slash = id.rfind('/');
    return slash != std::string::npos && wanted.count(id.substr(slash + 1));
}

inline void position_box(const footprint& f, std::array<double, 4>& b) {
    auto add = [&](const position& p) {
        b[0] = std::min(b[0], p[0]), b[1] = std::min(b[1], p[1]), b[2] = std::max(b[2], p[0]), b[3] = std::max(b[3], p[1]);
    };
    for (const auto& poly : f.polygons)
        for (const auto& r : poly)
            for (const auto& p : r) add(p);
    for (const auto& r : f.inners)
        for (const auto& p : r) add(p);
}

inline std::array<double, 4> empty_box() {
    const double inf = std::numeric_limits<double>::infinity();
    return {inf, inf, -inf, -inf};
}

struct point_key_hash {
    std::size_t operator()(const geometry::point& p) const {
        const auto a = std::bit_cast<std::uint64_t>(p.x), b = std::bit_cast<std::uint64_t>(p.y);
        return static_cast<std::size_t>(a * 0x9E3779B97F4A7C15ull ^ (b + 0x7F4A7C159E3779B9ull + (a << 6) + (a >> 2)));
    }
};

} // namespace detail

/// The scene of the selected footprints: a boundary (their bounding box grown by
/// `margin` metres, observe false) and one obstacle per connected piece of their
/// union, with the source ids of its parts. Coordinates are the file's own
/// (lon/lat, with "crs_units": "degrees", or projected metres, keeping "crs").
/// Throws invalid_argument("footprints.*") for a nonsense request (negative
/// margin, empty selection, no usable building) and, when `strict`, the first
/// rejection as a parse_error.
inline footprint_scene build_footprint_scene(const footprint_file& in, const footprint_options& opt) {
    footprint_scene out;
    footprint_report& rep = out.report;
    rep.read = in.found();
    rep.skipped = in.skipped;
    rep.geographic = in.geographic;
    rep.warnings = in.warnings;
    if (!(opt.margin >= 0) || !std::isfinite(opt.margin))
        throw invalid_argument("footprints.bad_margin", "the margin must be a finite number of metres >= 0, got " + std::to_string(opt.margin));
    if (opt.bbox && !((*opt.bbox)[0] <= (*opt.bbox)[2] && (*opt.bbox)[1] <= (*opt.bbox)[3]))
        throw invalid_argument("footprints.bad_bbox", "the selection box needs minx <= maxx and miny <= maxy");
    if (rep.read == 0)
        throw invalid_argument("footprints.no_buildings",
                               in.file + ": no building found (" +
                                   (in.format == "osm" ? std::string("no way or multipolygon tagged building=*")
                                                       : std::string("no Polygon or MultiPolygon feature")) + ")");

    // Selection.
    const std::set<std::string> wanted(opt.select.begin(), opt.select.end());
    std::set<std::string> matched;
    std::vector<const footprint*> chosen;
    for (const auto& f : in.footprints) {
        if (!wanted.empty()) {
            if (!detail::footprint_selected(f.id, wanted)) continue;
            matched.insert(f.id);
        }
        if (opt.bbox) {
            auto b = detail::empty_box();
            detail::position_box(f, b);
            const auto& s = *opt.bbox;
            if (!(b[0] <= s[2] && s[0] <= b[2] && b[1] <= s[3] && s[1] <= b[3])) continue;
        }
        chosen.push_back(&f);
    }
    std::vector<footprint_problem> problems;
    for (const auto& p : in.rejected) {
        // Buildings rejected before their shape is known count when nothing is selected or their id is.
        if (!wanted.empty()) {
            if (!detail::footprint_selected(p.footprint, wanted)) continue;
            matched.insert(p.footprint);
        } else if (opt.bbox) {
            continue;
        }
        problems.push_back(p);
    }
    for (const auto& w : wanted) {
        bool hit = false;
        for (const auto& m : matched) hit = hit || detail::footprint_selected(m, {w});
        if (!hit) throw invalid_argument("footprints.unknown_id", in.file + ": --select: no building with id '" + w + "'");
    }
    rep.selected = chosen.size() + problems.size();
    if (rep.selected == 0)
        throw invalid_argument("footprints.empty_selection",
                               in.file + ": the selection keeps none of the " + std::to_string(rep.read) + " buildings");

    // Frame: lon/lat projected the way the scene reader will project the output,
    // centred on the bounding box of everything written (footprints and boundary).
    coordinate_frame frame;
    frame.geographic = in.geographic;
    auto lonlat_box = detail::empty_box();
    for (const footprint* f : chosen) detail::position_box(*f, lonlat_box);
    if (in.geographic && !chosen.empty()) {
        if (lonlat_box[2] - lonlat_box[0] > max_lonlat_span || lonlat_box[3] - lonlat_box[1] > max_lonlat_span)
            throw invalid_argument("footprints.coordinate_range",
                                   in.file + ": the selected buildings span more than 10 degrees of longitude/latitude (the local "
                                             "projection is for a site; if the coordinates are metres, say --coords metric)");
        frame.projection.lon0 = (lonlat_box[0] + lonlat_box[2]) / 2;
        frame.projection.lat0 = (lonlat_box[1] + lonlat_box[3]) / 2;
        for (int iteration = 0; iteration < 4; ++iteration) {
            auto local = detail::empty_box();
            for (const footprint* f : chosen)
                for (const auto& poly : f->polygons)
                    for (const auto& p : poly.empty() ? position_ring{} : poly[0]) {
                        const auto q = frame.to_local(p[0], p[1]);
                        local = {std::min(local[0], q.x), std::min(local[1], q.y), std::max(local[2], q.x), std::max(local[3], q.y)};
                    }
            auto all = lonlat_box;
            for (const auto& c : {geometry::point{local[0] - opt.margin, local[1] - opt.margin}, geometry::point{local[2] + opt.margin, local[1] - opt.margin},
                                  geometry::point{local[2] + opt.margin, local[3] + opt.margin}, geometry::point{local[0] - opt.margin, local[3] + opt.margin}}) {
                const auto s = frame.to_scene(c);
                all = {std::min(all[0], s[0]), std::min(all[1], s[1]), std::max(all[2], s[0]), std::max(all[3], s[1])};
            }
            frame.projection.lon0 = (all[0] + all[2]) / 2;
            frame.projection.lat0 = (all[1] + all[3]) / 2;
        }
    }

    // Rings: projected, closed if need be, repaired the scene reader's way.
    std::unordered_map<geometry::point, position, detail::point_key_hash> original; // local -> file coordinates
    std::vector<geometry::footprint_part> parts;
    std::vector<const footprint*> part_source;
    for (const footprint* f : chosen) {
        std::optional<footprint_problem> problem;
        std::vector<std::string> notes;
        bool reversed = false;
        auto fail = [&](const std::string& why) {
            if (!problem) problem = footprint_problem{f->id, "footprints.invalid_ring", f->line, f->id + ": " + why};
        };
        auto project = [&](const position_ring& r, const std::string& where) {
            geometry::ring out_ring;
            for (const auto& p : r) {
                const geometry::point q = frame.to_local(p[0], p[1]);
                if (!std::isfinite(q.x) || !std::isfinite(q.y)) {
                    fail(where + ": a position projects to a non-finite point");
                    return out_ring;
                }
                original.emplace(q, p);
                out_ring.push_back(q);
            }
            if (out_ring.size() >= 2 && !(out_ring.front() == out_ring.back())) {
                notes.push_back(where + ": not closed (closed it)");
                out_ring.push_back(out_ring.front());
            }
            return out_ring;
        };
        auto loops_of = [&](const geometry::ring& r, const std::string& where, bool outer) {
            const auto fixed = detail::repair(r);
            if (!fixed.error.empty()) {
                fail(where + ": " + fixed.error);
                return std::vector<geometry::ring>{};
            }
            for (const auto& note : fixed.notes) notes.push_back(where + ": " + note);
            if (f->oriented && fixed.notes.empty()) {
                const double a = geometry::signed_area(fixed.loops[0]);
                if ((outer && a < 0) || (!outer && a > 0)) reversed = true;
            }
            return fixed.loops;
        };
        geometry::footprint_part part;
        for (std::size_t k = 0; k < f->polygons.size() && !problem; ++k) {
            const auto& poly = f->polygons[k];
            geometry::footprint_polygon fp;
            const std::string pname = f->polygons.size() > 1 ? "polygon " + std::to_string(k) + ", " : std::string();
            for (std::size_t r = 0; r < poly.size() && !problem; ++r) {
                const std::string where = pname + "ring " + std::to_string(r) + (r == 0 ? " (outer)" : " (hole)");
                auto loops = loops_of(project(poly[r], where), where, r == 0);
                if (problem) break;
                if (r > 0) {
                    // A hole must lie in its outer ring (its first vertex inside or on it).
                    bool inside = false;
                    for (const auto& o : fp.outers)
                        inside = inside || geometry::to_exact(o).bounded_side(geometry::to_exact(loops[0][0])) != CGAL::ON_UNBOUNDED_SIDE;
                    if (!inside) fail(where + ": lies outside the outer ring");
                }
                (r == 0 ? fp.outers : fp.holes).insert((r == 0 ? fp.outers : fp.holes).end(), loops.begin(), loops.end());
            }
            part.polygons.push_back(std::move(fp));
        }
        for (std::size_t k = 0; k < f->inners.size() && !problem; ++k) {
            // OSM inner rings go to the smallest outer ring that contains them.
            const std::string where = "inner ring " + std::to_string(k);
            const auto loops = loops_of(project(f->inners[k], where), where, false);
            if (problem) break;
            for (const auto& loop : loops) {
                std::size_t best = part.polygons.size();
                double best_area = std::numeric_limits<double>::infinity();
                for (std::size_t p = 0; p < part.polygons.size(); ++p)
                    for (const auto& o : part.polygons[p].outers)
                        if (geometry::to_exact(o).bounded_side(geometry::to_exact(loop[0])) != CGAL::ON_UNBOUNDED_SIDE &&
                            std::abs(geometry::signed_area(o)) < best_area)
                            best = p, best_area = std::abs(geometry::signed_area(o));
                if (best == part.polygons.size()) {
                    fail(where + ": lies outside every outer ring");
                    break;
                }
                part.polygons[best].holes.push_back(loop);
            }
        }
        if (problem) {
            problems.push_back(*problem);
            continue;
        }
        if (!notes.empty()) {
            ++rep.repaired;
            for (const auto& n : notes)
                rep.warnings.push_back(std::string(in.file).append(": ").append(f->id).append(": repaired: ").append(n));
        }
        rep.reoriented += reversed;
        parts.push_back(std::move(part));
        part_source.push_back(f);
    }
    rep.rejected = problems.size();
    for (const auto& p : problems) rep.warnings.push_back(p.message(in.file).append(" (rejected)"));
    rep.problems = problems;
    if (opt.strict && !problems.empty()) problems.front().raise(in.file);
    if (parts.empty())
        throw invalid_argument("footprints.no_valid_buildings",
                               std::string(in.file).append(": every one of the ").append(std::to_string(rep.selected))
                                   .append(" selected buildings was rejected; the first: ").append(problems.front().reason));
    if (rep.reoriented > 0)
        rep.warnings.push_back(std::string(in.file).append(": ").append(std::to_string(rep.reoriented))
                                   .append(" buildings had a ring the wrong way round (RFC 7946: outer rings counter-clockwise): reversed"));

    // Merge, then the boundary box round the obstacles.
    const auto merged = geometry::merge_footprints(parts, !opt.keep_courtyards);
    double minx = std::numeric_limits<double>::infinity(), miny = minx, maxx = -minx, maxy = -minx;
    for (const auto& m : merged)
        for (const auto& p : m.shape.outer) minx = std::min(minx, p.x), maxx = std::max(maxx, p.x), miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
    if (merged.empty())
        throw invalid_argument("footprints.no_valid_buildings", in.file + ": the selected buildings have no area");
    rep.obstacles = merged.size();
    double filled = 0;
    for (const auto& mf : merged) {
        rep.merged_parts += mf.parts.size();
        rep.courtyards += opt.keep_courtyards ? mf.shape.holes.size() : mf.filled_holes;
        filled += mf.filled_area;
    }
    if (!opt.keep_courtyards && rep.courtyards > 0) {
        char area[32];
        std::snprintf(area, sizeof area, "%.1f", filled);
        rep.warnings.push_back(std::string(in.file).append(": ").append(std::to_string(rep.courtyards))
                                   .append(" courtyards enclosed by buildings filled in (").append(area)
                                   .append(" m^2; --keep-courtyards keeps them)"));
    }
    const double m = opt.margin;
    const geometry::ring box{{minx - m, miny - m}, {maxx + m, miny - m}, {maxx + m, maxy + m}, {minx - m, maxy + m}};
    rep.width = maxx - minx + 2 * m;
    rep.height = maxy - miny + 2 * m;

    auto to_file = [&](const geometry::point& p) {
        if (const auto it = original.find(p); it != original.end()) return nlohmann::json::array({it->second[0], it->second[1]});
        const auto s = frame.to_scene(p);
        return nlohmann::json::array({s[0], s[1]});
    };
    auto ring_json = [&](const geometry::ring& r) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& p : r) a.push_back(to_file(p));
        if (!r.empty()) a.push_back(to_file(r.front()));
        return a;
    };
    nlohmann::json features = nlohmann::json::array();
    features.push_back({{"type", "Feature"},
                        {"properties", {{"role", "boundary"}, {"observe", false}, {"margin", opt.margin}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", nlohmann::json::array({ring_json(box)})}}}});
    for (const auto& mf : merged) {
        nlohmann::json rings = nlohmann::json::array({ring_json(mf.shape.outer)});
        for (const auto& h : mf.shape.holes) rings.push_back(ring_json(h));
        nlohmann::json ids = nlohmann::json::array();
        for (std::size_t k : mf.parts) ids.push_back(part_source[k]->id);
        nlohmann::json props = {{"role", "obstacle"}, {"observe", true}, {"source_ids", ids}, {"parts", mf.parts.size()}};
        if (mf.parts.size() == 1) {
            // One building: keep its name and building type where it has them.
            const auto& sp = part_source[mf.parts[0]]->properties;
            for (const char* key : {"name", "building"})
                if (sp.contains(key) && sp[key].is_string()) props[key] = sp[key];
        }
        features.push_back({{"type", "Feature"}, {"properties", props},
                            {"geometry", {{"type", "Polygon"}, {"coordinates", rings}}}});
    }
    nlohmann::json& j = out.json;
    j["type"] = "FeatureCollection";
    if (!opt.name.empty()) j["name"] = opt.name;
    j["source"] = std::filesystem::path(in.file).filename().string();
    if (!in.attribution.is_null()) j["attribution"] = in.attribution;
    if (in.geographic) j["crs_units"] = "degrees";
    else if (!in.crs.is_null()) j["crs"] = in.crs;
    j["features"] = std::move(features);
    return out;
}

/// Writes the scene to `path` through `path.tmp` and an atomic rename (a reader
/// sees the old file or the whole new one). Throws io_error("footprints.write").
inline void write_footprint_scene(const std::string& path, const nlohmann::json& scene) {
    const std::string text = scene.dump() + "\n";
    detail::write_file_atomically(path, "footprints.write", [&](std::ostream& os) { os << text; });
}

} // namespace scanplan::io
