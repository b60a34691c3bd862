#include "viewer.hpp"

#include "gl/program_cache.hpp"
#include "host/camera.hpp"
#include "host/scene_state.hpp"
#include "scene/scene_save.hpp"
#include "util/log.hpp"

#include <glad/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

namespace atl::viewer {
namespace {

constexpr size_t k_log_lines = 200;

double wall_seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

size_t entity_store_bytes(const host::Engine &host) {
    size_t n = 0;
    for (const auto *p : host.plugins()) {
        for (const auto *kind : host.entity_kinds(p->id)) {
            n += kind->entities().capacity() * sizeof(params::Entity);
            for (const auto &e : kind->entities()) {
                n += e.name.capacity() + e.loaded_name.capacity() + e.values.values.capacity() * sizeof(atoll_value) +
                     e.values.texts.capacity() * sizeof(std::string);
                for (const auto &t : e.values.texts) n += t.capacity();
            }
        }
    }
    return n;
}

const ImVec4 k_red(1.0f, 0.45f, 0.4f, 1.0f), k_green(0.5f, 0.9f, 0.5f, 1.0f);

log::Sink g_previous_sink; // the viewer's sink forwards here (stderr by default)

} // namespace

Viewer::Viewer(Options options) : options_(std::move(options)), journal_(options_.scene) {
    scene_ = scene::load_scene_file(options_.scene);
    const auto [w, h] = options_.size.value_or(std::pair{scene_.width, scene_.height});
    window_ = gl::create_window("atoll-viewer: " + options_.scene, w, h, true);
    // Tests render as fast as they can; people get vsync.
    glfwSwapInterval(options_.frames || options_.quit_after_reloads ? 0 : 1);
    show_gui_ = !options_.hide_gui;
    keep_camera_path_ = options_.camera_save != "pose";
    panels_.open_typing = options_.edit_field;

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; // no imgui.ini dropped into the user's folder
    ImGui::StyleColorsDark();
    // The viewer owns the input callbacks and feeds ImGui from its queue each frame.
    input_ = std::make_unique<InputQueue>(static_cast<GLFWwindow *>(window_->native()));
    ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow *>(window_->native()), false);
    ImGui_ImplOpenGL3_Init("#version 450");
    presenter_ = std::make_unique<Presenter>();

    // Host messages (plugin logs, shader errors) also go to the window's log.
    g_previous_sink = log::set_sink([this](log::Level level, const std::string &line) {
        log_.emplace_back(level >= log::Level::warning, line);
        if (log_.size() > k_log_lines) log_.pop_front();
        if (g_previous_sink) g_previous_sink(level, line);
    });

    for (const auto &a : options_.entity_actions) entity_actions_.push_back(parse_entity_action(a));
    host_ = make_host(scene_, true);
    reloader_.track(*host_);
    left_over_ = journal_.left_over();
    if (options_.restore) {
        if (!left_over_)
            throw scene::SceneError("--restore: no unsaved edits to restore (" + journal_.path() + " is not there)");
        restore(*left_over_);
    }
    scene_watch_ = FileWatch({scene_.path});
    last_wall_ = wall_seconds();
    time_ = scene_.time;
    report_items(options_.report_items);

    // ImGui hides a window that sizes itself for its first frame (the panels fit their content):
    // one GUI frame laid out and dropped here, so the first frame shown has the panels.
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (show_gui_) draw_gui();
    ImGui::EndFrame();
}

Viewer::~Viewer() {
    host_.reset(); // plugins release their GL objects while the context is still current
    presenter_.reset();
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    input_.reset();
    log::set_sink(g_previous_sink);
    window_.reset();
}

std::unique_ptr<host::Engine> Viewer::make_host(const scene::Scene &scene, bool initial) {
    host::HostOptions o;
    for (const auto &d : options_.plugin_dirs) o.search.explicit_dirs.emplace_back(d);
    o.program_cache_dir = gl::default_program_cache_dir();
    o.keep_going = true; // an entity that cannot be drawn is shown failing; the rest renders
    if (options_.max_image_pixels) o.image_limits = image::ReadLimits::for_pixels(*options_.max_image_pixels);
    auto host = std::make_unique<host::Engine>(o);
    host->apply_scene(scene);
    if (initial) { // command-line overrides apply to the first load; a reload takes the file as it is
        for (const auto &s : options_.sets) host->apply_assignment(s);
        for (const auto &d : options_.disabled) host->set_enabled(d, false);
    }
    return host;
}

