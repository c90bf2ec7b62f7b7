// Building footprints from GeoJSON: Polygon and MultiPolygon features, in
// lon/lat or projected coordinates.
#pragma once

#include "footprint_file.hpp"
#include "scene.hpp" // detail::line_of, detail::string_member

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

} // namespace scanplan::io
