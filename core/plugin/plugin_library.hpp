// Finding, opening and negotiating with plugin libraries (Boost.DLL). Nothing here calls a
// plugin's init: that is the host's job, with a GL context current.
#pragma once

#include "atoll/plugin.h"
#include "plugin/plugin_id.hpp"

#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace atl::plugin {

namespace fs = std::filesystem;

// The ABI versions this host accepts, adjustable so tests can model older and newer hosts.
struct AbiRange {
    uint32_t min = ATOLL_ABI_VERSION_MIN;
    uint32_t max = ATOLL_ABI_VERSION;
};

// Host-owned copy of what a plugin declared about itself.
struct PluginDescription {
    std::string id, name, description;
    uint32_t version_major = 0, version_minor = 0, version_patch = 0;
    uint32_t abi_version = 0;
    std::vector<std::string> depends, provides;
    std::string version() const;
};

// Plugin folders in search order: explicit folders (--plugin-dir), then ATOLL_PLUGIN_PATH
// (':'-separated; empty and relative entries are ignored with a warning, so the current
// directory is never searched by accident), then the install layout next to the executable.
struct SearchOptions {
    std::vector<fs::path> explicit_dirs;
    bool use_environment = true;
    bool use_install_dir = true;
};
std::vector<fs::path> search_dirs(const SearchOptions &options);
fs::path install_plugin_dir(); // <executable>/../lib/atoll/plugins (per GNUInstallDirs)
fs::path install_shader_dir(); // <executable>/../share/atoll/shaders

// The first folder holding "<id>.so", or LoadError(not_found) listing every folder searched.
// The id is checked first (invalid_id), and the file's canonical path (symlinks resolved)
// must lie inside the canonical folder it was found in (outside_folder): nothing outside the
// search folders is ever opened for an id.
fs::path find_library(const std::string &id, const std::vector<fs::path> &dirs);

// Plugins linked into the host (ATOLL_STATIC_PLUGINS=ON); empty in a dynamic build.
struct StaticPlugin {
    const char *id;
    atoll_negotiate_fn negotiate;
};
std::span<const StaticPlugin> static_plugins();
const StaticPlugin *find_static(const std::string &id);

// An opened, negotiated plugin library.
class Library {
public:
    // Opens `file` (made absolute) and negotiates. Throws LoadError.
    static std::unique_ptr<Library> open(const fs::path &file, atoll_get_suite_fn get_suite, AbiRange range = {});
    // Negotiates with a plugin linked into the host. Its files live where a library of the
    // same id would be installed.
    static std::unique_ptr<Library> open_static(const StaticPlugin &plugin, atoll_get_suite_fn get_suite,
                                                AbiRange range = {});
    ~Library();
    Library(const Library &) = delete;
    Library &operator=(const Library &) = delete;

    const fs::path &path() const { return path_; }
    const PluginDescription &description() const { return description_; }
    // The plugin's info, copied up to its struct_size into a zeroed struct of ours.
    const atoll_plugin_info &info() const { return info_; }

private:
    Library() = default;
    void negotiate(atoll_negotiate_fn entry, atoll_get_suite_fn get_suite, AbiRange range);
    struct Impl;
    std::unique_ptr<Impl> impl_;
    fs::path path_;
    PluginDescription description_;
    atoll_plugin_info info_{};
};

// Negotiates with `file` in a child process, so a plugin that crashes in its entry point (or
// in a static constructor) cannot take the caller down.
struct ProbeResult {
    bool ok = false;
    PluginDescription description; // when ok
    std::string error;             // when not ok: the refusal, or how the child died
};
ProbeResult probe_isolated(const fs::path &file, AbiRange range = {});

// Every "<id>.so" in the folders, first folder winning for a file name. A file whose name is
// not a valid id, or that resolves outside its folder, is left out with a warning: no id could
// load it.
std::vector<fs::path> list_libraries(const std::vector<fs::path> &dirs);

} // namespace atl::plugin