void Viewer::status(const std::string &text, bool error) {
    status_ = text;
    status_is_error_ = error;
    if (error) std::fprintf(stderr, "atoll-viewer: %s\n", text.c_str());
    else std::printf("atoll-viewer: %s\n", text.c_str());
    std::fflush(stdout);
}

void Viewer::reload_scene() {
    try {
        scene::Scene fresh = scene::load_scene_file(scene_.path);
        // The new host is built before the old one goes, so a scene that fails keeps the old.
        auto host = make_host(fresh, false);
        host_ = std::move(host);
        scene_ = std::move(fresh);
        reloader_.track(*host_);
        status("reloaded " + scene_.path, false);
    } catch (const std::exception &e) {
        status("reloading " + scene_.path + " failed; still showing the previous version: " + e.what(), true);
    }
    ++reloads_;
}

scene::Json Viewer::edited_document() const {
    scene::SceneState state = host::scene_state(*host_, scene_);
    // A plugin whose rebuild failed is not loaded, but its values and entities are not forgotten.
    for (const auto &[id, missing] : reloader_.missing()) {
        scene::PluginState ps{host::scene_name(scene_, id), missing.enabled, {}};
        for (const auto &[decl, value, text] : missing.values) ps.params.push_back({&decl, value, text});
        for (const auto &kind : missing.kinds) ps.kinds.push_back(host::kind_state(kind));
        state.plugins.push_back(std::move(ps));
    }
    // A camera taken off its path: the setting says whether the file keeps the path.
    if (keep_camera_path_ && !scene_.camera.path.empty() && host_->settings().camera.path.empty()) state.camera.reset();
    return scene::merge_state(scene_.document, state);
}

void Viewer::journal_edits() {
    if (left_over_) return; // the earlier run's edits stay until restored or discarded
    // Looked at five times a second (every frame in scripted runs, which step by frame).
    const double now = wall_seconds();
    if (!options_.frames && !options_.quit_after_reloads && now - last_journal_ < 0.2) return;
    last_journal_ = now;
    try {
        const scene::Json document = edited_document();
        if (document == scene_.document) {
            journal_.remove();
        } else if (journal_.record(document)) {
            std::printf("atoll-viewer: journaled unsaved edits to %s\n", journal_.path().c_str());
            std::fflush(stdout);
        }
    } catch (const std::exception &e) {
        status("cannot journal the unsaved edits: " + std::string(e.what()), true);
    }
}

void Viewer::restore(const scene::Json &document) {
    // The host takes the journaled edits; scene_ stays the file, so a save merges into its text.
    host_ = make_host(scene::parse_scene(scene::dump_scene(document), scene_.path), false);
    reloader_.track(*host_);
    left_over_.reset();
    status("restored the unsaved edits of an earlier run from " + journal_.path(), false);
}

void Viewer::draw_left_over() {
    ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x * 0.5f, 60), ImGuiCond_Always, ImVec2(0.5f, 0));
    ImGui::SetNextWindowSize(ImVec2(420, 0));
    if (ImGui::Begin("Unsaved edits", nullptr, ImGuiWindowFlags_NoCollapse)) {
        ImGui::TextWrapped("A run that did not end (a crash) left unsaved edits of this scene in %s.",
                           journal_.path().c_str());
        if (ImGui::Button("Restore them")) restore(*left_over_);
        ImGui::SameLine();
        if (ImGui::Button("Discard them")) {
            journal_.remove();
            left_over_.reset();
        }
    }
    ImGui::End();
}

bool Viewer::save(const std::string &path) {
    // A scene whose frame fails somewhere would not render in `atoll render`: not written.
    if (!stats_.failures.empty()) {
        const auto &f = stats_.failures.front();
        status("not saved: the scene would not render (pass '" + f.pass + "' fails: " + f.message +
                   "); fix or delete what it names, or disable " + f.plugin + ", then save",
               true);
        return false;
    }
    try {
        const scene::Json document = edited_document();
        // The file's own text, edited where the values changed (its layout stays).
        std::string original;
        if (FILE *f = std::fopen(scene_.path.c_str(), "rb")) {
            char buffer[65536];
            for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) original.append(buffer, n);
            std::fclose(f);
        }
        scene::write_scene_file(path, scene::save_text(original, scene_.document, document));
        std::error_code ec;
        if (std::filesystem::equivalent(path, scene_.path, ec)) {
            journal_.remove();
            scene_.document = document;
            scene_.camera = host_->settings().camera;
            // The next save finds renamed entities under the names just written.
            host::entities_saved(*host_);
            reloader_.entities_saved();
            scene_watch_.accept(); // our own write is not a change to reload
        }
        status("saved " + path, false);
        return true;
    } catch (const std::exception &e) {
        status(e.what(), true);
        return false;
    }
}

