// atoll/settings.hpp's refusal: a member whose C++ type cannot hold its parameter's type fails
// the plugin's init, naming the parameter.
#include "atoll/settings.hpp"

namespace {

struct Wrong {
    bool exposure; // a FLOAT parameter cannot land in a bool
};

class SettingsMismatch final : public atl::Plugin {
public:
    static atl::PluginInfo info() { return {PLUGIN_ID, "Settings mismatch", 1, 0, 0, "Refused at init."}; }
    explicit SettingsMismatch(atl::Host &host)
        : Plugin(host), wrong_(host, {atl::setting(&Wrong::exposure, atl::float_param("exposure", 1, 0, 2))}) {}

private:
    atl::Settings<Wrong> wrong_;
};

} // namespace

ATOLL_PLUGIN(SettingsMismatch)
