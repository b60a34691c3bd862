#include "file_watch.hpp"

namespace atl::viewer {

namespace fs = std::filesystem;
constexpr auto k_poll_interval = std::chrono::milliseconds(200);

FileWatch::FileWatch(std::vector<fs::path> files) : files_(std::move(files)) { accept(); }

FileWatch::Stamp FileWatch::stamp(const fs::path &file) {
    std::error_code ec;
    Stamp s;
    const auto status = fs::status(file, ec); // follows links: the file behind a build-tree link
    if (ec || !fs::is_regular_file(status)) return s;
    s.time = fs::last_write_time(file, ec);
    s.size = fs::file_size(file, ec);
    s.exists = !ec;
    return s;
}

void FileWatch::accept() {
    seen_.clear();
    for (const auto &f : files_) seen_.push_back(stamp(f));
    pending_ = seen_;
}

bool FileWatch::changed() {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_poll_ || files_.empty()) return false;
    next_poll_ = now + k_poll_interval;
    std::vector<Stamp> current;
    for (const auto &f : files_) current.push_back(stamp(f));
    const bool stable = current == pending_;
    pending_ = current;
    // A file that vanished is being replaced; wait until it is back.
    bool all_exist = true;
    for (const auto &s : current) all_exist = all_exist && s.exists;
    if (!stable || !all_exist || current == seen_) return false;
    seen_ = current;
    return true;
}

} // namespace atl::viewer
