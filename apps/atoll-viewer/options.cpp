#include "options.hpp"

#include <charconv>
#include <cstring>

namespace atl::viewer {

const char *const k_usage =
    "usage: atoll-viewer SCENE [options]\n"
    "  --set plugin.param=value   override a parameter (repeatable)\n"
    "  --disable PLUGIN           start with a plugin disabled (repeatable)\n"
    "  --plugin-dir DIR           search DIR for plugins first (repeatable)\n"
    "  --size WxH                 window size (default: the scene's output size)\n"
    "  --frames N                 render N frames, then exit (with --screenshot / --save)\n"
    "  --screenshot FILE.png      with --frames: write the last frame\n"
    "  --save                     with --frames: save the scene file after the last frame\n"
    "  --save-as FILE             save to FILE instead (implies --save)\n"
    "  --hide-gui                 draw the scene without panels (F1 toggles)\n"
    "  --quit-after-reloads N     exit after N hot reloads (tests)\n"
    "  --edit-field FIELD         open the text entry of a number field, plugin.param or\n"
    "                             plugin.kind[entity].param, as Ctrl+click does (tests type into it)\n"
    "  --camera-save path|pose    a camera taken off the scene's path: a save keeps the path\n"
    "                             (default) or writes the pose (the panel's checkbox)\n"
    "  --restore                  restore the unsaved edits a crashed run left (.SCENE.journal)\n"
    "  --report-items             print where each Copy button is drawn and when a text entry\n"
    "                             takes the keyboard (tests click and type)\n"
    "  --frame-delay MS           sleep MS after each frame, as on a slow machine (input tests)\n"
    "  --entity-action ACTION     after frame k, the k-th ACTION, as the entity panels do it (tests;\n"
    "                             repeatable): add plugin.kind, duplicate|delete plugin.kind[name],\n"
    "                             rename plugin.kind[name]=new, set plugin.kind[name].param=JSON\n"
    "  --repeat-entity-actions    run the actions over and over; report GL objects and entity memory\n"
    "keys: F1 panels, F5 reload scene, F12 screenshot, Ctrl+S save, Tab camera mode,\n"
    "      orbit: left-drag rotate, right-drag pan, wheel zoom; fly: WASD/QE, right-drag look\n";

namespace {
uint64_t number(const std::string &option, const std::string &text) {
    uint64_t n = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), n);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size())
        throw UsageError(option + " needs a non-negative integer, got '" + text + "'");
    return n;
}
} // namespace

Options parse_options(int argc, char **argv) {
    Options o;
    for (int k = 1; k < argc; ++k) {
        const std::string arg = argv[k];
        auto value = [&]() -> std::string {
            if (k + 1 >= argc) throw UsageError(arg + " needs a value");
            return argv[++k];
        };
        if (arg == "--set") o.sets.push_back(value());
        else if (arg == "--disable") o.disabled.push_back(value());
        else if (arg == "--plugin-dir") o.plugin_dirs.push_back(value());
        else if (arg == "--frames") o.frames = number(arg, value());
        else if (arg == "--screenshot") o.screenshot = value();
        else if (arg == "--save") o.save = true;
        else if (arg == "--save-as") {
            o.save_as = value();
            o.save = true;
        } else if (arg == "--hide-gui") o.hide_gui = true;
        else if (arg == "--entity-action") o.entity_actions.push_back(value());
        else if (arg == "--repeat-entity-actions") o.repeat_entity_actions = true;
        else if (arg == "--edit-field") o.edit_field = value();
        else if (arg == "--report-items") o.report_items = true;
        else if (arg == "--restore") o.restore = true;
        else if (arg == "--camera-save") {
            o.camera_save = value();
            if (o.camera_save != "path" && o.camera_save != "pose")
                throw UsageError("--camera-save takes path or pose, got '" + o.camera_save + "'");
        } else if (arg == "--frame-delay") o.frame_delay_ms = static_cast<uint32_t>(number(arg, value()));
        else if (arg == "--quit-after-reloads") o.quit_after_reloads = static_cast<uint32_t>(number(arg, value()));
        else if (arg == "--size") {
            const std::string v = value();
            const auto x = v.find('x');
            if (x == std::string::npos) throw UsageError("--size needs WxH, e.g. 640x360, got '" + v + "'");
            const uint64_t w = number("--size", v.substr(0, x)), h = number("--size", v.substr(x + 1));
            if (w == 0 || h == 0 || w > 16384 || h > 16384)
                throw UsageError("--size " + v + " is out of range (1..16384 each)");
            o.size = {{static_cast<uint32_t>(w), static_cast<uint32_t>(h)}};
        } else if (arg == "-h" || arg == "--help") throw UsageError("");
        else if (arg.starts_with("-")) throw UsageError("unknown option '" + arg + "'");
        else if (o.scene.empty()) o.scene = arg;
        else throw UsageError("one SCENE only; got '" + o.scene + "' and '" + arg + "'");
    }
    if (o.scene.empty()) throw UsageError("no SCENE file given");
    if (o.repeat_entity_actions && o.entity_actions.empty())
        throw UsageError("--repeat-entity-actions repeats the --entity-action list: give at least one");
    if ((!o.screenshot.empty() || o.save) && o.frames == 0 && o.quit_after_reloads == 0)
        throw UsageError("--screenshot and --save act after the last frame: give --frames N");
    return o;
}

} // namespace atl::viewer
