#include "plugin/plugin_library.hpp"

#include "util/log.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <algorithm>
#include <csignal>
#include <dlfcn.h>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#ifndef ATOLL_PLUGIN_RELATIVE_DIR
#define ATOLL_PLUGIN_RELATIVE_DIR "lib/atoll/plugins"
#endif
#ifndef ATOLL_SHADER_RELATIVE_DIR
#define ATOLL_SHADER_RELATIVE_DIR "share/atoll/shaders"
#endif

namespace atl::plugin {

struct Library::Impl {
    boost::dll::shared_library library;
};

std::string PluginDescription::version() const {
    return std::to_string(version_major) + "." + std::to_string(version_minor) + "." + std::to_string(version_patch);
}

static fs::path executable_dir() { return boost::dll::program_location().parent_path(); }

fs::path install_plugin_dir() { return (executable_dir() / ".." / ATOLL_PLUGIN_RELATIVE_DIR).lexically_normal(); }

fs::path install_shader_dir() { return (executable_dir() / ".." / ATOLL_SHADER_RELATIVE_DIR).lexically_normal(); }

std::vector<fs::path> search_dirs(const SearchOptions &options) {
    std::vector<fs::path> dirs;
    auto add = [&](const fs::path &dir) {
        fs::path normal = dir.lexically_normal();
        for (const auto &d : dirs)
            if (d == normal) return;
        dirs.push_back(normal);
    };
    for (const auto &dir : options.explicit_dirs) add(fs::absolute(dir));
    if (options.use_environment) {
        if (const char *env = std::getenv("ATOLL_PLUGIN_PATH")) {
            std::stringstream entries(env);
            std::string entry;
            while (std::getline(entries, entry, ':')) {
                if (entry.empty()) continue; // an empty entry would mean the current directory
                if (fs::path(entry).is_relative()) {
                    log::warning("ATOLL_PLUGIN_PATH entry '" + entry +
                                 "' is relative and was ignored; plugins are never loaded "
                                 "relative to the current directory, give an absolute path");
                    continue;
                }
                add(entry);
            }
        }
    }
    if (options.use_install_dir) add(install_plugin_dir());
    return dirs;
}

static std::string join_dirs(const std::vector<fs::path> &dirs) {
    std::string out;
    for (const auto &d : dirs) out += (out.empty() ? "" : ", ") + d.string();
    return out.empty() ? "(none)" : out;
}

// "" when `file`, with every symlink resolved, lies inside `dir` (also resolved); else why not.
static std::string outside_reason(const fs::path &file, const fs::path &dir) {
    std::error_code ec;
    const fs::path real_dir = fs::canonical(dir, ec);
    if (ec) return "its folder " + dir.string() + " cannot be resolved (" + ec.message() + ")";
    const fs::path real_file = fs::canonical(file, ec);
    if (ec) return "it cannot be resolved (" + ec.message() + ")";
    auto f = real_file.begin();
    for (auto d = real_dir.begin(); d != real_dir.end(); ++d, ++f)
        if (f == real_file.end() || *f != *d)
            return "it resolves to " + real_file.string() + ", outside its folder " + real_dir.string();
    return "";
}

fs::path find_library(const std::string &id, const std::vector<fs::path> &dirs) {
    require_valid_id(id);
    const std::string file = library_file_name(id);
    for (const auto &dir : dirs) {
        std::error_code ec;
        fs::path candidate = dir / file;
        if (!fs::is_regular_file(candidate, ec)) continue;
        if (std::string why = outside_reason(candidate, dir); !why.empty())
            throw LoadError(LoadErrorKind::outside_folder,
                            "plugin '" + id + "': " + candidate.string() + " was not loaded: " + why +
                                "; a library is loaded only from inside a plugin folder, so copy it "
                                "there or add its own folder with --plugin-dir or ATOLL_PLUGIN_PATH");
        return candidate;
    }
    throw LoadError(LoadErrorKind::not_found, "plugin '" + id + "' not found: no " + file + " in " + join_dirs(dirs) +
                                                  "; add its folder with --plugin-dir or ATOLL_PLUGIN_PATH, or run "
                                                  "`atoll plugins` to list the installed ones");
}

std::vector<fs::path> list_libraries(const std::vector<fs::path> &dirs) {
    std::vector<fs::path> out;
    std::vector<std::string> seen;
    for (const auto &dir : dirs) {
        std::error_code ec;
        std::vector<fs::path> here;
        for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
            const fs::path &path = it->path();
            if (path.extension() != ".so" || !it->is_regular_file(ec)) continue;
            std::string why = id_violation(path.stem().string());
            if (why.empty()) why = outside_reason(path, dir);
            if (!why.empty()) {
                log::warning(path.string() + " is not listed and cannot be loaded: " + why);
                continue;
            }
            here.push_back(path);
        }
        std::sort(here.begin(), here.end());
        for (auto &p : here) {
            std::string name = p.filename().string();
            if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
            seen.push_back(name);
            out.push_back(p);
        }
    }
    return out;
}

