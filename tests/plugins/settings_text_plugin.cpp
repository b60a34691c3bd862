// atoll/settings.hpp with std::string members: a STRING parameter and a STRING entity
// parameter are declared, and the plugin's one is read back at init.
#include "atoll/settings.hpp"

#include <string>

namespace {

struct Text {
    std::string label;
};
struct Item {
    std::string file;
};

class SettingsText final : public atl::Plugin {
public:
    static atl::PluginInfo info() { return {PLUGIN_ID, "Settings text", 1, 0, 0, "Text settings read back."}; }
    explicit SettingsText(atl::Host &host)
        : Plugin(host), text_(host, {atl::setting(&Text::label, atl::string_param("label", "hello", "A label."))}),
          items_(host, "item", 4, "An item.",
                 {atl::setting(&Item::file, atl::string_param("file", "a.gltf", "A file."))}) {
        if (text_.get().label != "hello")
            throw atl::Error("settings_text: label reads '" + text_.get().label + "', not its default 'hello'");
    }

private:
    atl::Settings<Text> text_;
    atl::Entities<Item> items_;
};

} // namespace

ATOLL_PLUGIN(SettingsText)
