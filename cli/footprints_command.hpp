// `scanplan scene-from-footprints FOOTPRINTS -o SCENE`: building footprints
// (OpenStreetMap XML or GeoJSON) to a scene: merged obstacles in a margin box.
#pragma once

#include "args.hpp"
#include "crs.hpp"
#include "exit_codes.hpp"

#include <scanplan/survey_io/footprints.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace scanplan::cli {

inline const std::string footprints_usage =
    "usage: scanplan scene-from-footprints FOOTPRINTS.(osm|geojson) -o SCENE.geojson [flags]\n"
    "  Makes a scene from building footprints: OpenStreetMap XML (closed ways and\n"
    "  multipolygon relations tagged building=*) or GeoJSON (Polygon/MultiPolygon\n"
    "  features, lon/lat or projected metres). Touching or overlapping parts merge\n"
    "  into one obstacle; the boundary is their bounding box grown by the margin.\n"
    "  -o, --output FILE  the scene to write (required; written atomically)\n"
    "  --margin M         metres between the buildings and the boundary (default 10)\n"
    "  --select ID,...    keep only these buildings (source ids: way/123, relation/45\n"
    "                     or just 123; GeoJSON feature ids)\n"
    "  --bbox MINX,MINY,MAXX,MAXY\n"
    "                     keep only buildings whose bounding box meets this box (in the\n"
    "                     file's coordinates: lon/lat or metres); with --select, both apply\n"
    "  --coords auto|lonlat|metric\n"
    "                     GeoJSON coordinates (default auto: lon/lat when the crs says\n"
    "                     EPSG:4326/CRS84, or without crs when all fit [-180,180]x[-90,90])\n"
    "  --strict           a building that has to be rejected is an error\n"
    "  --keep-courtyards  keep the holes enclosed by buildings (default: filled in,\n"
    "                     they cannot be reached from outside)\n"
    "  --name NAME        the scene's name (default: the output file's stem)\n"
    "  --crs EPSG:N       the projected CRS of metric input (written as the scene's crs member,\n"
    "                     urn:ogc:def:crs:EPSG::N; default: the input's own crs member, if any)\n";

namespace detail {

inline std::vector<std::string> split_list(const std::string& s, const char* flag) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = s.find(',', start);
        std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        while (!item.empty() && item.front() == ' ') item.erase(item.begin());
        while (!item.empty() && item.back() == ' ') item.pop_back();
        if (item.empty()) throw args::usage(std::string("flag ").append(flag).append(" has an empty item in '").append(s).append("'"));
        out.push_back(item);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

} // namespace detail

inline int footprints_command(int argc, char** argv) {
    const auto started = std::chrono::steady_clock::now();
    args a(argc, argv, 2, {"-o", "--output", "--margin", "--select", "--bbox", "--coords", "--name", "--crs"}, {"--strict", "--keep-courtyards", "--help"});
    if (a.has("--help")) {
        std::cout << footprints_usage;
        return exit_ok;
    }
    if (a.positional().size() != 1)
        throw args::usage(std::string("scene-from-footprints needs exactly one footprint file\n").append(footprints_usage));
    const auto output = a.has("-o") ? a.get("-o") : a.get("--output");
    if (!output || output->empty()) throw args::usage(std::string("scene-from-footprints needs -o SCENE.geojson\n").append(footprints_usage));
    if (a.has("-o") && a.has("--output")) throw args::usage("give -o or --output, not both");

    io::footprint_options opt;
    opt.margin = a.number("--margin", opt.margin);
    if (opt.margin < 0) throw args::usage("flag --margin must be >= 0 metres, got '" + *a.get("--margin") + "'");
    if (auto s = a.get("--select")) opt.select = detail::split_list(*s, "--select");
    if (auto b = a.get("--bbox")) {
        const auto items = detail::split_list(*b, "--bbox");
        if (items.size() != 4) throw args::usage("flag --bbox expects MINX,MINY,MAXX,MAXY, got '" + *b + "'");
        std::array<double, 4> box{};
        for (std::size_t k = 0; k < 4; ++k)
            if (!io::detail::parse_real(items[k], box[k])) throw args::usage("flag --bbox expects four numbers, got '" + *b + "'");
        if (!(box[0] <= box[2] && box[1] <= box[3])) throw args::usage("flag --bbox needs minx <= maxx and miny <= maxy, got '" + *b + "'");
        opt.bbox = box;
    }
    io::footprint_coordinates coords = io::footprint_coordinates::automatic;
    if (auto c = a.get("--coords")) {
        if (*c == "lonlat") coords = io::footprint_coordinates::lonlat;
        else if (*c == "metric") coords = io::footprint_coordinates::metric;
        else if (*c != "auto") throw args::usage("flag --coords expects auto, lonlat or metric, got '" + *c + "'");
    }
    opt.strict = a.has("--strict");
    opt.keep_courtyards = a.has("--keep-courtyards");
    opt.name = a.has("--name") ? *a.get("--name") : std::filesystem::path(*output).stem().string();

    const std::string& input = a.positional()[0];
    const io::footprint_file file = io::read_footprints(input, coords);
    nlohmann::json crs_flag;
    if (auto c = a.get("--crs")) {
        if (file.geographic)
            throw args::usage("flag --crs names a projected CRS, but " + input + " is in longitude/latitude (the scene keeps lon/lat)");
        crs_flag = crs_member_from_flag("--crs", *c);
    }
    io::footprint_scene scene = io::build_footprint_scene(file, opt); // --strict: the first rejection is thrown
    if (!crs_flag.is_null()) scene.json["crs"] = crs_flag;
    for (const auto& w : scene.report.warnings) std::fprintf(stderr, "scanplan: warning: %s\n", w.c_str());
    io::write_footprint_scene(*output, scene.json);
    const auto& r = scene.report;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::string selected;
    if (r.selected != r.read) selected.append(" (").append(std::to_string(r.selected)).append(" selected)");
    std::printf("scene-from-footprints: %zu buildings read%s, %zu repaired, %zu rejected, merged into %zu obstacles; "
                "boundary %.1f x %.1f m (margin %g m); wrote %s in %.2f s\n",
                r.read, selected.c_str(), r.repaired, r.rejected, r.obstacles, r.width, r.height, opt.margin, output->c_str(),
                seconds);
    return exit_ok;
}

} // namespace scanplan::cli
