// atoll/settings.hpp's STRING binding: a std::string member is accepted, and get() reads its text
// back beside a FLOAT's; init fails naming both values otherwise.
#include "atoll/settings.hpp"

#include <string>

namespace {

struct Named {
    std::string file;
    float gain;
};

class SettingsText final : public atl::Plugin {
public:
    static atl::PluginInfo info() { return {PLUGIN_ID, "Settings text", 1, 0, 0, "A STRING setting read back."}; }
    explicit SettingsText(atl::Host &host)
        : Plugin(host), named_(host, {atl::setting(&Named::file, atl::string_param("file", "scene:sky.hdr", "A file.")),
                                      atl::setting(&Named::gain, atl::float_param("gain", 0.5, 0, 1))}) {
        const Named &n = named_.get();
        if (n.file != "scene:sky.hdr" || n.gain != 0.5f)
            throw atl::Error("settings_text: get() read file '" + n.file + "' and gain " + std::to_string(n.gain) +
                             ", not the defaults 'scene:sky.hdr' and 0.5");
    }

private:
    atl::Settings<Named> named_;
};

} // namespace

ATOLL_PLUGIN(SettingsText)