static std::vector<std::string> copy_list(const char *const *list) {
    std::vector<std::string> out;
    for (size_t k = 0; list && list[k] && k < 256; ++k) out.emplace_back(list[k]);
    return out;
}

// Field `member` of atoll_plugin_info lies inside a struct of `size` bytes.
#define ATOLL_INFO_HAS(size, member) (offsetof(atoll_plugin_info, member) + sizeof(atoll_plugin_info::member) <= (size))

std::unique_ptr<Library> Library::open(const fs::path &file, atoll_get_suite_fn get_suite, AbiRange range) {
    std::unique_ptr<Library> lib(new Library);
    lib->impl_ = std::make_unique<Impl>();
    lib->path_ = fs::absolute(file).lexically_normal();
    const std::string where = lib->path_.string();
    std::error_code exists_ec;
    if (!fs::is_regular_file(lib->path_, exists_ec))
        throw LoadError(LoadErrorKind::not_found, where + ": no such plugin file");

    boost::dll::fs::error_code ec;
    lib->impl_->library.load(lib->path_, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, ec);
    if (ec) {
        const char *reason = dlerror();
        throw LoadError(LoadErrorKind::not_a_plugin, where + ": cannot be loaded as a shared library (" +
                                                         (reason ? std::string(reason) : ec.message()) + ")");
    }
    if (!lib->impl_->library.has(ATOLL_ENTRY_SYMBOL))
        throw LoadError(LoadErrorKind::not_a_plugin, where +
                                                         ": not an Atoll plugin: it does not export " ATOLL_ENTRY_SYMBOL
                                                         "; define it with ATOLL_PLUGIN(...) or export it from C");
    lib->negotiate(&lib->impl_->library.get<atoll_status(atoll_negotiation *)>(ATOLL_ENTRY_SYMBOL), get_suite, range);
    return lib;
}

const StaticPlugin *find_static(const std::string &id) {
    for (const auto &p : static_plugins())
        if (id == p.id) return &p;
    return nullptr;
}

std::unique_ptr<Library> Library::open_static(const StaticPlugin &plugin, atoll_get_suite_fn get_suite,
                                              AbiRange range) {
    require_valid_id(plugin.id);
    std::unique_ptr<Library> lib(new Library);
    lib->impl_ = std::make_unique<Impl>();
    lib->path_ = install_plugin_dir() / library_file_name(plugin.id);
    lib->negotiate(plugin.negotiate, get_suite, range);
    return lib;
}

void Library::negotiate(atoll_negotiate_fn entry, atoll_get_suite_fn get_suite, AbiRange range) {
    const std::string where = path_.string();
    atoll_negotiation n;
    std::memset(&n, 0, sizeof n);
    n.struct_size = sizeof n;
    n.host_abi_min = range.min;
    n.host_abi_max = range.max;
    n.get_suite = get_suite;
    const atoll_status status = entry(&n);

    // The info is read even on refusal so the message can name the plugin.
    const atoll_plugin_info *raw = n.info;
    std::string id = raw && ATOLL_INFO_HAS(raw->struct_size, id) && raw->id ? raw->id : "";
    const std::string named = id.empty() ? where : "plugin '" + id + "' (" + where + ")";
    const std::string host_range =
        std::to_string(range.min) + (range.min == range.max ? "" : ".." + std::to_string(range.max));
    if (status == ATOLL_ERROR_ABI || n.abi_version < range.min || n.abi_version > range.max)
        throw LoadError(LoadErrorKind::abi_mismatch, named + " was built for Atoll plugin ABI " +
                                                         std::to_string(n.abi_version) +
                                                         ", but this host supports ABI " + host_range +
                                                         "; rebuild the plugin against this host's SDK");
    if (status != ATOLL_OK)
        throw LoadError(LoadErrorKind::not_a_plugin,
                        named + ": negotiation failed with status " + std::to_string(status));
    if (!raw) throw LoadError(LoadErrorKind::invalid_info, named + ": negotiation returned no plugin info");

    const uint32_t size = raw->struct_size;
    if (!ATOLL_INFO_HAS(size, init))
        throw LoadError(LoadErrorKind::invalid_info,
                        named + ": atoll_plugin_info.struct_size is " + std::to_string(size) +
                            " bytes, too small for the required fields (id, name, init need " +
                            std::to_string(offsetof(atoll_plugin_info, init) + sizeof(raw->init)) +
                            "); was it zero-initialised and built against plugin.h?");
    std::memset(&info_, 0, sizeof info_);
    std::memcpy(&info_, raw, std::min<size_t>(size, sizeof info_));
    info_.struct_size = sizeof info_;
    const atoll_plugin_info &info = info_;
    std::string missing;
    if (!info.id || !*info.id) missing += " id";
    if (!info.name || !*info.name) missing += " name";
    if (!info.init) missing += " init";
    if (!missing.empty())
        throw LoadError(LoadErrorKind::invalid_info, named + ": atoll_plugin_info lacks required field(s):" + missing);

    // What a plugin declares about itself is outside input too: its id names its resource
    // folder and its depends are loaded by id.
    if (std::string why = id_violation(info.id); !why.empty())
        throw LoadError(LoadErrorKind::invalid_info, where + ": its declared id " + why);
    PluginDescription &d = description_;
    d.depends = copy_list(info.depends);
    for (const auto &dep : d.depends)
        if (std::string why = id_violation(dep); !why.empty())
            throw LoadError(LoadErrorKind::invalid_info,
                            named + ": its depends list names " + why + "; fix the plugin's depends");
    d.id = info.id;
    d.name = info.name;
    d.description = info.description ? info.description : "";
    d.version_major = info.version_major;
    d.version_minor = info.version_minor;
    d.version_patch = info.version_patch;
    d.abi_version = n.abi_version;
    d.provides = copy_list(info.provides);
}

