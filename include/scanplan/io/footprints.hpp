// Building footprints from OpenStreetMap XML or GeoJSON, and the scene made of
// them: repaired, merged obstacles in a boundary box grown by a margin.
#pragma once

#include "detail/atomic_file.hpp"
#include "detail/local_projection.hpp"
#include "detail/ring_repair.hpp"
#include "detail/text_source.hpp"
#include "detail/xml_reader.hpp"
#include "scene.hpp"

#include <scanplan/core/error.hpp>
#include <scanplan/geometry/footprints.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace scanplan::io {

/// A position in the file's own coordinates (lon/lat or projected metres).
using position = std::array<double, 2>;
using position_ring = std::vector<position>;

/// One building (OSM way or multipolygon relation, GeoJSON feature) as read.
struct footprint {
    std::string id;         ///< "way/123", "relation/45" (OSM), the GeoJSON feature's id, or "feature 7"
    std::size_t line = 0;   ///< its line in an OSM file (0: not known)
    std::vector<std::vector<position_ring>> polygons; ///< per polygon: outer ring, then its holes
    std::vector<position_ring> inners; ///< OSM relation: inner rings, not yet assigned to an outer ring
    bool oriented = false;  ///< GeoJSON: ring orientation is prescribed (RFC 7946: outer counter-clockwise)
    nlohmann::json properties = nlohmann::json::object(); ///< OSM tags or GeoJSON properties
};

/// A building that cannot be used, with a stable message id and the reason.
struct footprint_problem {
    std::string footprint;  ///< its id
    std::string id;         ///< message id, e.g. "footprints.invalid_ring"
    std::size_t line = 0;
    std::string reason;
    /// "[scanplan.parse_error.<id>] file[:line]: <footprint>: <reason>" (as a parse_error reads).
    std::string message(const std::string& file) const { return parse_error(id, file, line, reason).what(); }
    [[noreturn]] void raise(const std::string& file) const { throw parse_error(id, file, line, reason); }
};

/// How to read GeoJSON coordinates: decide from the file, or as told.
enum class footprint_coordinates { automatic, lonlat, metric };

struct footprint_file {
    std::string file;
    std::string format;      ///< "osm" or "geojson"
    bool geographic = false; ///< lon/lat degrees (else projected metres)
    nlohmann::json crs;      ///< the GeoJSON "crs" member (null when none)
    nlohmann::json attribution; ///< licence or attribution to carry into the scene (null when none)
    std::vector<footprint> footprints;
    std::vector<footprint_problem> rejected; ///< buildings found but unusable as read (open way, missing node)
    std::size_t skipped = 0;  ///< features or relations that are not footprints (not counted as buildings)
    std::vector<std::string> warnings;
    std::size_t found() const { return footprints.size() + rejected.size(); }
};

namespace detail {

inline bool parse_integer(const std::string& s, long long& v) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
}

inline bool parse_real(const std::string& s, double& v) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

inline bool is_building(const nlohmann::json& tags) {
    const auto it = tags.find("building");
    return it != tags.end() && it->is_string() && *it != "no";
}

/// Chains the node sequences of a multipolygon's member ways into closed rings
/// (ways may run either way round); nullopt when some chain does not close.
inline std::optional<std::vector<std::vector<long long>>> assemble_rings(std::vector<std::vector<long long>> open) {
    std::vector<std::vector<long long>> rings;
    for (auto it = open.begin(); it != open.end();) {
        if (it->size() >= 2 && it->front() == it->back()) {
            rings.push_back(std::move(*it));
            it = open.erase(it);
        } else {
            ++it;
        }
    }
    while (!open.empty()) {
        std::vector<long long> cur = std::move(open.back());
        open.pop_back();
        if (cur.empty()) continue;
        while (cur.size() < 2 || cur.front() != cur.back()) {
            bool found = false;
            for (auto it = open.begin(); it != open.end(); ++it) {
                if (it->empty()) continue;
                if (it->front() == cur.back()) {
                    cur.insert(cur.end(), it->begin() + 1, it->end());
                } else if (it->back() == cur.back()) {
                    cur.insert(cur.end(), it->rbegin() + 1, it->rend());
                } else {
                    continue;
                }
                open.erase(it);
                found = true;
                break;
            }
            if (!found) return std::nullopt;
        }
        rings.push_back(std::move(cur));
    }
    return rings;
}

} // namespace detail

