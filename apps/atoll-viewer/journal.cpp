#include "journal.hpp"

#include "scene/scene_save.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace atl::viewer {
namespace fs = std::filesystem;

Journal::Journal(const std::string &scene_path) {
    const fs::path scene = scene_path;
    path_ = (scene.parent_path() / ("." + scene.filename().string() + ".journal")).string();
}

std::optional<scene::Json> Journal::left_over() const {
    std::error_code ec;
    if (!fs::exists(path_, ec)) return std::nullopt;
    std::stringstream text;
    text << std::ifstream(path_).rdbuf();
    try {
        scene::Json j = scene::Json::parse(text.str());
        if (!j.is_object() || j.value("atoll_journal", 0) != 1 || !j.contains("scene"))
            throw std::runtime_error("not an atoll journal (no \"atoll_journal\": 1 and \"scene\")");
        return j["scene"];
    } catch (const std::exception &e) {
        throw scene::SceneError(path_ + ": cannot read the unsaved edits of an earlier run: " + e.what() +
                                "; remove the file to start without them");
    }
}

bool Journal::record(const scene::Json &document) {
    if (kept_ && *kept_ == document) return false;
    scene::Json j = scene::Json::object();
    j["atoll_journal"] = 1;
    j["scene"] = document;
    scene::write_scene_file(path_, scene::dump_scene(j));
    kept_ = document;
    return true;
}

void Journal::remove() {
    std::error_code ec;
    fs::remove(path_, ec);
    kept_.reset();
}

} // namespace atl::viewer
