// One function per `atoll` command; each returns the process exit status.
#pragma once

#include "cli.hpp"

namespace atl::cli {

int cmd_render(const Options &o);
int cmd_plugins(const Options &o);
int cmd_check_plugin(const Options &o);
int cmd_sweep(const Options &o);
int cmd_bench(const Options &o);
int cmd_stress(const Options &o);
int cmd_compare(const Options &o);
int cmd_report(const Options &o);
int cmd_graph(const Options &o);

} // namespace atl::cli
