// Scene reader (GeoJSON FeatureCollection, the spec's scene format): roles,
// observe flags, parameters, lon/lat projected to a local metric frame, validation.
#pragma once

#include "detail/local_projection.hpp"
#include "detail/ring_repair.hpp"

#include <scanplan/core/error.hpp>
#include <scanplan/geometry/scene_description.hpp>
#include <scanplan/geometry/scene_region.hpp>
#include <scanplan/scan/plan_options.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <optional>
#include <vector>

namespace scanplan::io {

/// Maps the scene's own coordinates to the local metric frame and back.
struct coordinate_frame {
    bool geographic = false;          ///< lon/lat input, projected
    nlohmann::json crs;               ///< the scene's GeoJSON 2008 "crs" member, unchanged (null: none)
    double origin_x = 0, origin_y = 0; ///< metric input: scene = local + origin
    detail::stereographic projection; ///< geographic input

    geometry::point to_local(double x, double y) const {
        if (!geographic) return {x - origin_x, y - origin_y};
        const auto [u, v] = projection.forward(x, y);
        return {u, v};
    }
    /// Back-projection: a local point in the scene's own coordinates (for plans).
    std::array<double, 2> to_scene(geometry::point p) const {
        if (!geographic) return {p.x + origin_x, p.y + origin_y};
        const auto [lon, lat] = projection.inverse(p.x, p.y);
        return {lon, lat};
    }
};

struct scene {
    std::string file;
    std::string name;
    geometry::scene_description description; ///< in the local metric frame
    /// The planning parameters of the file (parameters.redundancy, parameters.tour);
    /// every other member at its default.
    scan::plan_options planning;
    coordinate_frame frame;
    nlohmann::json parameters_json;           ///< the file's "parameters" member (or null)
    std::vector<std::string> warnings;        ///< repairs and ignored members
};

/// Largest coordinate magnitude a scene may hold (metres in a projected CRS,
/// or degrees): no CRS on Earth comes near it, and it keeps areas and the
/// candidate grid finite.
inline constexpr double max_scene_coordinate = 1e9;
/// Largest extent in degrees of a longitude/latitude scene (both directions).
inline constexpr double max_lonlat_span = 10;

namespace detail {

/// A SAX handler that only records where nlohmann's parser failed (for the
/// line of an error the DOM parser reports without a position: number overflow).
struct error_position_sax {
    std::size_t position = 0;
    bool failed = false;
    bool null() { return true; }
    bool boolean(bool) { return true; }
    bool number_integer(nlohmann::json::number_integer_t) { return true; }
    bool number_unsigned(nlohmann::json::number_unsigned_t) { return true; }
    bool number_float(nlohmann::json::number_float_t, const std::string&) { return true; }
    bool string(std::string&) { return true; }
    bool binary(nlohmann::json::binary_t&) { return true; }
    bool start_object(std::size_t) { return true; }
    bool key(std::string&) { return true; }
    bool end_object() { return true; }
    bool start_array(std::size_t) { return true; }
    bool end_array() { return true; }
    bool parse_error(std::size_t where, const std::string&, const nlohmann::json::exception&) {
        position = where, failed = true;
        return false;
    }
};

/// The string member `key` of `o`, or "" when it is missing or not a string.
inline std::string string_member(const nlohmann::json& o, const char* key) {
    if (!o.is_object()) return {};
    const auto it = o.find(key);
    return it != o.end() && it->is_string() ? it->get<std::string>() : std::string();
}

/// Does a CRS name (URN, EPSG:N, OGC CRS84) mean longitude/latitude (EPSG:4326, CRS84)?
inline bool crs_names_lonlat(const std::string& name) {
    std::string upper;
    for (char ch : name) upper += static_cast<char>(ch >= 'a' && ch <= 'z' ? ch - 32 : ch);
    auto ends_with = [&](const std::string& tail) {
        return upper.size() >= tail.size() && upper.compare(upper.size() - tail.size(), tail.size(), tail) == 0;
    };
    return ends_with("CRS84") || ends_with("CRS:84") || ends_with(":4326");
}

inline std::string type_of(const nlohmann::json& v) { return std::string("JSON ") + v.type_name(); }

inline std::size_t line_of(const std::string& text, std::size_t byte) {
    std::size_t line = 1;
    for (std::size_t k = 0; k < byte && k < text.size(); ++k) line += text[k] == '\n';
    return line;
}

class scene_parser {
public:
    scene_parser(const std::string& text, std::string file) : text_(text), file_(std::move(file)) {}