bool Viewer::screenshot(const std::string &path) {
    try {
        const auto [w, h] = window_->framebuffer_size();
        image::write_image(path, Presenter::read_window(w, h));
        status("wrote " + path, false);
        return true;
    } catch (const std::exception &e) {
        status("screenshot " + path + " failed: " + e.what(), true);
        return false;
    }
}

void Viewer::poll_reloads() {
    if (want_reload_ || scene_watch_.changed()) {
        want_reload_ = false;
        reload_scene();
    }
    for (const auto &e : reloader_.poll(*host_)) {
        status(e.text, !e.ok);
        ++reloads_;
    }
    if (options_.quit_after_reloads && reloads_ >= options_.quit_after_reloads && exit_countdown_ == 0)
        exit_countdown_ = 3; // a few frames with the new code before the screenshot
}

void Viewer::handle_keys(const FrameInput &input) {
    // A field being typed into keeps every key, shortcuts included.
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    for (const auto &[key, chord] : input.presses) {
        if (chord) {
            if (key == GLFW_KEY_S && input.ctrl()) want_save_ = true;
            continue;
        }
        switch (key) {
        case GLFW_KEY_F1: show_gui_ = !show_gui_; break;
        case GLFW_KEY_F5: want_reload_ = true; break;
        case GLFW_KEY_F12: want_screenshot_ = true; break;
        case GLFW_KEY_TAB:
            camera_mode_ = camera_mode_ == CameraMode::orbit ? CameraMode::fly : CameraMode::orbit;
            break;
        default: break;
        }
    }
}

void Viewer::run_entity_action() {
    if (entity_actions_.empty() || (frame_ >= entity_actions_.size() && !options_.repeat_entity_actions)) return;
    const size_t k = frame_ % entity_actions_.size();
    try {
        perform(*host_, entity_actions_[k]);
    } catch (const std::exception &e) {
        status("--entity-action '" + options_.entity_actions[k] + "' was refused: " + e.what(), true);
    }
    if (k + 1 < entity_actions_.size()) return;
    Footprint now;
    for (const auto *p : host_->plugins()) now.gl_objects += host_->gl_object_count(p->id);
    now.entity_bytes = entity_store_bytes(*host_);
    if (rounds_++ == 0) first_round_ = now;
    last_round_ = now;
}

