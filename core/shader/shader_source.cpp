#include "shader/shader_source.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <iterator>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string_view>

namespace atl::shader {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string &file, std::size_t line, const std::string &message) {
    throw ShaderSourceError(file + ":" + std::to_string(line) + ": " + message);
}

std::string read_file(const fs::path &path) {
    std::error_code ec;
    std::ifstream in(path, std::ios::binary);
    if (!fs::is_regular_file(path, ec) || !in) throw ShaderSourceError(path.string() + ": cannot read shader file");
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw ShaderSourceError(path.string() + ": cannot read shader file");
    return text;
}

std::vector<std::string> split_lines(const std::string &text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        lines.push_back(std::move(line));
    }
    return lines;
}

std::string_view trim(std::string_view s) {
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string_view::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// Directives must be recognised on the code only: an #include inside a block comment is inert,
// and a trailing comment must not end up in the include name. `in_comment` carries /* */ state
// from line to line.
std::string strip_comments(std::string_view line, bool &in_comment) {
    std::string code;
    for (std::size_t i = 0; i < line.size(); ++i) {
        if (in_comment) {
            if (line.compare(i, 2, "*/") == 0) {
                in_comment = false;
                code += ' ';
                ++i;
            }
        } else if (line.compare(i, 2, "/*") == 0) {
            in_comment = true;
            ++i;
        } else if (line.compare(i, 2, "//") == 0) {
            break;
        } else {
            code += line[i];
        }
    }
    return code;
}

struct Directive {
    std::string_view name; // "version", "include", ...
    std::string_view rest; // trimmed remainder
};

std::optional<Directive> parse_directive(std::string_view code) {
    code = trim(code);
    if (code.empty() || code.front() != '#') return std::nullopt;
    code = trim(code.substr(1));
    std::size_t n = 0;
    while (n < code.size() && (std::isalnum(static_cast<unsigned char>(code[n])) || code[n] == '_')) ++n;
    return Directive{code.substr(0, n), trim(code.substr(n))};
}

// Accepts `"name"` and `<name>`; nothing may follow but whitespace (comments are already gone).
std::optional<std::string> include_name(std::string_view rest) {
    if (rest.size() < 3) return std::nullopt;
    const char close = rest.front() == '"' ? '"' : rest.front() == '<' ? '>' : '\0';
    if (close == '\0' || rest.back() != close) return std::nullopt;
    const std::string_view name = rest.substr(1, rest.size() - 2);
    if (name.find(close) != std::string_view::npos) return std::nullopt;
    return std::string(name);
}

// The last component of a search root, so display names stay short but keep some context.
fs::path root_label(const fs::path &root) {
    fs::path r = root.lexically_normal();
    if (!r.has_filename()) r = r.parent_path();
    return r.filename();
}

// Every file gets its own range of line numbers as well as its source-string number: Mesa
// reports source string 0 for many errors (its parser resets the number in YYLLOC_DEFAULT),
// so the line number alone must say which file an error is in.
constexpr std::size_t k_lines_per_file = 100000;

class Expander {
public:
    explicit Expander(const std::vector<fs::path> &include_dirs) : include_dirs_(include_dirs) {}

    ExpandedSource run(const fs::path &file, const std::string &defines) {
        out_.files.push_back(file.string());
        const std::string text = read_file(file);
        seen_.insert(canonical(file));
        emit_file(file, 0, text, &defines);
        return std::move(out_);
    }

private:
    static fs::path canonical(const fs::path &p) {
        std::error_code ec;
        fs::path c = fs::canonical(p, ec);
        return ec ? fs::absolute(p).lexically_normal() : c;
    }

    // Tells the compiler which line comes next. A line left inside an open block comment is
    // re-opened with "/*" on a line of its own, counted as the line before.
    void line_directive(std::size_t next_line, std::size_t file, bool in_comment) {
        if (in_comment) --next_line;
        out_.text += "#line " + std::to_string(file * k_lines_per_file + next_line - line_base_) + " " +
                     std::to_string(file) + "\n";
        if (in_comment) out_.text += "/*\n";
    }

    // `defines` is non-null for the top file only.
    void emit_file(const fs::path &path, std::size_t index, const std::string &text, const std::string *defines) {
        const std::string name = out_.files[index]; // a copy: includes grow out_.files
        const std::vector<std::string> lines = split_lines(text);
        bool in_comment = false;
        bool have_version = defines == nullptr;
        for (std::size_t i = 0; i < lines.size(); ++i) {
            const std::size_t line_no = i + 1;
            const std::string code = strip_comments(lines[i], in_comment);
            const auto directive = parse_directive(code);

            if (!have_version) {
                if (trim(code).empty()) continue; // comments and blank lines before #version are dropped
                if (!directive || directive->name != "version") fail(name, 1, "shader has no #version line");
                have_version = true;
                set_line_base(directive->rest);
                out_.text += std::string(trim(code)) + "\n" + *defines;
                if (!defines->empty() && defines->back() != '\n') out_.text += '\n';
                line_directive(line_no + 1, index, in_comment);
                continue;
            }
            if (directive && directive->name == "version")
                fail(name, line_no, defines ? "duplicate #version line" : "#version is only allowed in the top file");
            if (directive && directive->name == "include") {
                const auto include = include_name(directive->rest);
                if (!include) fail(name, line_no, "malformed #include directive");
                if (!include_file(path, name, line_no, *include)) {
                    out_.text += in_comment ? "/*\n" : "\n"; // already included: keep line count
                    continue;
                }
                line_directive(line_no + 1, index, in_comment);
                continue;
            }
            out_.text += lines[i] + "\n";
        }
        if (!have_version) fail(name, 1, "shader has no #version line");
    }

    // Returns false when the file was already part of this expansion.
    bool include_file(const fs::path &includer, const std::string &includer_name, std::size_t line_no,
                      const std::string &include) {
        std::vector<fs::path> roots{includer.parent_path()};
        roots.insert(roots.end(), include_dirs_.begin(), include_dirs_.end());
        for (const fs::path &root : roots) {
            const fs::path candidate = root / include;
            std::error_code ec;
            if (!fs::is_regular_file(candidate, ec)) continue;
            if (!seen_.insert(canonical(candidate)).second) return false;
            const std::string text = read_file(candidate);
            out_.files.push_back((root_label(root) / include).lexically_normal().generic_string());
            const std::size_t index = out_.files.size() - 1;
            out_.text += "#line " + std::to_string(index * k_lines_per_file + 1 - line_base_) + " " +
                         std::to_string(index) + "\n";
            emit_file(candidate, index, text, nullptr);
            return true;
        }
        std::string searched;
        for (const fs::path &root : roots)
            searched += (searched.empty() ? "" : ", ") + (root.empty() ? std::string(".") : root.string());
        fail(includer_name, line_no, "cannot find include \"" + include + "\" (searched: " + searched + ")");
    }

    // Before GLSL 3.30 (desktop), "#line N" numbered the directive itself, so the next line was N+1.
    void set_line_base(std::string_view version_rest) {
        int version = 0;
        std::from_chars(version_rest.data(), version_rest.data() + version_rest.size(), version);
        line_base_ = (version != 100 && version < 330) ? 1 : 0;
    }

    const std::vector<fs::path> &include_dirs_;
    ExpandedSource out_;
    std::set<fs::path> seen_;
    std::size_t line_base_ = 0;
};

// "file:line" for a driver's source-string number and (possibly offset) line number.
std::optional<std::string> location(std::string_view number, const std::string &line_text,
                                    const ExpandedSource &source) {
    std::size_t index = 0, line = 0;
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), index);
    if (ec != std::errc() || end != number.data() + number.size()) return std::nullopt;
    std::from_chars(line_text.data(), line_text.data() + line_text.size(), line);
    if (line >= k_lines_per_file) {
        index = line / k_lines_per_file;
        line %= k_lines_per_file;
    }
    if (index >= source.files.size()) return std::nullopt;
    return source.files[index] + ":" + std::to_string(line);
}

