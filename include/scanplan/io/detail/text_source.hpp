// read_text_file: a whole file as one string, gunzipped on the fly when it is
// gzip-compressed (zlib detects the magic bytes; plain files pass through).
#pragma once

#include "../../core/error.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <string_view>

namespace scanplan::io::detail {

/// `s` in single quotes for an error message: control bytes (a NUL would cut
/// the message short) shown as \xNN, and text longer than `max` bytes cut with "...".
inline std::string quoted_for_message(std::string_view s, std::size_t max = 80) {
    std::string out = "'";
    const std::size_t n = s.size() > max ? max : s.size();
    for (std::size_t k = 0; k < n; ++k) {
        const auto c = static_cast<unsigned char>(s[k]);
        if (c < 0x20 || c == 0x7f) {
            static constexpr char hex[] = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    if (n < s.size()) out += "...";
    out += '\'';
    return out;
}

/// Bytes requested from zlib per read call, and its internal buffer size.
inline constexpr unsigned text_source_chunk = 1u << 20;

/// Reads the whole file at `path`. gzip data (also several concatenated
/// members) is decompressed; any other file is returned byte for byte.
/// Throws io_error "file.open_failed" when the file cannot be opened and
/// "file.read_failed" when reading fails or the gzip data is corrupt or cut short.
inline std::string read_text_file(const std::string& path) {
    errno = 0;
    gzFile in = gzopen(path.c_str(), "rb");
    if (in == nullptr)
        throw io_error("file.open_failed", path,
                       std::string("cannot open for reading: ").append(errno != 0 ? std::strerror(errno) : "out of memory"));
    gzbuffer(in, text_source_chunk);

    std::string text;
    std::string chunk(text_source_chunk, '\0');
    for (;;) {
        const int got = gzread(in, chunk.data(), text_source_chunk);
        if (got < 0) {
            int code = Z_OK;
            const char* message = gzerror(in, &code);
            std::string reason = code == Z_ERRNO ? std::strerror(errno) : message;
            gzclose(in);
            throw io_error("file.read_failed", path, std::string("read failed: ").append(reason));
        }
        if (got == 0) break;
        text.append(chunk.data(), static_cast<std::size_t>(got));
    }
    int code = Z_OK;
    const std::string message = gzerror(in, &code);
    const int closed = gzclose(in);
    // A gzip stream cut short reads as end of file; zlib reports it as Z_BUF_ERROR.
    if (code != Z_OK || closed == Z_BUF_ERROR)
        throw io_error("file.read_failed", path,
                       message.empty() ? std::string("corrupt or truncated gzip data")
                                       : std::string("corrupt or truncated gzip data: ").append(message));
    if (closed != Z_OK) throw io_error("file.read_failed", path, "closing the file failed");
    return text;
}

} // namespace scanplan::io::detail