    scene run() {
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(text_);
        } catch (const nlohmann::json::parse_error& e) {
            throw parse_error("scene.json", file_, line_of(text_, e.byte), std::string("unreadable JSON: ") + e.what());
        } catch (const nlohmann::json::out_of_range& e) {
            error_position_sax where;
            nlohmann::json::sax_parse(text_, &where);
            throw parse_error("scene.non_finite", file_, where.failed ? line_of(text_, where.position) : 0,
                              std::string("a number does not fit a double: ") + e.what());
        } catch (const nlohmann::json::exception& e) {
            throw parse_error("scene.json", file_, 0, std::string("unreadable JSON: ") + e.what());
        }
        if (!j.is_object() || string_member(j, "type") != "FeatureCollection")
            fail("scene.not_feature_collection", "the top level must be a GeoJSON FeatureCollection");
        if (!j.contains("features") || !j["features"].is_array()) fail("scene.no_features", "member 'features' must be an array");
        scene s;
        s.file = file_;
        s.name = j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>() : std::string();
        s.description.name = s.name;
        const auto& features = j["features"];

        // Frame: lon/lat when asked for, or when every coordinate fits and the box is small.
        double minx = std::numeric_limits<double>::infinity(), miny = minx, maxx = -minx, maxy = -minx;
        bool all_lonlat = true, any = false;
        double bminx = minx, bminy = minx;
        for (std::size_t f = 0; f < features.size(); ++f) {
            const auto& ft = features[f];
            if (!ft.is_object() || !ft.contains("geometry") || !ft["geometry"].is_object())
                fail_feature(f, "scene.bad_feature", "not a GeoJSON Feature with a geometry");
            const bool is_boundary = ft.contains("properties") && string_member(ft["properties"], "role") == "boundary";
            visit_positions(f, ft["geometry"], [&](double x, double y) {
                minx = std::min(minx, x), maxx = std::max(maxx, x), miny = std::min(miny, y), maxy = std::max(maxy, y);
                if (!(std::abs(x) <= 180 && std::abs(y) <= 90)) all_lonlat = false;
                if (is_boundary) bminx = std::min(bminx, x), bminy = std::min(bminy, y);
                any = true;
            });
        }
        // The named CRS (spec: {"type": "name", "properties": {"name": ...}}), kept unchanged.
        std::optional<bool> crs_lonlat;
        if (j.contains("crs") && !j["crs"].is_null()) {
            const auto& c = j["crs"];
            if (!c.is_object() || string_member(c, "type") != "name" || !c.contains("properties") ||
                !c["properties"].is_object() || string_member(c["properties"], "name").empty())
                fail("scene.bad_crs", "member 'crs' must be {\"type\": \"name\", \"properties\": {\"name\": \"urn:ogc:def:crs:EPSG::N\"}}, got " +
                                          c.dump().substr(0, 80));
            s.frame.crs = c;
            crs_lonlat = crs_names_lonlat(string_member(c["properties"], "name"));
        }
        const bool degrees = j.contains("crs_units") && j["crs_units"] == "degrees";
        if (crs_lonlat && degrees != *crs_lonlat && j.contains("crs_units"))
            fail("scene.bad_crs", "member 'crs' names " + std::string(*crs_lonlat ? "longitude/latitude" : "a projected CRS") +
                                      " but crs_units is " + j["crs_units"].dump());
        if (crs_lonlat) s.frame.geographic = any && *crs_lonlat;
        else s.frame.geographic = any && (degrees || (all_lonlat && maxx - minx < 0.5 && maxy - miny < 0.5));
        if (s.frame.geographic) {
            // The local projection is meant for a site, not a continent (and breaks down far away).
            if (maxx - minx > max_lonlat_span || maxy - miny > max_lonlat_span)
                fail("scene.coordinate_range", "a longitude/latitude scene may span at most 10 degrees, this one spans " +
                                                   std::to_string(maxx - minx) + " x " + std::to_string(maxy - miny));
            s.frame.projection.lon0 = (minx + maxx) / 2;
            s.frame.projection.lat0 = (miny + maxy) / 2;
        } else if (std::isfinite(bminx)) {
            s.frame.origin_x = bminx, s.frame.origin_y = bminy;
        }

