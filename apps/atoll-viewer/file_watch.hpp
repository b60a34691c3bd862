// Polling file watcher: cheap stat()s at most a few times a second, no inotify, so it also
// sees files replaced by rename (how compilers, linkers and editors write).
#pragma once

#include <chrono>
#include <filesystem>
#include <vector>

namespace atl::viewer {

class FileWatch {
public:
    explicit FileWatch(std::vector<std::filesystem::path> files = {});
    // True once per change, after the file has looked the same on two polls in a row, so a
    // file still being written is not read half-done.
    bool changed();
    void accept(); // the files as they are now count as seen (after our own save)
    const std::vector<std::filesystem::path> &files() const { return files_; }

private:
    struct Stamp {
        std::filesystem::file_time_type time{};
        uintmax_t size = 0;
        bool exists = false;
        bool operator==(const Stamp &) const = default;
    };
    static Stamp stamp(const std::filesystem::path &file);
    std::vector<std::filesystem::path> files_;
    std::vector<Stamp> seen_, pending_;
    std::chrono::steady_clock::time_point next_poll_{};
};

} // namespace atl::viewer
