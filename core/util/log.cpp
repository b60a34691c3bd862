#include "util/log.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace atl::log {
namespace {
std::mutex g_mutex;

void default_sink(Level level, const std::string &message) {
    static const bool debug = [] {
        const char *env = std::getenv("ATOLL_LOG");
        return env && std::strcmp(env, "debug") == 0;
    }();
    if (level == Level::debug && !debug) return;
    std::fprintf(stderr, "atoll: %s: %s\n", level_name(level), message.c_str());
}

Sink &sink() {
    static Sink s = default_sink;
    return s;
}
} // namespace

Sink set_sink(Sink s) {
    std::lock_guard lock(g_mutex);
    Sink previous = std::move(sink());
    sink() = s ? std::move(s) : Sink(default_sink);
    return previous;
}

void write(Level level, const std::string &message) {
    std::lock_guard lock(g_mutex);
    sink()(level, message);
}

const char *level_name(Level level) {
    switch (level) {
    case Level::debug: return "debug";
    case Level::info: return "info";
    case Level::warning: return "warning";
    case Level::error: return "error";
    }
    return "?";
}

} // namespace atl::log