        // Parameters.
        if (j.contains("parameters")) {
            s.parameters_json = j["parameters"];
            read_parameters(j["parameters"], s.description.parameters, s.planning, s.warnings);
        }

        int boundaries = 0;
        for (std::size_t f = 0; f < features.size(); ++f) {
            const auto& ft = features[f];
            const nlohmann::json props = ft.contains("properties") && ft["properties"].is_object() ? ft["properties"] : nlohmann::json::object();
            if (!props.contains("role") || !props["role"].is_string())
                fail_feature(f, "scene.no_role", "properties.role is missing (boundary, obstacle, restricted or fixed)");
            const std::string role = props["role"];
            const auto& g = ft["geometry"];
            const std::string type = string_member(g, "type");
            auto observe = [&](bool fallback) {
                if (!props.contains("observe")) return fallback;
                if (!props["observe"].is_boolean()) fail_feature(f, "scene.bad_observe", "properties.observe must be true or false");
                return props["observe"].get<bool>();
            };
            if (role == "boundary") {
                if (type != "Polygon") fail_feature(f, "scene.bad_geometry", "a boundary must be a Polygon, got " + type);
                if (++boundaries > 1) fail_feature(f, "scene.multiple_boundaries", "a scene has exactly one boundary");
                auto polys = read_polygon(f, g["coordinates"], s, true);
                s.description.boundary = {polys.front(), observe(false), static_cast<int>(f)};
            } else if (role == "obstacle" || role == "restricted") {
                std::vector<geometry::polygon> polys;
                if (type == "Polygon") {
                    polys = read_polygon(f, g["coordinates"], s, false);
                } else if (type == "MultiPolygon") {
                    if (!g.contains("coordinates") || !g["coordinates"].is_array()) fail_feature(f, "scene.bad_coordinates", "coordinates must be an array");
                    for (const auto& pc : g["coordinates"]) {
                        auto more = read_polygon(f, pc, s, false);
                        polys.insert(polys.end(), more.begin(), more.end());
                    }
                } else {
                    fail_feature(f, "scene.bad_geometry", "an " + role + " must be a Polygon or MultiPolygon, got " + type);
                }
                const bool obs = role == "obstacle" ? observe(true) : false;
                for (auto& p : polys)
                    (role == "obstacle" ? s.description.obstacles : s.description.restricted).push_back({std::move(p), obs, static_cast<int>(f)});
            } else if (role == "fixed") {
                if (type != "Point") fail_feature(f, "scene.bad_geometry", "a fixed standpoint must be a Point, got " + type);
                const auto c = position(f, g["coordinates"], s);
                s.description.fixed.push_back(c);
                s.description.fixed_features.push_back(static_cast<int>(f));
            } else {
                fail_feature(f, "scene.unknown_role", "unknown role '" + role + "' (boundary, obstacle, restricted or fixed)");
            }
        }
        if (boundaries == 0) fail("scene.missing_boundary", "no feature with role 'boundary'");
        try {
            geometry::check_scene_layout(s.description);
        } catch (const scanplan::invalid_argument& e) {
            const std::string id = e.id(), what = e.what();
            const auto dot = id.rfind('.');
            fail("scene." + id.substr(dot + 1), what.substr(what.find("] ") + 2));
        }
        return s;
    }

private:
    [[noreturn]] void fail(const std::string& id, const std::string& reason) const { throw parse_error(id, file_, 0, reason); }
    [[noreturn]] void fail_feature(std::size_t f, const std::string& id, const std::string& reason) const {
        throw parse_error(id, file_, 0, "feature " + std::to_string(f) + ": " + reason);
    }

