// libFuzzer target: the scene reader (io::parse_scene) on arbitrary bytes. Only
// scanplan::error may come out; any other exception, a crash or a sanitizer report is a finding.
#include "fuzz_harness.hpp"

#include <scanplan/survey_io/scene.hpp>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return scanplan::fuzz::fuzz_one_input(
        data, size, [](std::string_view text) { return scanplan::io::parse_scene(std::string(text), "fuzz.geojson"); },
        [](const scanplan::io::scene& s) {
            // A scene that reads must be usable: a frame that maps back and a boundary ring.
            if (s.description.boundary.shape.outer.size() < 3) scanplan::fuzz::finding("accepted a boundary with fewer than 3 vertices");
            for (const auto& p : s.description.boundary.shape.outer) (void)s.frame.to_scene(p);
        });
}
