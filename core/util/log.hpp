// The host's log: one sink, replaceable (tests capture it; the viewer shows it in a window).
#pragma once

#include <functional>
#include <string>

namespace atl::log {

enum class Level { debug, info, warning, error };

using Sink = std::function<void(Level, const std::string &)>;

// Returns the previous sink. The default writes "atoll: level: message" to stderr and drops
// debug lines unless ATOLL_LOG=debug.
Sink set_sink(Sink sink);
void write(Level level, const std::string &message);
const char *level_name(Level level);

inline void info(const std::string &m) { write(Level::info, m); }
inline void warning(const std::string &m) { write(Level::warning, m); }
inline void error(const std::string &m) { write(Level::error, m); }

} // namespace atl::log
