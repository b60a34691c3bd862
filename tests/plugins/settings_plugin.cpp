// atoll/settings.hpp's refusal: a member whose C++ type cannot hold its parameter's type fails
// the plugin's init, naming the parameter. SETTINGS_STRING: a std::string member bound to a
// STRING parameter is accepted, and reads back its default and what --set gives it.
#include "atoll/gl.hpp"
#include "atoll/settings.hpp"

#include <string>

namespace {

#ifdef SETTINGS_STRING
struct Named {
    float exposure;
    std::string label;
};

class SettingsString final : public atl::Plugin {
public:
    static atl::PluginInfo info() { return {PLUGIN_ID, "Settings string", 1, 0, 0, "Logs its string setting."}; }
    explicit SettingsString(atl::Host &host)
        : Plugin(host), named_(host, {atl::setting(&Named::exposure, atl::float_param("exposure", 1, 0, 2)),
                                      atl::setting(&Named::label, atl::string_param("label", "unset"))}) {
        host.info("label at init: " + named_.get().label);
        atl::PassSpec pass{"settings_string.log", {"scene.color"}, {"scene.color"}, ATOLL_PASS_NO_FRAMEBUFFER};
        host.add_pass(pass, [this](const atl::PassContext &) { this->host().info("label: " + named_.get().label); });
    }

private:
    atl::Settings<Named> named_;
};

#else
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

#endif

} // namespace

#ifdef SETTINGS_STRING
ATOLL_PLUGIN(SettingsString)
#else
ATOLL_PLUGIN(SettingsMismatch)
#endif
