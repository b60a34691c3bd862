#include "shader/shader_source.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using atl::shader::expand;
using atl::shader::ExpandedSource;
using atl::shader::map_log;
using atl::shader::missing_include_hints;
using atl::shader::ShaderSourceError;

namespace {

class ShaderSourceTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::random_device rd;
        do {
            dir_ = fs::temp_directory_path() / ("atoll_shader_test_" + std::to_string(rd()) + std::to_string(rd()));
        } while (!fs::create_directories(dir_));
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const fs::path &relative, const std::string &text) {
        const fs::path path = dir_ / relative;
        fs::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    // The error message of expand(), or "" when it did not throw.
    static std::string error_of(const fs::path &file, const std::vector<fs::path> &dirs = {}) {
        try {
            expand(file, dirs);
        } catch (const ShaderSourceError &e) {
            return e.what();
        }
        return "";
    }

    fs::path dir_;
};

// Replays the expanded text the way a GLSL >= 3.30 compiler counts lines and returns
// "file:line" for the first line containing `needle`.
std::string locate(const ExpandedSource &src, const std::string &needle) {
    std::istringstream in(src.text);
    std::size_t line = 1, file = 0;
    for (std::string text; std::getline(in, text);) {
        if (text.rfind("#line ", 0) == 0) {
            std::istringstream(text.substr(6)) >> line >> file;
            // Files own disjoint line ranges too (Mesa often reports source string 0).
            EXPECT_EQ(line / 100000, file) << text;
            line %= 100000;
            continue;
        }
        if (text.find(needle) != std::string::npos) return src.files.at(file) + ":" + std::to_string(line);
        ++line;
    }
    return "<" + needle + " not found>";
}

std::size_t count(const std::string &text, const std::string &needle) {
    std::size_t n = 0;
    for (auto pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
    return n;
}

} // namespace

TEST_F(ShaderSourceTest, VersionComesFirstThenDefines) {
    const fs::path top = write("top.frag", "// header comment\n/* block\n   comment */\n\n"
                                           "#version 450 core\nvoid main() {} // TOP5\n");
    const ExpandedSource src = expand(top, {}, "#define A 1\n#define B 2");
    EXPECT_EQ(src.text.rfind("#version 450 core\n#define A 1\n#define B 2\n#line 6 0\n", 0), 0u) << src.text;
    ASSERT_EQ(src.files.size(), 1u);
    EXPECT_EQ(src.files[0], top.string());
    EXPECT_EQ(locate(src, "TOP5"), top.string() + ":6");
}

TEST_F(ShaderSourceTest, WithoutDefinesLineNumbersAreUnchanged) {
    const fs::path top = write("top.frag", "#version 450\nfloat a; // L2\n");
    const ExpandedSource src = expand(top, {});
    EXPECT_EQ(src.text, "#version 450\n#line 2 0\nfloat a; // L2\n");
}

TEST_F(ShaderSourceTest, LegacyVersionsUseOldLineSemantics) {
    // Before GLSL 3.30, "#line N" made the *following* line N+1.
    const fs::path top = write("top.vert", "#version 150\nfloat a;\n");
    EXPECT_EQ(expand(top, {}).text.rfind("#version 150\n#line 1 0\n", 0), 0u);
}

TEST_F(ShaderSourceTest, IncludedLinesMapBackToTheirFile) {
    const fs::path top = write("src/top.frag", "#version 450\n#include \"inc.glsl\"\nfloat TOP3;\n");
    write("src/inc.glsl", "// one\n// two\nfloat INC3 = ;\n");
    const ExpandedSource src = expand(top, {});
    ASSERT_EQ(src.files.size(), 2u);
    EXPECT_EQ(src.files[1], "src/inc.glsl");

    EXPECT_EQ(map_log("1:3(7): error: x", src), "src/inc.glsl:3:7: error: x");
    EXPECT_EQ(locate(src, "INC3"), "src/inc.glsl:3");
    EXPECT_EQ(locate(src, "TOP3"), top.string() + ":3");

    // The directive right after the included text restores the includer's next line.
    const auto after = src.text.find("#line", src.text.find("INC3"));
    ASSERT_NE(after, std::string::npos);
    EXPECT_EQ(src.text.substr(after, src.text.find('\n', after) - after), "#line 3 0");
}