Library::~Library() = default;

// ---------------------------------------------------------------------------------------------
// Probing in a child process. The child writes a line-based report to a pipe.

static const void *no_suites(const char *, uint32_t) { return nullptr; }

static std::string escape_line(const std::string &s) {
    std::string out;
    for (char c : s) out += (c == '\n') ? ' ' : c;
    return out;
}

ProbeResult probe_isolated(const fs::path &file, AbiRange range) {
    ProbeResult result;
    int fds[2];
    if (pipe(fds) != 0) {
        result.error = std::string("cannot create a pipe: ") + std::strerror(errno);
        return result;
    }
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        result.error = std::string("cannot fork: ") + std::strerror(errno);
        return result;
    }
    if (pid == 0) {
        close(fds[0]);
        std::string report;
        int code = 0;
        try {
            auto lib = Library::open(file, no_suites, range);
            const auto &d = lib->description();
            report = "ok\nid " + d.id + "\nname " + escape_line(d.name) + "\nversion " + d.version() + "\nabi " +
                     std::to_string(d.abi_version) + "\ndescription " + escape_line(d.description) + "\n";
            for (const auto &dep : d.depends) report += "depends " + dep + "\n";
            for (const auto &p : d.provides) report += "provides " + p + "\n";
        } catch (const std::exception &e) {
            report = std::string("error\n") + escape_line(e.what()) + "\n";
            code = 3;
        }
        report += "end\n";
        for (size_t off = 0; off < report.size();) {
            ssize_t n = write(fds[1], report.data() + off, report.size() - off);
            if (n <= 0) break;
            off += static_cast<size_t>(n);
        }
        close(fds[1]);
        _exit(code); // no atexit handlers, no plugin destructors
    }
    close(fds[1]);
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) != 0;) {
        if (n < 0) {
            if (errno == EINTR) continue;
            break;
        }
        text.append(buffer, static_cast<size_t>(n));
    }
    close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }

    const std::string where = fs::absolute(file).lexically_normal().string();
    const bool complete = text.size() >= 4 && text.ends_with("end\n");
    if (!complete) {
        if (WIFSIGNALED(status))
            result.error = where + ": the plugin crashed while being negotiated (signal " +
                           std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) +
                           "); the caller is unaffected";
        else
            result.error = where +
                           ": the plugin ended the process while being negotiated (exit "
                           "status " +
                           std::to_string(WEXITSTATUS(status)) + ")";
        return result;
    }
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    if (line != "ok") {
        std::getline(lines, result.error);
        return result;
    }
    PluginDescription &d = result.description;
    while (std::getline(lines, line)) {
        auto space = line.find(' ');
        std::string key = line.substr(0, space), value = space == std::string::npos ? "" : line.substr(space + 1);
        if (key == "id") d.id = value;
        else if (key == "name") d.name = value;
        else if (key == "description") d.description = value;
        else if (key == "abi") d.abi_version = static_cast<uint32_t>(std::stoul(value));
        else if (key == "depends") d.depends.push_back(value);
        else if (key == "provides") d.provides.push_back(value);
        else if (key == "version")
            std::sscanf(value.c_str(), "%u.%u.%u", &d.version_major, &d.version_minor, &d.version_patch);
    }
    result.ok = true;
    return result;
}

} // namespace atl::plugin