void Viewer::draw_timing() {
    ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - 10, 10), ImGuiCond_FirstUseEver, ImVec2(1, 0));
    ImGui::SetNextWindowBgAlpha(0.6f);
    if (!ImGui::Begin("Timing", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    ImGui::Text("%.1f fps (%.1f ms a frame)   host %.2f ms (CPU)", fps_, frame_dt_ * 1e3, stats_.cpu_ms);
    double gpu = 0;
    if (ImGui::BeginTable("passes", 4, ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg)) {
        ImGui::TableSetupColumn("pass");
        ImGui::TableSetupColumn("GPU ms");
        ImGui::TableSetupColumn("CPU ms");
        ImGui::TableSetupColumn("plugin");
        ImGui::TableHeadersRow();
        for (const auto &p : stats_.passes) {
            gpu += p.gpu_ms;
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(p.name.c_str());
            ImGui::TableNextColumn();
            const bool failed = std::any_of(stats_.failures.begin(), stats_.failures.end(),
                                            [&](const host::PassFailure &f) { return f.pass == p.name; });
            if (failed) ImGui::TextColored(k_red, "failed");
            else if (p.skipped) ImGui::TextDisabled("cached");
            else ImGui::Text("%.2f", p.gpu_ms);
            ImGui::TableNextColumn();
            ImGui::Text("%.2f", p.cpu_ms);
            ImGui::TableNextColumn();
            ImGui::TextDisabled("%s", p.plugin.c_str());
        }
        ImGui::EndTable();
    }
    ImGui::Text("GPU total %.2f ms, transient textures %.1f MiB", gpu,
                static_cast<double>(stats_.transient_bytes) / (1 << 20));
    if (!stats_.culled.empty()) {
        std::string culled;
        for (const auto &c : stats_.culled) culled += (culled.empty() ? "" : ", ") + c;
        ImGui::TextDisabled("culled: %s", culled.c_str());
    }
    ImGui::End();
}

void Viewer::draw_gui() {
    draw_timing();
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(440, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.85f);
    if (!ImGui::Begin("Atoll")) {
        ImGui::End();
        return;
    }
    ImGui::TextWrapped("%s", scene_.path.c_str());
    if (ImGui::Button("Save (Ctrl+S)")) want_save_ = true;
    ImGui::SameLine();
    if (ImGui::Button("Reload (F5)")) want_reload_ = true;
    ImGui::SameLine();
    if (ImGui::Button("Screenshot (F12)")) want_screenshot_ = true;
    ImGui::Checkbox("wireframe", &wireframe_);
    report_item("wireframe");
    ImGui::SameLine();
    ImGui::Checkbox("pause time", &paused_);
    ImGui::SliderFloat("render scale", &render_scale_, 0.25f, 1.0f, "%.2f");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("render at a fraction of the window size (llvmpipe is fill-bound)");

    int mode = camera_mode_ == CameraMode::orbit ? 0 : 1;
    ImGui::RadioButton("orbit", &mode, 0);
    ImGui::SameLine();
    ImGui::RadioButton("fly (WASD, Tab)", &mode, 1);
    camera_mode_ = mode == 0 ? CameraMode::orbit : CameraMode::fly;
    auto &cam = host_->settings().camera;
    if (!cam.path.empty()) {
        ImGui::TextWrapped("camera on its path (%zu keys); moving it leaves the path", cam.path.keys.size());
        ImGui::SameLine();
        if (ImGui::Button("leave path")) cam = host::camera_at(cam, time_);
    } else if (!scene_.camera.path.empty()) {
        ImGui::Checkbox("save keeps the camera path", &keep_camera_path_);
        ImGui::TextWrapped(keep_camera_path_
                               ? "the camera left its path; a save keeps the path and not this pose"
                               : "the camera left its path; a save writes this pose in place of the path");
        if (ImGui::Button("back on the path")) cam = scene_.camera;
    }
    if (cam.path.empty()) {
        ImGui::DragFloat3("camera position", cam.position.data(), 0.1f);
        ImGui::DragFloat3("camera target", cam.target.data(), 0.1f);
    }
    ImGui::SliderFloat("field of view", &cam.fov_y_degrees, 5.0f, 120.0f, "%.0f deg");
    if (camera_mode_ == CameraMode::fly)
        ImGui::SliderFloat("fly speed", &fly_speed_, 0.1f, 200.0f, "%.1f", ImGuiSliderFlags_Logarithmic);

    if (!status_.empty()) show_message("status", status_, status_is_error_ ? k_red : k_green);
    if (!render_error_.empty()) show_message("frame", "frame failed: " + render_error_, k_red);
    if (!gui_error_.empty()) {
        show_message("panel", gui_error_, k_red);
        ImGui::SameLine();
        if (ImGui::SmallButton("dismiss")) gui_error_.clear();
    }
    for (const auto &[id, missing] : reloader_.missing())
        show_message(id.c_str(), id + " is not running: " + missing.why, k_red);
    ImGui::Separator();
    draw_plugin_panels(*host_, panels_, stats_.failures, gui_error_);
    if (ImGui::CollapsingHeader("Log")) {
        if (ImGui::SmallButton("Copy log")) {
            std::string all;
            for (const auto &entry : log_) all += entry.second + "\n";
            ImGui::SetClipboardText(all.c_str());
        }
        for (const auto &[error, line] : log_) {
            ImGui::PushStyleColor(ImGuiCol_Text, error ? k_red : ImGui::GetStyleColorVec4(ImGuiCol_Text));
            ImGui::TextWrapped("%s", line.c_str());
            ImGui::PopStyleColor();
        }
    }
    ImGui::End();
}

void Viewer::frame() {
    window_->poll_events();
    poll_reloads();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    const FrameInput &input = input_->next_frame(ImGui::GetIO());
    ImGui::NewFrame();
    handle_keys(input);

    const double now = wall_seconds(), dt = now - last_wall_;
    last_wall_ = now;
    // Frame time averaged (not its inverse), so one fast frame cannot claim a high rate.
    frame_dt_ = frame_ == 0 ? dt : 0.8 * frame_dt_ + 0.2 * dt;
    fps_ = frame_dt_ > 0 ? 1.0 / frame_dt_ : 0.0;
    // Scripted runs step time by frame, so their screenshots do not depend on the machine.
    if (options_.frames || options_.quit_after_reloads) time_ = scene_.time + static_cast<double>(frame_) / 60.0;
    else if (!paused_) time_ += dt;

    const ImGuiIO &io = ImGui::GetIO();
    // A camera on a path moves from the pose it has now; any input takes it off the path (a save
    // then writes that pose instead of the path).
    auto &camera = host_->settings().camera;
    scene::Camera moved = host::camera_at(camera, time_);
    const scene::Camera posed = moved;
    update_camera(moved, camera_mode_, read_input(input, camera_mode_, io.WantCaptureMouse, io.WantCaptureKeyboard), dt,
                  fly_speed_);
    if (camera.path.empty() || moved.position != posed.position || moved.target != posed.target) camera = moved;

    const auto [fw, fh] = window_->framebuffer_size();
    if (fw > 0 && fh > 0) { // zero while minimised
        auto &s = host_->settings();
        s.width = std::max(1u, static_cast<uint32_t>(std::lround(fw * render_scale_)));
        s.height = std::max(1u, static_cast<uint32_t>(std::lround(fh * render_scale_)));
        s.wireframe = wireframe_; // the host draws scene geometry (ATOLL_PASS_GEOMETRY) in lines
        try {
            stats_ = host_->render_frame(time_, frame_);
            render_error_.clear();
        } catch (const std::exception &e) {
            stats_ = {};
            render_error_ = e.what();
        }
        presenter_->present(render_error_.empty() ? host_->output_texture() : 0, fw, fh,
                            host_->output_resource() == host::k_display_output);
    }
    if (show_gui_) draw_gui();
    if (left_over_) draw_left_over(); // shown with the panels hidden too: the choice is needed
    run_entity_action();              // where a click on an entity panel takes effect
    journal_edits();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    const bool last = (options_.frames && frame_ + 1 >= options_.frames) || exit_countdown_ == 1;
    if (last && !options_.screenshot.empty()) screenshot_ok_ = screenshot(options_.screenshot);
    if (want_screenshot_) {
        want_screenshot_ = false;
        char name[64];
        std::snprintf(name, sizeof name, "atoll-screenshot-%06llu.png", static_cast<unsigned long long>(frame_));
        screenshot(name);
    }
    if (want_save_) {
        want_save_ = false;
        save(scene_.path);
    }
    window_->swap_buffers();
    // Tests that change files or send input to a running viewer wait for this line.
    if (frame_ == 0) status("first frame shown; watching for changes", false);
    if (options_.frame_delay_ms) std::this_thread::sleep_for(std::chrono::milliseconds(options_.frame_delay_ms));
    ++frame_;
}

int Viewer::run() {
    for (;;) {
        if (window_->should_close()) break;
        frame();
        if (options_.frames && frame_ >= options_.frames) break;
        if (exit_countdown_ && --exit_countdown_ == 0) break;
    }
    int status = 0;
    if (options_.repeat_entity_actions)
        std::printf("atoll-viewer: entity actions: %llu rounds; GL objects held by plugins: %zu after the first, "
                    "%zu after the last; entity store: %zu bytes after the first, %zu after the last\n",
                    static_cast<unsigned long long>(rounds_), first_round_.gl_objects, last_round_.gl_objects,
                    first_round_.entity_bytes, last_round_.entity_bytes);
    if (!options_.screenshot.empty() && !screenshot_ok_) status = 1;
    if (options_.save && !save(options_.save_as.empty() ? scene_.path : options_.save_as)) status = 1;
    if (!left_over_) journal_.remove(); // a clean exit: unsaved edits are discarded, as closing means
    if ((options_.frames || options_.quit_after_reloads) && !render_error_.empty()) {
        std::fprintf(stderr, "atoll-viewer: the last frame failed: %s\n", render_error_.c_str());
        status = 1;
    }
    if ((options_.frames || options_.quit_after_reloads) && !stats_.failures.empty()) {
        std::fprintf(stderr, "atoll-viewer: the last frame rendered without pass '%s': %s\n",
                     stats_.failures.front().pass.c_str(), stats_.failures.front().message.c_str());
        status = 1;
    }
    return status;
}

} // namespace atl::viewer
