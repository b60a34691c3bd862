// atoll-viewer: the host in a window. Exit status: 0 success, 1 failure, 2 a command-line mistake.
#include "viewer.hpp"
#include "util/heap.hpp"

#include <cstdio>

int main(int argc, char **argv) {
    atl::heap::keep_freed_memory();
    using namespace atl::viewer;
    try {
        Options options = parse_options(argc, argv);
        Viewer viewer(std::move(options));
        return viewer.run();
    } catch (const UsageError &e) {
        if (*e.what()) std::fprintf(stderr, "atoll-viewer: %s\n", e.what());
        std::fputs(k_usage, *e.what() ? stderr : stdout);
        return *e.what() ? 2 : 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "atoll-viewer: error: %s\n", e.what());
        return 1;
    }
}