TEST_F(ShaderSourceTest, NestedIncludesAndDirectiveSpellings) {
    const fs::path top = write("src/top.frag", "#version 450\n  #  include   <a.glsl>  // why\n"
                                               "float TOP3;\n");
    write("src/a.glsl", "float A1;\n#include \"sub/b.glsl\" /* c */\nfloat A3;\n");
    write("src/sub/b.glsl", "\n\nfloat B3;\n");
    const ExpandedSource src = expand(top, {});
    EXPECT_EQ(src.files, (std::vector<std::string>{top.string(), "src/a.glsl", "src/sub/b.glsl"}));
    EXPECT_EQ(locate(src, "A1"), "src/a.glsl:1");
    EXPECT_EQ(locate(src, "B3"), "src/sub/b.glsl:3");
    EXPECT_EQ(locate(src, "A3"), "src/a.glsl:3");
    EXPECT_EQ(locate(src, "TOP3"), top.string() + ":3");
    EXPECT_EQ(map_log("2:3(1): error: y", src), "src/sub/b.glsl:3:1: error: y");
}

TEST_F(ShaderSourceTest, IncludesInCommentsAreIgnored) {
    const fs::path top = write("top.frag", "#version 450\n// #include \"nope.glsl\"\n"
                                           "/*\n#include \"nope.glsl\"\n*/\nfloat TOP6;\n");
    const ExpandedSource src = expand(top, {});
    EXPECT_EQ(src.files.size(), 1u);
    EXPECT_EQ(locate(src, "TOP6"), top.string() + ":6");
}

TEST_F(ShaderSourceTest, BlockCommentOpenedOnIncludeLineStaysOpen) {
    const fs::path top = write("top.frag", "#version 450\n#include \"a.glsl\" /* open\n"
                                           "still comment */ float TOP3;\n");
    write("a.glsl", "float A1;\n");
    const ExpandedSource src = expand(top, {});
    EXPECT_EQ(locate(src, "TOP3"), top.string() + ":3");
    EXPECT_NE(src.text.find("/*\nstill comment */"), std::string::npos) << src.text;
}

TEST_F(ShaderSourceTest, SearchOrderIsRelativeFirstThenIncludeDirsInOrder) {
    const fs::path top = write("src/top.frag", "#version 450\n#include \"x.glsl\"\n#include \"y.glsl\"\n"
                                               "#include \"lib/z.glsl\"\n");
    write("src/x.glsl", "float X_SRC;\n");
    write("inc1/x.glsl", "float X_INC1;\n");
    write("inc1/y.glsl", "float Y_INC1;\n");
    write("inc2/y.glsl", "float Y_INC2;\n");
    write("inc2/lib/z.glsl", "float Z_INC2;\n");
    const ExpandedSource src = expand(top, {dir_ / "inc1", dir_ / "inc2/"});
    EXPECT_NE(src.text.find("X_SRC"), std::string::npos);
    EXPECT_EQ(src.text.find("X_INC1"), std::string::npos);
    EXPECT_NE(src.text.find("Y_INC1"), std::string::npos);
    EXPECT_EQ(src.text.find("Y_INC2"), std::string::npos);
    EXPECT_EQ(src.files, (std::vector<std::string>{top.string(), "src/x.glsl", "inc1/y.glsl", "inc2/lib/z.glsl"}));
}

