// atoll: the command-line host. Renders scenes headless, measures them (sweep, bench,
// stress) and inspects plugins. Exit status: 0 success, 1 failure, 2 a command-line mistake.
#include "commands/commands.hpp"
#include "util/heap.hpp"

#include <cstdio>

int main(int argc, char **argv) {
    atl::heap::keep_freed_memory();
    using namespace atl::cli;
    Options o;
    if (const auto status = parse_command_line(argc, argv, o)) return *status;
    try {
        if (o.command == "render") return cmd_render(o);
        if (o.command == "sweep") return cmd_sweep(o);
        if (o.command == "bench") return cmd_bench(o);
        if (o.command == "stress") return cmd_stress(o);
        if (o.command == "plugins") return cmd_plugins(o);
        if (o.command == "compare") return cmd_compare(o);
        if (o.command == "report") return cmd_report(o);
        if (o.command == "graph") return cmd_graph(o);
        return cmd_check_plugin(o);
    } catch (const UsageError &e) {
        return usage_error(o.command, e.what());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "atoll: error: %s\n", e.what());
        return 1;
    }
}
