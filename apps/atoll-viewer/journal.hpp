// Unsaved edits kept beside the scene, so a crash (a plugin's fault ends the viewer's process)
// loses none: after each edit the document a save would write goes to ".NAME.journal" in the
// scene's folder, replaced atomically (write_scene_file: temporary, fsync, rename). A save or a
// clean exit removes it; a start that finds one offers to restore it.
#pragma once

#include "scene/scene_file.hpp"

#include <optional>
#include <string>

namespace atl::viewer {

class Journal {
public:
    explicit Journal(const std::string &scene_path);
    const std::string &path() const { return path_; }
    // The document a run that did not end left; nullopt when there is none. Throws SceneError
    // naming the journal when it is there but unreadable.
    std::optional<scene::Json> left_over() const;
    // Keeps `document` when it differs from the last one kept; true when it wrote.
    bool record(const scene::Json &document);
    void remove(); // the edits are saved, or discarded

private:
    std::string path_;
    std::optional<scene::Json> kept_;
};

} // namespace atl::viewer