    template <class F>
    void visit_positions(std::size_t f, const nlohmann::json& g, F&& visit) const {
        if (!g.contains("coordinates")) fail_feature(f, "scene.bad_coordinates", "geometry has no coordinates");
        walk(f, g["coordinates"], visit, 0);
    }
    template <class F>
    void walk(std::size_t f, const nlohmann::json& c, F&& visit, int depth) const {
        // A MultiPolygon nests positions 4 deep; deeper input is nonsense (and would recurse).
        if (depth > 4) fail_feature(f, "scene.bad_coordinates", "coordinates nested deeper than a MultiPolygon's");
        if (!c.is_array())
            fail_feature(f, "scene.bad_coordinates", "coordinates must be arrays of numbers, got a " + type_of(c));
        if (!c.empty() && !c[0].is_array()) {
            const geometry::point p = checked_position(f, c);
            visit(p.x, p.y);
            return;
        }
        for (const auto& e : c) walk(f, e, visit, depth + 1);
    }

    /// A position [x, y, ...] with finite coordinates of sane magnitude (scene coordinates).
    geometry::point checked_position(std::size_t f, const nlohmann::json& c) const {
        if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number())
            fail_feature(f, "scene.bad_coordinates",
                         "a position needs two numbers, got " + (c.is_array() ? c.dump().substr(0, 60) : "a " + type_of(c)));
        const double x = c[0].get<double>(), y = c[1].get<double>();
        if (!std::isfinite(x) || !std::isfinite(y)) fail_feature(f, "scene.non_finite", "non-finite coordinate");
        if (std::abs(x) > max_scene_coordinate || std::abs(y) > max_scene_coordinate)
            fail_feature(f, "scene.coordinate_range",
                         "coordinate " + c.dump().substr(0, 60) + " exceeds 1e9 in magnitude (metres in a projected CRS)");
        return {x, y};
    }

    geometry::point position(std::size_t f, const nlohmann::json& c, const scene& s) const {
        const geometry::point p = checked_position(f, c);
        if (s.frame.geographic && !(std::abs(p.x) <= 180 && std::abs(p.y) <= 90))
            fail_feature(f, "scene.coordinate_range",
                         "position " + c.dump().substr(0, 60) + " is not a longitude/latitude in degrees");
        const geometry::point q = s.frame.to_local(p.x, p.y);
        if (!std::isfinite(q.x) || !std::isfinite(q.y))
            fail_feature(f, "scene.non_finite", "position " + c.dump().substr(0, 60) + " projects to a non-finite point");
        return q;
    }

    /// One GeoJSON polygon (outer ring, holes), repaired; may fall into several.
    std::vector<geometry::polygon> read_polygon(std::size_t f, const nlohmann::json& c, scene& s, bool single) const {
        if (!c.is_array() || c.empty()) fail_feature(f, "scene.bad_coordinates", "a Polygon needs at least its outer ring");
        std::vector<std::vector<geometry::ring>> rings; // per GeoJSON ring: its loops
        for (std::size_t k = 0; k < c.size(); ++k) {
            if (!c[k].is_array()) fail_feature(f, "scene.bad_coordinates", "a ring must be an array of positions");
            geometry::ring r;
            for (const auto& p : c[k]) r.push_back(position(f, p, s));
            const std::string where = "ring " + std::to_string(k) + (k == 0 ? " (outer)" : " (hole)");
            // GeoJSON (RFC 7946, 3.1.6): a linear ring is closed, its last position repeats the first.
            if (!r.empty() && !(r.front() == r.back()))
                fail_feature(f, "scene.invalid_ring", where + ": not closed (GeoJSON: the last position must repeat the first)");
            const auto rep = repair(r);
            if (!rep.error.empty()) fail_feature(f, "scene.invalid_ring", where + ": " + rep.error);
            for (const auto& note : rep.notes) s.warnings.push_back("feature " + std::to_string(f) + ", " + where + ": repaired: " + note);
            rings.push_back(rep.loops);
        }
        if (single && rings[0].size() != 1)
            fail_feature(f, "scene.invalid_ring", "ring 0 (outer): the boundary ring touches itself; no unambiguous repair");
        std::vector<geometry::polygon> out;
        for (const auto& loop : rings[0]) out.push_back({loop, {}});
        for (std::size_t k = 1; k < rings.size(); ++k)
            for (const auto& loop : rings[k]) {
                // The hole goes to the outer loop that contains its first vertex.
                bool placed = false;
                for (auto& p : out) {
                    if (geometry::to_exact(p.outer).bounded_side(geometry::to_exact(loop[0])) != CGAL::ON_UNBOUNDED_SIDE) {
                        p.holes.push_back(loop);
                        placed = true;
                        break;
                    }
                }
                if (!placed) fail_feature(f, "scene.invalid_ring", "ring " + std::to_string(k) + " (hole) lies outside the outer ring");
            }
        return out;
    }

