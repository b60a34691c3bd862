// The viewer: one window, one host, the GUI around them, and what reloads them.
#pragma once

#include "camera_control.hpp"
#include "file_watch.hpp"
#include "input_queue.hpp"
#include "journal.hpp"
#include "options.hpp"
#include "panels.hpp"
#include "plugin_reload.hpp"
#include "presenter.hpp"

#include "gl/glfw_window.hpp"
#include "host/host.hpp"
#include "scene/scene_file.hpp"

#include <deque>
#include <memory>
#include <optional>
#include <string>

namespace atl::viewer {

class Viewer {
public:
    explicit Viewer(Options options); // opens the window and loads the scene; throws on failure
    ~Viewer();
    int run(); // the frame loop; returns the exit status

private:
    std::unique_ptr<host::Engine> make_host(const scene::Scene &scene, bool initial);
    void reload_scene();
    bool save(const std::string &path);
    scene::Json edited_document() const; // what a save would write
    void journal_edits();
    void restore(const scene::Json &document);
    void draw_left_over();
    bool screenshot(const std::string &path);
    void frame();
    void draw_gui();
    void draw_timing();
    void poll_reloads();
    void handle_keys(const FrameInput &input);
    void run_entity_action();
    void status(const std::string &text, bool error);

    Options options_;
    std::unique_ptr<gl::Window> window_;
    std::unique_ptr<InputQueue> input_;
    std::unique_ptr<Presenter> presenter_;
    scene::Scene scene_;
    std::unique_ptr<host::Engine> host_;
    PluginReloader reloader_;
    FileWatch scene_watch_;
    Journal journal_;
    std::optional<scene::Json> left_over_; // an earlier run's unsaved edits, until restored or discarded

    host::FrameStats stats_;
    std::string render_error_, gui_error_;
    std::string status_;
    bool status_is_error_ = false;
    std::deque<std::pair<bool, std::string>> log_; // (is error, line), newest last
    PanelState panels_;
    std::vector<EntityAction> entity_actions_; // --entity-action, parsed
    // What --repeat-entity-actions reports: what the host holds after each full round.
    struct Footprint {
        size_t gl_objects = 0;   // created by plugins and not deleted (Engine::gl_object_count)
        size_t entity_bytes = 0; // the entity store: vectors and strings, by capacity
    };
    Footprint first_round_, last_round_;
    uint64_t rounds_ = 0;

    CameraMode camera_mode_ = CameraMode::orbit;
    float fly_speed_ = 10.0f, render_scale_ = 1.0f;
    bool wireframe_ = false, paused_ = false, show_gui_ = true;
    bool keep_camera_path_ = true; // a camera taken off the scene's path: the save keeps the path
    bool want_screenshot_ = false, want_save_ = false, want_reload_ = false;
    uint64_t frame_ = 0;
    double time_ = 0, last_wall_ = 0, fps_ = 0, frame_dt_ = 0, last_journal_ = 0;
    uint32_t reloads_ = 0; // scene and plugin reloads, failed ones included
    bool screenshot_ok_ = false;
    uint32_t exit_countdown_ = 0; // frames left after the last reload --quit-after-reloads wants
};

} // namespace atl::viewer
