// Fixture for PluginIncludeCheckRefusesTheHost: a plugin that includes the host and another plugin.
#include "core/host/host.hpp"
#include "../other/other.hpp"
#include "atoll/plugin.hpp"
