// start_tours: start-tour quality of iterated 2-opt + Or-opt against Chained Lin-Kernighan after the same wall time.
// Built by hand: g++ -std=c++20 -O2 -DNDEBUG -I include bench/tsp/start_tours.cpp -o /tmp/start_tours -lz; usage: start_tours SECONDS FILE.tsp...
#include <scanplan/graph/lin_kernighan.hpp>
#include <scanplan/io/tsplib.hpp>
#include <chrono>
#include <cstdio>
#include <string>
using namespace scanplan;
int main(int argc, char** argv) {
    const double secs = std::stod(argv[1]);
    for (int a = 2; a < argc; ++a) {
        const io::tsp_instance inst = io::read_tsplib(argv[a]);
        const int n = inst.dimension;
        std::vector<int> table(n * n);
        for (int i = 0; i < n; ++i) for (int j = 0; j < n; ++j) table[i * n + j] = inst.distance(i, j);
        auto d = [&](int i, int j) { return static_cast<double>(table[i * n + j]); };
        std::vector<int> best; double bl = 1e300;
        for (int s = 0; s < std::min(n, 5); ++s) {
            auto t = graph::nearest_neighbour_tour(n, d, (s * n) / std::min(n, 5));
            double l = graph::improve_tour(t, d);
            if (l < bl) bl = l, best = t;
        }
        for (int method = 0; method < 2; ++method)
            for (std::uint32_t seed : {0u, 1u}) {
                auto t = best;
                const auto t0 = std::chrono::steady_clock::now();
                auto stop = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= secs; };
                long kicks = 0;
                auto count = [&](const std::vector<int>&) { ++kicks; };
                double l = method == 0 ? graph::iterated_local_search(t, d, 100000000, seed, stop, 1.0, count)
                                       : graph::chained_lin_kernighan(t, d, 100000000, seed, stop, 1.0, count);
                const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                std::printf("%s %s seed %u len %.0f exact %lld kicks %ld time %.2f\n", inst.name.c_str(), method ? "CLK" : "ILS", seed, l,
                            inst.tour_length(t), kicks, el);
                std::fflush(stdout);
            }
    }
}