    void read_parameters(const nlohmann::json& p, geometry::scene_parameters& par, scan::plan_options& planning,
                         std::vector<std::string>& warnings) const {
        if (!p.is_object()) fail("scene.bad_parameter", "member 'parameters' must be an object");
        auto num = [&](const char* key, double& v) {
            if (!p.contains(key)) return;
            if (!p[key].is_number()) fail("scene.bad_parameter", std::string("parameters.") + key + " must be a number");
            v = p[key].get<double>();
        };
        num("grid_size", par.grid_size);
        num("min_range", par.min_range);
        num("max_range", par.max_range);
        num("max_incidence_deg", par.max_incidence_deg);
        num("min_wall_overlap", par.min_wall_overlap);
        num("min_floor_overlap", par.min_floor_overlap);
        num("clearance", par.clearance);
        num("coverage_tolerance", par.coverage_tolerance);
        if (p.contains("redundancy")) {
            if (!p["redundancy"].is_number_integer()) fail("scene.bad_parameter", "parameters.redundancy must be an integer");
            planning.redundancy = p["redundancy"].get<int>();
            if (planning.redundancy < 1) fail("scene.bad_parameter", "parameters: redundancy must be at least 1");
        }
        if (p.contains("tour")) {
            if (!p["tour"].is_string()) fail("scene.bad_parameter", "parameters.tour must be \"closed\" or \"open\"");
            const std::string tour = p["tour"].get<std::string>();
            if (tour != "closed" && tour != "open")
                fail("scene.bad_parameter", "parameters: tour must be \"closed\" or \"open\", got \"" + tour + "\"");
            planning.closed_tour = tour == "closed";
        }
        if (p.contains("observe_floor")) {
            if (!p["observe_floor"].is_boolean()) fail("scene.bad_parameter", "parameters.observe_floor must be true or false");
            par.observe_floor = p["observe_floor"].get<bool>();
        }
        static const char* known[] = {"grid_size", "min_range", "max_range", "max_incidence_deg", "min_wall_overlap",
                                      "min_floor_overlap", "clearance", "redundancy", "tour", "observe_floor",
                                      "coverage_tolerance"};
        for (const auto& [k, v] : p.items()) {
            bool ok = false;
            for (const char* n : known) ok = ok || k == n;
            if (!ok) warnings.push_back("parameters." + k + " is not a known parameter (ignored)");
        }
        if (auto why = geometry::check(par); !why.empty()) fail("scene.bad_parameter", "parameters: " + why);
    }

    const std::string& text_;
    std::string file_;
};

} // namespace detail

/// Parses a scene from its text; `file` names it in error messages.
/// Throws scanplan::parse_error with ids "scene.*".
inline scene parse_scene(const std::string& text, const std::string& file = "<scene>") {
    return detail::scene_parser(text, file).run();
}

/// Reads a scene file. Throws scanplan::io_error when it cannot be read.
inline scene read_scene(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw io_error("scene.open", path, "cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_scene(ss.str(), path);
}

/// Every parameter in force, under the spec's JSON names: the geometry's and
/// the planning ones (redundancy, tour).
inline nlohmann::json parameters_json(const geometry::scene_parameters& p, const scan::plan_options& planning) {
    return {{"grid_size", p.grid_size}, {"min_range", p.min_range}, {"max_range", p.max_range},
            {"max_incidence_deg", p.max_incidence_deg}, {"min_wall_overlap", p.min_wall_overlap},
            {"min_floor_overlap", p.min_floor_overlap}, {"clearance", p.clearance}, {"redundancy", planning.redundancy},
            {"tour", planning.closed_tour ? "closed" : "open"}, {"observe_floor", p.observe_floor},
            {"coverage_tolerance", p.coverage_tolerance}};
}

} // namespace scanplan::io
