// bench/geometry: seconds per scene and per stage of the geometry pipeline
// (polygon, candidates, visibility, segments, overlaps, routing) on the shipped scenes.
// --normals: the wall-normal registrability rule instead of the spec's overlap rule.
// --observe-floor: also the exact floor faces (seconds, faces, rows, strips, peak RSS so far).
#include <scanplan/geometry.hpp>
#include <scanplan/survey_io/scene.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    std::vector<std::string> files;
    unsigned threads = 0;
    bool normals = false, floor = false;
    for (int k = 1; k < argc; ++k) {
        if (std::strcmp(argv[k], "--threads") == 0 && k + 1 < argc) threads = static_cast<unsigned>(std::stoul(argv[++k]));
        else if (std::strcmp(argv[k], "--normals") == 0) normals = true;
        else if (std::strcmp(argv[k], "--observe-floor") == 0) floor = true;
        else files.emplace_back(argv[k]);
    }
    if (files.empty()) {
        for (const auto& e : std::filesystem::directory_iterator(SCANPLAN_SCENES))
            if (e.path().extension() == ".geojson") files.push_back(e.path().string());
        std::sort(files.begin(), files.end());
    }
    std::printf("%-16s %6s %7s %8s %8s %8s %8s %8s %8s %8s %8s %8s", "scene", "cands", "segms", "edges", "polygon", "grid",
                "visib", "segments", "overlaps", "registr", "routing", "total");
    if (floor) std::printf(" %8s %9s %8s %6s %8s", "floor", "faces", "rows", "strips", "peakMB");
    std::printf("\n");
    for (const auto& f : files) {
        try {
            auto s = scanplan::io::read_scene(f);
            if (floor) s.description.parameters.observe_floor = true;
            scanplan::geometry::geometry_options opt;
            opt.threads = threads;
            const auto g = normals ? scanplan::geometry::compute_scene_geometry(
                                         s.description, opt,
                                         scanplan::geometry::normal_distribution_metric::from(s.description.parameters))
                                   : scanplan::geometry::compute_scene_geometry(s.description, opt);
            const auto& t = g.seconds;
            std::printf("%-16s %6zu %7zu %8zu %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f",
                        std::filesystem::path(f).stem().string().c_str(), g.candidates.size(), g.segments.size(),
                        g.registrability.size(), t.polygon, t.candidates, t.visibility, t.segments, t.overlaps,
                        t.registrability, t.routing, t.total);
            if (floor) {
                rusage u{};
                getrusage(RUSAGE_SELF, &u);
                std::printf(" %8.2f %9zu %8zu %6zu %8ld", t.floor, g.floor_arrangement_faces, g.floor_faces.size(),
                            g.floor_strips, u.ru_maxrss / 1024);
            }
            std::printf("\n");
            std::fflush(stdout);
        } catch (const std::exception& e) {
            std::printf("%-16s error: %s\n", f.c_str(), e.what());
            return 1;
        }
    }
    return 0;
}
