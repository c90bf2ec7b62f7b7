// Building footprints as read from a file (OpenStreetMap XML or GeoJSON),
// before they become a scene: the types both readers fill.
#pragma once

#include <scanplan/core/error.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <string>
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

} // namespace scanplan::io
