// libFuzzer target: the TSPLIB reader (io::parse_tsplib) on arbitrary bytes. Only
// scanplan::error may come out; a parsed instance must answer distances and tour lengths.
#include <scanplan/io/tsplib.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    scanplan::io::tsp_instance t;
    try {
        t = scanplan::io::parse_tsplib(text, "fuzz.tsp");
    } catch (const scanplan::error&) {
        return 0; // bad input, reported properly
    } catch (const std::exception& e) {
        std::fprintf(stderr, "escaped exception that is not a scanplan::error: %s\n", e.what());
        std::abort();
    }
    try {
        const int n = std::min(t.dimension, 64);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                if (t.distance(i, j) != t.distance(j, i)) {
                    std::fprintf(stderr, "asymmetric distance %d %d\n", i, j);
                    std::abort();
                }
        if (t.dimension <= 100000) {
            std::vector<int> tour(static_cast<std::size_t>(t.dimension));
            std::iota(tour.begin(), tour.end(), 0);
            (void)t.tour_length(tour);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "an accepted instance failed distance/tour_length: %s\n", e.what());
        std::abort();
    }
    return 0;
}