std::string map_line(const std::string &line, const ExpandedSource &source) {
    // Mesa: "0:12(5): error: x"
    static const std::regex mesa(R"(^(\d+):(\d+)\((\d+)\):\s*(.*)$)");
    // AMD, Intel/Windows, Apple, glslang: "ERROR: 0:12: x"
    static const std::regex tagged(R"(^(ERROR|WARNING|INFO|error|warning|info):\s*(\d+):(\d+):\s*(.*)$)");
    // NVIDIA: "0(12) : error C0000: x"
    static const std::regex nvidia(R"(^(\d+)\((\d+)\)\s*:\s*(.*)$)");

    std::smatch m;
    if (std::regex_match(line, m, mesa)) {
        if (const auto where = location(m.str(1), m.str(2), source)) return *where + ":" + m.str(3) + ": " + m.str(4);
    } else if (std::regex_match(line, m, tagged)) {
        if (const auto where = location(m.str(2), m.str(3), source)) {
            std::string severity = m.str(1);
            for (char &c : severity) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            return *where + ": " + severity + ": " + m.str(4);
        }
    } else if (std::regex_match(line, m, nvidia)) {
        if (const auto where = location(m.str(1), m.str(2), source)) return *where + ": " + m.str(3);
    }
    return line;
}

} // namespace

