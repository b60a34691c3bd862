// atoll-viewer: the host in a window. Exit status: 0 success, 1 failure, 2 a command-line mistake.
#include "viewer.hpp"
#include "util/heap.hpp"

#include <cstdio>

int main(int argc, char **argv) {
    atl::heap::keep_freed_memory();
    using namespace atl::viewer;
    Options options;
    if (const auto status = parse_options(argc, argv, options)) return *status;
    try {
        Viewer viewer(std::move(options));
        return viewer.run();
    } catch (const UsageError &e) {
        return usage_error(e.what());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "atoll-viewer: error: %s\n", e.what());
        return 1;
    }
}
