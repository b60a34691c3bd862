#include "options.hpp"

#include "atoll/plugin.h"

#include "command_line.hpp"

#include <cstdio>

namespace atl::viewer {

int usage_error(const std::string &message) {
    std::fprintf(stderr, "atoll-viewer: %s\nRun 'atoll-viewer --help' for the options.\n", message.c_str());
    return 2;
}

std::optional<int> parse_options(int argc, char **argv, Options &o) {
    CLI::App app("Shows an Atoll scene in a window, with a panel per plugin; edits save back to the scene file.",
                 "atoll-viewer");
    app.set_help_flag("-h,--help", "print this help and exit");
    app.set_version_flag("--version", command_line::version("atoll-viewer"),
                         "print the version and the plugin ABI range, then exit");
    app.add_option("SCENE", o.scene, "the scene file (.json)")->required();
    app.add_option("--set", o.sets, "plugin.param=value or plugin.kind[entity].param=value; repeatable")
        ->type_name("ASSIGNMENT")
        ->allow_extra_args(false);
    app.add_option("--disable", o.disabled, "start with a plugin disabled; repeatable")
        ->type_name("PLUGIN")
        ->allow_extra_args(false);
    app.add_option("--plugin-dir", o.plugin_dirs, "search DIR for plugins first; repeatable")
        ->type_name("DIR")
        ->allow_extra_args(false);
    command_line::add_max_image_pixels(&app, [&o](uint64_t n) { o.max_image_pixels = n; });
    command_line::add_size(&app, "window size (default: the scene's output size)", [&o](unsigned w, unsigned h) {
        o.size = {{w, h}};
    });
    app.add_option("--frames", o.frames, "render N frames, then exit (with --screenshot / --save)")->type_name("N");
    app.add_option("--screenshot", o.screenshot, "with --frames: write the last frame")->type_name("FILE.png");
    app.add_flag("--save", o.save, "with --frames: save the scene file after the last frame");
    app.add_option("--save-as", o.save_as, "save to FILE instead (implies --save)")->type_name("FILE");
    app.add_flag("--hide-gui", o.hide_gui, "draw the scene without panels (F1 toggles)");
    app.add_option("--quit-after-reloads", o.quit_after_reloads, "exit after N hot reloads (tests)")->type_name("N");
    app.add_option("--edit-field", o.edit_field,
                   "open the text entry of a number field, plugin.param or plugin.kind[entity].param, as "
                   "Ctrl+click does (tests type into it)")
        ->type_name("FIELD");
    app.add_option("--camera-save", o.camera_save,
                   "a camera taken off the scene's path: a save keeps the path (default) or writes the pose "
                   "(the panel's checkbox)")
        ->check(CLI::IsMember({"path", "pose"}))
        ->type_name("path|pose");
    app.add_flag("--restore", o.restore, "restore the unsaved edits a crashed run left (.SCENE.journal)");
    app.add_flag("--report-items", o.report_items,
                 "print where each Copy button is drawn, when a text entry takes the keyboard and how the "
                 "fields' labels fit the panel (tests click, type and check the layout)");
    app.add_option("--frame-delay", o.frame_delay_ms, "sleep MS after each frame, as on a slow machine (input tests)")
        ->type_name("MS");
    app.add_option("--entity-action", o.entity_actions,
                   "after frame k, the k-th ACTION, as the entity panels do it (tests; repeatable): add "
                   "plugin.kind, duplicate|delete plugin.kind[name], rename plugin.kind[name]=new, set "
                   "plugin.kind[name].param=JSON")
        ->type_name("ACTION")
        ->allow_extra_args(false);
    app.add_flag("--repeat-entity-actions", o.repeat_entity_actions,
                 "run the actions over and over; report GL objects and entity memory");
    app.footer("keys: F1 panels, F5 reload scene, F12 screenshot, Ctrl+S save, Tab camera mode,\n"
               "      orbit: left-drag rotate, right-drag pan, wheel zoom; fly: WASD/QE, right-drag look");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp &e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion &e) {
        return app.exit(e);
    } catch (const CLI::ParseError &e) {
        return usage_error(e.what());
    }
    if (!o.save_as.empty()) o.save = true;
    if (o.repeat_entity_actions && o.entity_actions.empty())
        return usage_error("--repeat-entity-actions repeats the --entity-action list: give at least one");
    if ((!o.screenshot.empty() || o.save) && o.frames == 0 && o.quit_after_reloads == 0)
        return usage_error("--screenshot and --save act after the last frame: give --frames N");
    return std::nullopt;
}

} // namespace atl::viewer