/// Reads building footprints from OpenStreetMap XML: closed ways tagged
/// building=* (not "no") and multipolygon relations tagged building=*.
/// Throws parse_error("footprints.xml" / "footprints.not_osm" / "footprints.osm_bad_*")
/// for a malformed file; buildings that cannot be used go to `rejected`.
inline footprint_file parse_osm_footprints(const std::string& text, const std::string& file = "<osm>") {
    footprint_file out;
    out.file = file;
    out.format = "osm";
    out.geographic = true;
    out.attribution = "(c) OpenStreetMap contributors, ODbL 1.0";

    struct way_t {
        long long id = 0;
        std::size_t line = 0;
        std::vector<long long> nodes;
        nlohmann::json tags = nlohmann::json::object();
    };
    struct member_t {
        std::string type, role;
        long long ref = 0;
    };
    struct relation_t {
        long long id = 0;
        std::size_t line = 0;
        std::vector<member_t> members;
        nlohmann::json tags = nlohmann::json::object();
    };
    std::unordered_map<long long, position> nodes;
    std::vector<way_t> ways;
    std::vector<relation_t> relations;

    detail::xml_reader xml(text, file);
    auto root = xml.next();
    if (root.kind != detail::xml_event::start || root.name != "osm")
        throw parse_error("footprints.not_osm", file, root.line,
                          std::string("the root element is <").append(root.name).append(">, not <osm> (OpenStreetMap XML)"));
    auto id_of = [&](const detail::xml_event& e) {
        long long v = 0;
        const std::string* s = e.attribute("id");
        if (!s || !detail::parse_integer(*s, v))
            throw parse_error("footprints.osm_bad_id", file, e.line,
                              std::string("<").append(e.name).append("> needs an integer id, got ")
                                  .append(s ? detail::quoted_for_message(*s) : std::string("none")));
        return v;
    };
    auto deleted = [](const detail::xml_event& e) {
        const std::string* v = e.attribute("visible");
        const std::string* a = e.attribute("action");
        return (v && *v == "false") || (a && *a == "delete");
    };
    enum { none, in_way, in_relation } current = none;
    int depth = 1;
    for (;;) {
        const detail::xml_event e = xml.next();
        if (e.kind == detail::xml_event::done) break;
        if (e.kind == detail::xml_event::end) {
            if (--depth == 1) current = none;
            continue;
        }
        ++depth;
        if (depth == 2) {
            current = none;
            if (e.name == "node") {
                if (deleted(e)) continue;
                const long long id = id_of(e);
                const std::string* lat = e.attribute("lat");
                const std::string* lon = e.attribute("lon");
                double y = 0, x = 0;
                if (!lat || !lon || !detail::parse_real(*lat, y) || !detail::parse_real(*lon, x) || std::abs(y) > 90 ||
                    std::abs(x) > 180)
                    throw parse_error("footprints.osm_bad_node", file, e.line,
                                      std::string("node ").append(std::to_string(id)).append(
                                          " needs lat in [-90, 90] and lon in [-180, 180] (degrees)"));
                nodes[id] = {x, y};
            } else if (e.name == "way") {
                if (deleted(e)) continue;
                ways.push_back({id_of(e), e.line, {}, nlohmann::json::object()});
                current = in_way;
            } else if (e.name == "relation") {
                if (deleted(e)) continue;
                relations.push_back({id_of(e), e.line, {}, nlohmann::json::object()});
                current = in_relation;
            }
        } else if (depth == 3 && current != none) {
            nlohmann::json& tags = current == in_way ? ways.back().tags : relations.back().tags;
            if (e.name == "tag") {
                const std::string* k = e.attribute("k");
                const std::string* v = e.attribute("v");
                if (k && v) tags[*k] = *v;
            } else if (e.name == "nd" && current == in_way) {
                long long ref = 0;
                const std::string* r = e.attribute("ref");
                if (!r || !detail::parse_integer(*r, ref))
                    throw parse_error("footprints.osm_bad_id", file, e.line, "<nd> needs an integer ref");
                ways.back().nodes.push_back(ref);
            } else if (e.name == "member" && current == in_relation) {
                long long ref = 0;
                const std::string* r = e.attribute("ref");
                const std::string* t = e.attribute("type");
                const std::string* role = e.attribute("role");
                if (!r || !detail::parse_integer(*r, ref))
                    throw parse_error("footprints.osm_bad_id", file, e.line, "<member> needs an integer ref");
                relations.back().members.push_back({t ? *t : std::string(), role ? *role : std::string(), ref});
            }
        }
    }

    std::unordered_map<long long, std::size_t> way_index;
    for (std::size_t k = 0; k < ways.size(); ++k) way_index[ways[k].id] = k;
    auto is_multipolygon_building = [](const relation_t& r) {
        const auto t = r.tags.find("type");
        return t != r.tags.end() && *t == "multipolygon" && detail::is_building(r.tags);
    };
    std::set<long long> relation_members;
    for (const auto& r : relations)
        if (is_multipolygon_building(r))
            for (const auto& m : r.members)
                if (m.type == "way") relation_members.insert(m.ref);

    /// The node positions of a way, or the first node that is missing.
    auto positions = [&](const std::vector<long long>& refs, position_ring& ring) -> std::optional<long long> {
        ring.clear();
        for (long long n : refs) {
            const auto it = nodes.find(n);
            if (it == nodes.end()) return n;
            ring.push_back(it->second);
        }
        return std::nullopt;
    };
    auto properties = [](const nlohmann::json& tags, const std::string& id) {
        nlohmann::json p = tags;
        p["osm_id"] = id;
        return p;
    };
    for (const auto& w : ways) {
        if (!detail::is_building(w.tags)) continue;
        const std::string id = "way/" + std::to_string(w.id);
        const bool closed = w.nodes.size() >= 2 && w.nodes.front() == w.nodes.back();
        if (!closed && relation_members.count(w.id)) continue; // a piece of a multipolygon's ring
        if (w.nodes.size() < 2) {
            out.rejected.push_back({id, "footprints.open_way", w.line,
                                    id + (w.nodes.empty() ? ": the way has no nodes" : ": the way has a single node")});
            continue;
        }
        if (!closed) {
            out.rejected.push_back({id, "footprints.open_way", w.line,
                                    id + ": the way is not closed (first node " + std::to_string(w.nodes.front()) +
                                        ", last node " + std::to_string(w.nodes.back()) + "): a footprint must be a closed way"});
            continue;
        }
        footprint f;
        f.id = id;
        f.line = w.line;
        position_ring ring;
        if (const auto missing = positions(w.nodes, ring)) {
            out.rejected.push_back({id, "footprints.missing_node", w.line,
                                    id + ": node " + std::to_string(*missing) + " is not in the file (cut off by the extract?)"});
            continue;
        }
        f.polygons.push_back({std::move(ring)});
        f.properties = properties(w.tags, id);
        out.footprints.push_back(std::move(f));
    }
    for (const auto& r : relations) {
        if (!is_multipolygon_building(r)) {
            if (detail::is_building(r.tags)) ++out.skipped; // e.g. type=building: its parts are ways of their own
            continue;
        }
        const std::string id = "relation/" + std::to_string(r.id);
        std::vector<std::vector<long long>> outer, inner;
        std::optional<footprint_problem> problem;
        for (const auto& m : r.members) {
            if (m.type != "way") continue;
            const auto it = way_index.find(m.ref);
            if (it == way_index.end()) {
                problem = footprint_problem{id, "footprints.missing_member", r.line,
                                            id + ": member way " + std::to_string(m.ref) +
                                                " is not in the file (cut off by the extract?)"};
                break;
            }
            (m.role == "inner" ? inner : outer).push_back(ways[it->second].nodes);
        }
        if (!problem && outer.empty())
            problem = footprint_problem{id, "footprints.open_ring", r.line, id + ": the multipolygon has no outer member way"};
        std::optional<std::vector<std::vector<long long>>> outer_rings, inner_rings;
        if (!problem) {
            outer_rings = detail::assemble_rings(outer);
            inner_rings = detail::assemble_rings(inner);
            if (!outer_rings || !inner_rings)
                problem = footprint_problem{id, "footprints.open_ring", r.line,
                                            id + ": its " + (outer_rings ? "inner" : "outer") +
                                                " member ways do not join into closed rings"};
        }
        footprint f;
        f.id = id;
        f.line = r.line;
        auto convert = [&](const std::vector<std::vector<long long>>& rings, bool as_outer) {
            for (const auto& refs : rings) {
                position_ring ring;
                if (const auto missing = positions(refs, ring)) {
                    problem = footprint_problem{id, "footprints.missing_node", r.line,
                                                id + ": node " + std::to_string(*missing) +
                                                    " is not in the file (cut off by the extract?)"};
                    return;
                }
                if (as_outer) f.polygons.push_back({std::move(ring)});
                else f.inners.push_back(std::move(ring));
            }
        };
        if (!problem) convert(*outer_rings, true);
        if (!problem) convert(*inner_rings, false);
        if (problem) {
            out.rejected.push_back(*problem);
            continue;
        }
        f.properties = properties(r.tags, id);
        out.footprints.push_back(std::move(f));
    }
    return out;
}

