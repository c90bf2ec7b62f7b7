// libFuzzer target: the TSPLIB reader (io::parse_tsplib) on arbitrary bytes. Only
// scanplan::error may come out; a parsed instance must answer distances and tour lengths.
#include "fuzz_harness.hpp"

#include <scanplan/io/tsplib.hpp>

#include <algorithm>
#include <numeric>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return scanplan::fuzz::fuzz_one_input(
        data, size, [](std::string_view text) { return scanplan::io::parse_tsplib(text, "fuzz.tsp"); },
        [](const scanplan::io::tsp_instance& t) {
            const int n = std::min(t.dimension, 64);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j)
                    if (t.distance(i, j) != t.distance(j, i)) scanplan::fuzz::finding("asymmetric distance");
            if (t.dimension <= 100000) {
                std::vector<int> tour(static_cast<std::size_t>(t.dimension));
                std::iota(tour.begin(), tour.end(), 0);
                (void)t.tour_length(tour);
            }
        });
}