TEST_F(ShaderSourceTest, EachFileIsIncludedOnce) {
    const fs::path top = write("top.frag", "#version 450\n#include \"a.glsl\"\n#include \"b.glsl\"\n"
                                           "#include \"sub/../a.glsl\"\n#include \"top.frag\"\n"
                                           "float TOP6;\n");
    write("a.glsl", "#include \"a.glsl\"\n#include \"common.glsl\"\n#include \"b.glsl\"\nfloat A4;\n");
    write("b.glsl", "#include \"a.glsl\"\n#include \"common.glsl\"\nfloat B3;\n");
    write("common.glsl", "float COMMON;\n");
    fs::create_directories(dir_ / "sub");
    const ExpandedSource src = expand(top, {});
    EXPECT_EQ(count(src.text, "COMMON"), 1u);
    EXPECT_EQ(count(src.text, "A4"), 1u);
    EXPECT_EQ(count(src.text, "B3"), 1u);
    EXPECT_EQ(count(src.text, "#version"), 1u);
    EXPECT_EQ(src.files.size(), 4u);
    // Skipped includes keep their line, so numbering stays right without extra directives.
    const std::string label = dir_.filename().string();
    EXPECT_EQ(locate(src, "A4"), label + "/a.glsl:4");
    EXPECT_EQ(locate(src, "B3"), label + "/b.glsl:3");
    EXPECT_EQ(locate(src, "TOP6"), top.string() + ":6");
}

TEST_F(ShaderSourceTest, MissingIncludeNamesLocationAndSearchedDirs) {
    const fs::path top = write("src/top.frag", "#version 450\n\n#include \"nope.glsl\"\n");
    const std::string error = error_of(top, {dir_ / "inc1", dir_ / "inc2"});
    EXPECT_NE(error.find(top.string() + ":3: cannot find include \"nope.glsl\" (searched: " + (dir_ / "src").string() +
                         ", " + (dir_ / "inc1").string() + ", " + (dir_ / "inc2").string() + ")"),
              std::string::npos)
        << error;

    // Errors after an include still name the includer correctly.
    write("src/ok.glsl", "float OK;\n");
    write("src/top3.frag", "#version 450\n#include \"ok.glsl\"\n#include \"gone.glsl\"\n");
    EXPECT_EQ(error_of(dir_ / "src/top3.frag").rfind((dir_ / "src/top3.frag").string() + ":3: ", 0), 0u);

    write("src/a.glsl", "float A;\n#include <gone.glsl>\n");
    write("src/top2.frag", "#version 450\n#include \"a.glsl\"\n");
    EXPECT_EQ(error_of(dir_ / "src/top2.frag").rfind("src/a.glsl:2: cannot find include \"gone.glsl\"", 0), 0u);
}

TEST_F(ShaderSourceTest, TopFileNeedsVersion) {
    const fs::path top = write("top.frag", "// comment\n\nvoid main() {}\n#version 450\n");
    EXPECT_EQ(error_of(top), top.string() + ":1: shader has no #version line");
    EXPECT_EQ(error_of(write("empty.frag", "")), (dir_ / "empty.frag").string() + ":1: shader has no #version line");
    EXPECT_NE(error_of(write("twice.frag", "#version 450\n#version 450\n")).find("twice.frag:2:"), std::string::npos);
}

TEST_F(ShaderSourceTest, IncludedFileMustNotHaveVersion) {
    const fs::path top = write("src/top.frag", "#version 450\n#include \"a.glsl\"\n");
    write("src/a.glsl", "// fine\n#version 450\n");
    const std::string error = error_of(top);
    EXPECT_EQ(error.rfind("src/a.glsl:2: ", 0), 0u) << error;
    EXPECT_NE(error.find("#version"), std::string::npos);
}

TEST_F(ShaderSourceTest, MalformedIncludeIsAnError) {
    const fs::path top = write("top.frag", "#version 450\n#include nope.glsl\n");
    EXPECT_EQ(error_of(top), top.string() + ":2: malformed #include directive");
}

TEST_F(ShaderSourceTest, UnreadableFileIsNamed) {
    const fs::path missing = dir_ / "missing.frag";
    EXPECT_NE(error_of(missing).find(missing.string()), std::string::npos);
    EXPECT_THROW(expand(dir_, {}), ShaderSourceError); // a folder is not a shader
}

