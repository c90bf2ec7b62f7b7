// Logging as a plain callback: the library never writes to stdout itself;
// the CLI installs a printer, library users their own sink.
#pragma once

#include <functional>
#include <string_view>

namespace scanplan {

enum class log_level { quiet = 0, info = 1, detail = 2 };

struct logger {
    std::function<void(std::string_view)> sink; ///< empty: log nothing
    log_level level = log_level::info;
    bool enabled(log_level l) const { return sink && static_cast<int>(l) <= static_cast<int>(level); }
    void operator()(log_level l, std::string_view line) const {
        if (enabled(l)) sink(line);
    }
};

} // namespace scanplan
