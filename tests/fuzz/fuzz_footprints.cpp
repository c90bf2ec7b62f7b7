// libFuzzer target: the footprint readers (OSM XML when the input starts with '<',
// else GeoJSON) and the scene built from what they accept; only scanplan::error may come out.
#include "fuzz_harness.hpp"

#include <scanplan/survey_io/footprints.hpp>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return scanplan::fuzz::fuzz_one_input(
        data, size,
        [](std::string_view text) {
            const std::string s(text);
            return !s.empty() && s.front() == '<' ? scanplan::io::parse_osm_footprints(s, "fuzz.osm")
                                                  : scanplan::io::parse_geojson_footprints(s, "fuzz.geojson");
        },
        [](const scanplan::io::footprint_file& f) {
            try { // merging, repairs and the boundary may refuse (no building left): only as scanplan::error
                (void)scanplan::io::build_footprint_scene(f, {});
            } catch (const scanplan::error&) {
            }
        });
}
