// Internal: writing a file through `path.tmp` and an atomic rename, so that a
// reader (or an interrupted run) never sees half a plan, drawing or scene.
#pragma once

#include "../../core/error.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <system_error>

namespace scanplan::io::detail {

/// Writes `path` through `path.tmp` and an atomic rename: a reader sees the old
/// file or the whole new one, never half of it (every file scanplan writes
/// goes through here). Throws io_error(open_id) when the file cannot be
/// created, io_error(write_id) when writing, closing or renaming fails.
inline void write_file_atomically(const std::string& path, const std::string& open_id, const std::string& write_id,
                                  const std::function<void(std::ostream&)>& write) {
    const std::string tmp = path + ".tmp";
    auto fail_as = [&](const std::string& id, const std::string& why) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw io_error(id, path, why);
    };
    auto fail = [&](const std::string& why) { fail_as(write_id, why); };
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) fail_as(open_id, std::string("cannot create ").append(tmp).append(": ").append(std::strerror(errno)));
        try {
            write(out);
        } catch (...) {
            out.close();
            std::error_code ignored;
            std::filesystem::remove(tmp, ignored);
            throw;
        }
        out.flush();
        if (!out) fail(std::string("write to ").append(tmp).append(" failed"));
        out.close();
        if (out.fail()) fail(std::string("closing ").append(tmp).append(" failed"));
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) fail(std::string("cannot rename ").append(tmp).append(": ").append(ec.message()));
}

/// The same with one error id for every failure.
inline void write_file_atomically(const std::string& path, const std::string& id,
                                  const std::function<void(std::ostream&)>& write) {
    write_file_atomically(path, id, id, write);
}

} // namespace scanplan::io::detail
