// libFuzzer target: the MPS reader (io::parse_mps, format detection) on arbitrary
// bytes. Only scanplan::error may come out; a parsed problem must validate and write.
#include "fuzz_harness.hpp"

#include <scanplan/io/mps.hpp>

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return scanplan::fuzz::fuzz_one_input(
        data, size, [](std::string_view text) { return scanplan::io::parse_mps(text, "fuzz.mps"); },
        [](const scanplan::lp::lp_problem& p) {
            // What the reader accepts is a valid problem that the writer can write and read back.
            p.validate();
            std::ostringstream out;
            scanplan::io::write_mps(p, out);
            const auto back = scanplan::io::parse_mps(out.str(), "fuzz-roundtrip.mps");
            if (back.num_rows() != p.num_rows() || back.num_cols() != p.num_cols())
                scanplan::fuzz::finding("write_mps/parse_mps round trip changed the shape");
        });
}
