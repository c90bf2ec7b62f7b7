// Building footprints from OpenStreetMap XML: closed building ways and
// multipolygon relations, with line numbers in every message.
#pragma once

#include "detail/xml_reader.hpp"
#include "footprint_file.hpp"

#include <scanplan/core/error.hpp>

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

namespace scanplan::io {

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

} // namespace scanplan::io