TEST_F(ShaderSourceTest, MapLogRewritesKnownFormats) {
    ExpandedSource src;
    src.files = {"top.frag", "shaders/atoll/common.glsl"};
    EXPECT_EQ(map_log("0:12(5): error: `foo' undeclared", src), "top.frag:12:5: error: `foo' undeclared");
    EXPECT_EQ(map_log("ERROR: 1:12: 'foo' : undeclared identifier", src),
              "shaders/atoll/common.glsl:12: error: 'foo' : undeclared identifier");
    EXPECT_EQ(map_log("WARNING: 0:3: unused", src), "top.frag:3: warning: unused");
    EXPECT_EQ(map_log("0(12) : error C0000: syntax error", src), "top.frag:12: error C0000: syntax error");
    EXPECT_EQ(map_log("1:2(3): warning: w\r\n0(4) : error C1: e\n", src),
              "shaders/atoll/common.glsl:2:3: warning: w\r\ntop.frag:4: error C1: e\n");
}

TEST_F(ShaderSourceTest, MapLogKeepsUnknownLines) {
    ExpandedSource src;
    src.files = {"top.frag"};
    const std::string log = "Shader compile failed:\n\n7:12(5): error: unknown source\n"
                            "ERROR: 2:1: also unknown\n3(4) : error C1: nope\n"
                            "99999999999999999999999:1(1): error: overflow\nERROR: 1 compilation errors.";
    EXPECT_EQ(map_log(log, src), log);
    EXPECT_EQ(map_log("", src), "");
}

TEST_F(ShaderSourceTest, MissingIncludeHintsNameTheFileThatDeclaresTheName) {
    write("lib/atoll/types.glsl", "struct AtollThing { vec3 atoll_value; };\n#define ATOLL_TYPES 1\n");
    write("lib/atoll/funcs.glsl", "// uses AtollThing\nvec3 atoll_shade_thing(AtollThing t) { return t.atoll_value; }\n"
                                  "const float atoll_scale = 2.0;\n");
    const std::vector<fs::path> dirs = {dir_ / "lib"};
    // The type without its include: a syntax error to the compiler, a named include here.
    auto src = expand(write("a.frag", "#version 450\nAtollThing t;\nvoid main() {}\n"), dirs);
    EXPECT_EQ(missing_include_hints(src, dirs),
              "hint: 'AtollThing' is declared in atoll/types.glsl, which this shader does not include: "
              "add #include \"atoll/types.glsl\"");
    // A call and a constant from another file, after a return; the included type is not hinted.
    src = expand(write("b.frag", "#version 450\n#include \"atoll/types.glsl\"\nout vec4 c;\n"
                                 "vec3 f(AtollThing t) { return atoll_shade_thing(t) * atoll_scale; }\n"
                                 "void main() { c = vec4(0); }\n"),
                 dirs);
    EXPECT_EQ(missing_include_hints(src, dirs),
              "hint: 'atoll_scale' is declared in atoll/funcs.glsl, which this shader does not include: add "
              "#include \"atoll/funcs.glsl\"\nhint: 'atoll_shade_thing' is declared in atoll/funcs.glsl, which "
              "this shader does not include: add #include \"atoll/funcs.glsl\"");
    // Everything included, names in comments, and a plugin's own names: nothing to say.
    src = expand(write("c.frag", "#version 450\n#include \"atoll/types.glsl\"\n#include \"atoll/funcs.glsl\"\n"
                                 "// atoll_missing_in_a_comment\nfloat mine = atoll_scale; void main() {}\n"),
                 dirs);
    EXPECT_EQ(missing_include_hints(src, dirs), "");
    src = expand(write("d.frag", "#version 450\nfloat atoll_unknown_to_the_sdk(); void main() {}\n"), dirs);
    EXPECT_EQ(missing_include_hints(src, dirs), "");
}

// The shared library as installed: lights_block.glsl's light type lives in lighting.glsl.
TEST_F(ShaderSourceTest, LightsBlockWithoutLightingNamesLightingGlsl) {
    const std::vector<fs::path> dirs = {ATOLL_SHADER_SOURCE_DIR};
    const auto src = expand(write("lit.frag", "#version 450\n#define ATOLL_LIGHTS\n#include \"atoll/common.glsl\"\n"
                                              "#include \"atoll/lights_block.glsl\"\nvoid main() {}\n"),
                            dirs);
    EXPECT_NE(missing_include_hints(src, dirs).find("'AtollLight' is declared in atoll/lighting.glsl"),
              std::string::npos)
        << missing_include_hints(src, dirs);
}
