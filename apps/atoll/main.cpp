// atoll: the command-line host. Renders scenes headless, measures them (sweep, bench,
// stress) and inspects plugins. Exit status: 0 success, 1 failure, 2 a command-line mistake.
#include "commands/commands.hpp"

#include <cstdio>

int main(int argc, char **argv) {
    using namespace atl::cli;
    try {
        const Options o = parse_options(argc, argv);
        if (o.command == "render") return cmd_render(o);
        if (o.command == "sweep") return cmd_sweep(o);
        if (o.command == "bench") return cmd_bench(o);
        if (o.command == "stress") return cmd_stress(o);
        if (o.command == "plugins") return cmd_plugins(o);
        if (o.command == "check-plugin") return cmd_check_plugin(o);
        if (o.command == "help" || o.command == "--help" || o.command == "-h") {
            std::fputs(k_usage, stdout);
            return 0;
        }
        throw UsageError("unknown command '" + o.command + "'");
    } catch (const UsageError &e) {
        std::fprintf(stderr, "atoll: %s\n%s", e.what(), k_usage);
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "atoll: error: %s\n", e.what());
        return 1;
    }
}
