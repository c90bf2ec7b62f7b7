// libFuzzer target: the MPS reader (io::parse_mps, format detection) on arbitrary
// bytes. Only scanplan::error may come out; a parsed problem must validate and write.
#include <scanplan/io/mps.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    scanplan::lp::lp_problem p;
    try {
        p = scanplan::io::parse_mps(text, "fuzz.mps");
    } catch (const scanplan::error&) {
        return 0; // bad input, reported properly
    } catch (const std::exception& e) {
        std::fprintf(stderr, "escaped exception that is not a scanplan::error: %s\n", e.what());
        std::abort();
    }
    // What the reader accepts is a valid problem that the writer can write and read back.
    try {
        p.validate();
        std::ostringstream out;
        scanplan::io::write_mps(p, out);
        const auto back = scanplan::io::parse_mps(out.str(), "fuzz-roundtrip.mps");
        if (back.num_rows() != p.num_rows() || back.num_cols() != p.num_cols()) {
            std::fprintf(stderr, "write_mps/parse_mps round trip changed the shape\n");
            std::abort();
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "an accepted problem failed validate/write/re-read: %s\n", e.what());
        std::abort();
    }
    return 0;
}
