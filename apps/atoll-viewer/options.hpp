// Command line of atoll-viewer.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace atl::viewer {

class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Options {
    std::string scene;
    std::vector<std::string> sets;                     // --set plugin.param=value, after the scene
    std::vector<std::string> disabled;                 // --disable plugin
    std::vector<std::string> plugin_dirs;              // --plugin-dir, searched first
    std::optional<uint64_t> max_image_pixels;          // HostOptions::image_limits
    std::optional<std::pair<uint32_t, uint32_t>> size; // window size; default: the scene's
    uint64_t frames = 0;                               // 0: run until the window closes; N: N frames, then exit
    std::string screenshot;                            // with --frames: the last frame, as the window shows it
    bool save = false;                                 // with --frames: save the scene after the last frame
    std::string save_as;                               // save to this file instead of the scene's own
    bool hide_gui = false;                             // the scene alone (golden images do not depend on fonts)
    std::string edit_field;                            // open this number field's text entry (tests type into it)
    std::string camera_save = "path"; // a camera taken off the scene's path: save the "path" or the "pose"
    bool restore = false;             // take an earlier run's unsaved edits without asking
    bool report_items = false;        // print where Copy buttons are, when an entry takes the keyboard
    uint32_t frame_delay_ms = 0;      // sleep after each frame: a slow machine, for input tests
    uint32_t quit_after_reloads = 0;  // exit a few frames after this many hot reloads (tests)
    // Tests press the entity panels' buttons through these: the k-th runs after frame k, as a
    // click would (panels.hpp, parse_entity_action, for the forms).
    std::vector<std::string> entity_actions;
    bool repeat_entity_actions = false; // start over after the last, and report GL objects and memory
};

// Fills `options`; a value when the program should exit with it: 0 after --help or --version,
// 2 after a mistake (printed, naming the argument).
std::optional<int> parse_options(int argc, char **argv, Options &options);
int usage_error(const std::string &message); // prints it with a pointer to --help; returns 2

} // namespace atl::viewer
