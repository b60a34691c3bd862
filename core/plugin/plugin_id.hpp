// Plugin ids: the grammar of plugin.h applied to names from outside (scene files, command
// lines, depends lists, file names), and the mapping between names, ids and library files.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace atl::plugin {

// Why a plugin was refused; tests assert on the kind, users read the message.
enum class LoadErrorKind {
    invalid_id,         // the name breaks the id grammar (atoll_plugin_id_error); no file was looked at
    outside_folder,     // the file found for an id resolves outside the folder it was found in
    not_found,          // no file for the id in any search folder
    not_a_plugin,       // not loadable, or no entry symbol
    abi_mismatch,       // no ABI version in common
    invalid_info,       // negotiation answered with a malformed or too small plugin info
    id_mismatch,        // file name and declared id disagree
    duplicate_id,       // two libraries declare one id
    missing_dependency, // a declared dependency cannot be found
    dependency_cycle,   // dependencies form a cycle
    init_failed,        // the plugin's init refused; its own message is included
};

class LoadError : public std::runtime_error {
public:
    LoadError(LoadErrorKind kind, const std::string &message) : std::runtime_error(message), kind_(kind) {}
    LoadErrorKind kind() const noexcept { return kind_; }

private:
    LoadErrorKind kind_;
};

// The id grammar of plugin.h applied to `name` as written and to the id it resolves to: ""
// when both are valid, else "'NAME' is not a plugin id: RULE (byte K)" with the name's bytes
// made printable. Callers that know a position (a scene file's line and column, an option)
// put it in front.
std::string id_violation(std::string_view name);
// Throws LoadError(invalid_id) with id_violation's message when it is not empty.
void require_valid_id(std::string_view name);

// "sky" -> "org.atoll.sky"; a name with a dot is already an id. Throws LoadError(invalid_id)
// for a name that breaks the grammar, so every id from outside is checked before it is used.
std::string resolve_id(const std::string &name);
// "org.atoll.sky" -> "sky"; other ids are kept whole.
std::string short_name(const std::string &id);
// File name of a plugin library: "<id>.so".
std::string library_file_name(const std::string &id);

} // namespace atl::plugin