namespace detail {

/// The feature's source id: its "id" member, or a usual id property, or "feature N".
inline std::string footprint_id(const nlohmann::json& ft, std::size_t index) {
    auto text = [](const nlohmann::json& v) -> std::string {
        if (v.is_string()) return v.get<std::string>();
        if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
        return {};
    };
    if (ft.contains("id")) {
        if (auto s = text(ft["id"]); !s.empty()) return s;
    }
    if (ft.contains("properties") && ft["properties"].is_object()) {
        const auto& p = ft["properties"];
        for (const char* key : {"id", "@id", "osm_id", "gml_id", "identificatie"})
            if (p.contains(key))
                if (auto s = text(p[key]); !s.empty()) return s;
    }
    return "feature " + std::to_string(index);
}

/// Does a GeoJSON "crs" member name longitude/latitude (EPSG:4326, CRS84)?
/// nullopt when there is no usable crs member.
inline std::optional<bool> crs_is_lonlat(const nlohmann::json& j) {
    if (!j.is_object() || !j.contains("crs")) return std::nullopt;
    const auto& c = j["crs"];
    std::string name;
    if (c.is_object() && c.contains("properties") && c["properties"].is_object()) name = string_member(c["properties"], "name");
    if (name.empty()) return std::nullopt;
    std::string upper;
    for (char ch : name) upper += static_cast<char>(ch >= 'a' && ch <= 'z' ? ch - 32 : ch);
    const bool lonlat = upper.find("CRS84") != std::string::npos || upper.find("CRS:84") != std::string::npos ||
                        (upper.find("4326") != std::string::npos && upper.find("EPSG") != std::string::npos);
    return lonlat;
}

} // namespace detail

