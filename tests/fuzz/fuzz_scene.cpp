// libFuzzer target: the scene reader (io::parse_scene) on arbitrary bytes. Only
// scanplan::error may come out; any other exception, a crash or a sanitizer report is a finding.
#include <scanplan/io/scene.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const scanplan::io::scene s = scanplan::io::parse_scene(text, "fuzz.geojson");
        // A scene that reads must be usable: a frame that maps back and a boundary ring.
        if (s.description.boundary.shape.outer.size() < 3) {
            std::fprintf(stderr, "accepted a boundary with %zu vertices\n", s.description.boundary.shape.outer.size());
            std::abort();
        }
        for (const auto& p : s.description.boundary.shape.outer) (void)s.frame.to_scene(p);
    } catch (const scanplan::error&) {
        // bad input, reported properly
    } catch (const std::exception& e) {
        std::fprintf(stderr, "escaped exception that is not a scanplan::error: %s\n", e.what());
        std::abort();
    }
    return 0;
}