ExpandedSource expand(const std::filesystem::path &file, const std::vector<std::filesystem::path> &include_dirs,
                      const std::string &defines) {
    return Expander(include_dirs).run(file, defines);
}

std::string map_log(const std::string &log, const ExpandedSource &source) {
    std::string result;
    std::size_t start = 0;
    while (start < log.size()) {
        std::size_t end = log.find('\n', start);
        const bool newline = end != std::string::npos;
        if (!newline) end = log.size();
        std::string line = log.substr(start, end - start);
        const bool cr = !line.empty() && line.back() == '\r';
        if (cr) line.pop_back();
        result += map_line(line, source) + (cr ? "\r" : "") + (newline ? "\n" : "");
        start = end + 1;
    }
    return result;
}

namespace {

std::string code_only(const std::string &text) {
    std::string code;
    bool in_comment = false;
    for (const auto &line : split_lines(text)) code += strip_comments(line, in_comment) + "\n";
    return code;
}

// Names a file declares: macros, structs, blocks' members, and functions and globals at file
// scope; only the SDK's prefixes count, so a plugin's own names are never hinted at.
std::set<std::string> sdk_declarations(const std::string &code) {
    static const std::regex declaration(
        R"((?:#define|\bstruct)\s+((?:atoll_|Atoll)\w*))"                              // macro, struct
        R"(|^\s*(?!return\b|else\b)(?:\w+\s+)+((?:atoll_|Atoll)\w*)\s*(?:\(|\[|;|=))", // function, global, member
        std::regex::multiline);
    std::set<std::string> out;
    for (std::sregex_iterator it(code.begin(), code.end(), declaration), end; it != end; ++it)
        out.insert((*it)[1].matched ? (*it)[1].str() : (*it)[2].str());
    return out;
}

} // namespace

std::string missing_include_hints(const ExpandedSource &source, const std::vector<fs::path> &include_dirs) {
    const std::string code = code_only(source.text);
    const auto declared = sdk_declarations(code);
    static const std::regex name(R"(\b(?:atoll_|Atoll)\w*)");
    std::set<std::string> missing;
    for (std::sregex_iterator it(code.begin(), code.end(), name), end; it != end; ++it)
        if (!declared.count(it->str())) missing.insert(it->str());
    if (missing.empty()) return {};
    std::string hints;
    std::set<std::string> seen;
    for (const auto &dir : include_dirs) {
        std::error_code ec;
        std::vector<fs::path> files;
        for (const auto &e : fs::directory_iterator(dir / "atoll", ec))
            if (e.path().extension() == ".glsl") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const auto &file : files) {
            const std::string include = "atoll/" + file.filename().string();
            std::string text;
            try {
                text = read_file(file);
            } catch (const ShaderSourceError &) {
                continue;
            }
            for (const auto &n : sdk_declarations(code_only(text)))
                if (missing.count(n) && seen.insert(n).second)
                    hints += "hint: '" + n + "' is declared in " + include +
                             ", which this shader does not include: add #include \"" + include + "\"\n";
        }
    }
    while (!hints.empty() && hints.back() == '\n') hints.pop_back();
    return hints;
}

} // namespace atl::shader
