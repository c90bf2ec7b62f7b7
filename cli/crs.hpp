// The CRS edge of the CLI (PROJ, in cli/crs.cpp only): --crs EPSG:N checked and written as the
// spec's GeoJSON crs member, and the transform from a scene's CRS to WGS 84 for GPX.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace scanplan::cli {

/// The spec's crs member for `value` of flag `flag` ("EPSG:N", or the URN
/// urn:ogc:def:crs:EPSG::N): {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::N"}},
/// after PROJ confirms EPSG:N exists and is a projected CRS. Throws
/// scanplan::invalid_argument("cli.usage") naming the flag and the problem otherwise.
nlohmann::json crs_member_from_flag(const std::string& flag, const std::string& value);

/// Empty when PROJ knows the CRS `name` (a URN or AUTH:CODE) and it is projected,
/// else the problem in words.
std::string check_projected_crs(const std::string& name);

/// Maps coordinates in the CRS named `name` to WGS 84 longitude/latitude in degrees.
class wgs84_transform {
public:
    /// Throws scanplan::invalid_argument("crs.transform") when PROJ has no transform.
    explicit wgs84_transform(const std::string& name);
    ~wgs84_transform();
    wgs84_transform(const wgs84_transform&) = delete;
    wgs84_transform& operator=(const wgs84_transform&) = delete;
    /// {longitude, latitude}; throws scanplan::invalid_argument("crs.transform") on failure.
    std::array<double, 2> operator()(double x, double y) const;

private:
    struct impl;
    std::unique_ptr<impl> impl_;
};

} // namespace scanplan::cli
