// The shared body of the reader fuzz targets: parse arbitrary bytes, let only
// scanplan::error out, then check what the reader accepted; anything else aborts.
#pragma once

#include <scanplan/core/error.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

namespace scanplan::fuzz {

/// Reports a finding and aborts (libFuzzer saves the input).
[[noreturn]] inline void finding(const char* what, const char* detail = "") {
    std::fprintf(stderr, "%s%s\n", what, detail);
    std::abort();
}

/// parse(text) may throw scanplan::error (bad input, reported properly) and
/// nothing else; check(parsed) may throw nothing at all.
template <class Parse, class Check>
int fuzz_one_input(const std::uint8_t* data, std::size_t size, Parse parse, Check check) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    decltype(parse(text)) parsed;
    try {
        parsed = parse(text);
    } catch (const scanplan::error&) {
        return 0;
    } catch (const std::exception& e) {
        finding("escaped exception that is not a scanplan::error: ", e.what());
    }
    try {
        check(parsed);
    } catch (const std::exception& e) {
        finding("an accepted input failed the checks: ", e.what());
    }
    return 0;
}

} // namespace scanplan::fuzz