/// Reads building footprints from GeoJSON: the Polygon and MultiPolygon features
/// of a FeatureCollection (or one Feature). Coordinates are lon/lat when the
/// "crs" member names EPSG:4326 or CRS84, or (no crs) when every position lies in
/// [-180, 180] x [-90, 90]; otherwise projected metres. `coords` overrides that.
/// Throws parse_error("footprints.*") for a malformed file.
inline footprint_file parse_geojson_footprints(const std::string& text, const std::string& file = "<geojson>",
                                               footprint_coordinates coords = footprint_coordinates::automatic) {
    footprint_file out;
    out.file = file;
    out.format = "geojson";
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw parse_error("footprints.json", file, detail::line_of(text, e.byte), std::string("unreadable JSON: ").append(e.what()));
    } catch (const nlohmann::json::exception& e) {
        throw parse_error("footprints.json", file, 0, std::string("unreadable JSON: ").append(e.what()));
    }
    const std::string type = detail::string_member(j, "type");
    std::vector<const nlohmann::json*> features;
    if (type == "FeatureCollection") {
        if (!j.contains("features") || !j["features"].is_array())
            throw parse_error("footprints.not_geojson", file, 0, "member 'features' must be an array");
        for (const auto& f : j["features"]) features.push_back(&f);
    } else if (type == "Feature") {
        features.push_back(&j);
    } else {
        throw parse_error("footprints.not_geojson", file, 0, "the top level must be a GeoJSON FeatureCollection or Feature");
    }
    if (j.contains("crs")) out.crs = j["crs"];
    for (const char* key : {"license", "licence", "attribution"})
        if (j.contains(key) && j[key].is_string()) {
            out.attribution = j[key];
            break;
        }

    std::size_t not_polygons = 0;
    std::set<std::string> other_types;
    for (std::size_t f = 0; f < features.size(); ++f) {
        const nlohmann::json& ft = *features[f];
        footprint fp;
        fp.id = detail::footprint_id(ft, f);
        fp.oriented = true;
        auto reject = [&](const std::string& id, const std::string& why) {
            out.rejected.push_back({fp.id, id, 0, std::string("feature ").append(std::to_string(f)).append(" (")
                                                      .append(fp.id).append("): ").append(why)});
        };
        if (!ft.is_object() || !ft.contains("geometry") || !ft["geometry"].is_object()) {
            ++not_polygons;
            other_types.insert("no geometry");
            continue;
        }
        const auto& g = ft["geometry"];
        const std::string gtype = detail::string_member(g, "type");
        if (gtype != "Polygon" && gtype != "MultiPolygon") {
            ++not_polygons;
            other_types.insert(gtype.empty() ? std::string("untyped") : gtype);
            continue;
        }
        if (ft.contains("properties") && ft["properties"].is_object()) fp.properties = ft["properties"];
        const auto& c = g.contains("coordinates") ? g["coordinates"] : nlohmann::json();
        std::string why;
        auto read_polygon = [&](const nlohmann::json& pc) {
            std::vector<position_ring> rings;
            if (!pc.is_array() || pc.empty()) {
                why = "a Polygon needs an array of rings, at least the outer one";
                return rings;
            }
            for (const auto& rc : pc) {
                position_ring r;
                if (!rc.is_array()) {
                    why = "a ring must be an array of positions";
                    return rings;
                }
                for (const auto& p : rc) {
                    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number()) {
                        why = "a position needs two numbers, got " + p.dump().substr(0, 60);
                        return rings;
                    }
                    const double x = p[0].get<double>(), y = p[1].get<double>();
                    if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > max_scene_coordinate ||
                        std::abs(y) > max_scene_coordinate) {
                        why = "coordinate " + p.dump().substr(0, 60) + " is not finite or exceeds 1e9 in magnitude";
                        return rings;
                    }
                    r.push_back({x, y});
                }
                rings.push_back(std::move(r));
            }
            return rings;
        };
        if (!c.is_array()) {
            reject("footprints.bad_coordinates", "geometry has no coordinates array");
            continue;
        }
        if (gtype == "Polygon") {
            fp.polygons.push_back(read_polygon(c));
        } else {
            for (const auto& pc : c) {
                fp.polygons.push_back(read_polygon(pc));
                if (!why.empty()) break;
            }
            if (fp.polygons.empty()) why = "a MultiPolygon with no polygon";
        }
        if (!why.empty()) {
            reject("footprints.bad_coordinates", why);
            continue;
        }
        out.footprints.push_back(std::move(fp));
    }
    if (not_polygons > 0) {
        std::string kinds;
        for (const auto& t : other_types) kinds.append(kinds.empty() ? "" : ", ").append(t);
        out.skipped = not_polygons;
        out.warnings.push_back(std::string(file).append(": ").append(std::to_string(not_polygons))
                                   .append(" features are not polygons (").append(kinds).append("): skipped"));
    }

    // Frame: as told, as the crs says, or lon/lat when every position could be one.
    bool all_lonlat = true;
    for (const auto& fp : out.footprints)
        for (const auto& poly : fp.polygons)
            for (const auto& r : poly)
                for (const auto& p : r) all_lonlat = all_lonlat && std::abs(p[0]) <= 180 && std::abs(p[1]) <= 90;
    if (coords == footprint_coordinates::lonlat) out.geographic = true;
    else if (coords == footprint_coordinates::metric) out.geographic = false;
    else if (const auto c = detail::crs_is_lonlat(j)) out.geographic = *c;
    else out.geographic = all_lonlat && !out.footprints.empty();
    if (out.geographic && !all_lonlat)
        throw parse_error("footprints.coordinate_range", file, 0,
                          "the coordinates are taken as longitude/latitude, but some lie outside [-180, 180] x [-90, 90]");
    return out;
}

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
