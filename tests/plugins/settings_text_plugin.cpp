// atoll/settings.hpp with std::string members: a STRING parameter and a STRING entity
// parameter are declared, the plugin's one is read back at init, and each frame logs both as
// the host has them then (after atoll-test-host's --add and --set).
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
        atl::PassSpec pass{"settings_text.log", {"scene.color"}, {"scene.color"}, ATOLL_PASS_NO_FRAMEBUFFER};
        host.add_pass(pass, [this](const atl::PassContext &) {
            std::string line = "label: " + text_.get().label;
            for (const auto &item : items_.get()) line += ", item " + item.name + ": " + item.value.file;
            this->host().info(line);
        });
    }

private:
    atl::Settings<Text> text_;
    atl::Entities<Item> items_;
};

} // namespace

ATOLL_PLUGIN(SettingsText)
