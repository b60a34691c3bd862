// Shader compile errors reach the user as file:line of the file that holds the mistake, also
// when it is inside an #include.
#include "gl_test_support.hpp"

#include "gl/shader_program.hpp"

#include <glad/gl.h>

#include <fstream>

using namespace atl::test;

namespace {
struct TempDir {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("atoll-shader-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    TempDir() { std::filesystem::create_directories(path / "lib"); }
    ~TempDir() { std::filesystem::remove_all(path); }
    void write(const std::string &name, const std::string &text) const { std::ofstream(path / name) << text; }
    static inline int counter = 0;
};
} // namespace

TEST(ShaderProgramGLTest, ErrorInIncludedFileNamesThatFileAndLine) {
    TempDir dir;
    dir.write("lib/helpers.glsl", "float ok() { return 1.0; }\n\nfloat broken() { return undeclared_thing; }\n");
    dir.write("main.frag",
              "#version 450 core\n#include \"helpers.glsl\"\nout vec4 c;\nvoid main() { c = vec4(ok()); }\n");
    std::string log;
    const auto program =
        atl::gl::build_program({{ATOLL_STAGE_FRAGMENT, dir.path / "main.frag", ""}}, {dir.path / "lib"}, log);
    EXPECT_EQ(program, 0u);
    EXPECT_NE(log.find("lib/helpers.glsl:3:25: error: `undeclared_thing' undeclared"), std::string::npos) << log;
    EXPECT_EQ(log.find("main.frag:3:"), std::string::npos) << log;
}

TEST(ShaderProgramGLTest, ErrorAfterIncludeKeepsTopFileLines) {
    TempDir dir;
    dir.write("lib/helpers.glsl", "float ok() { return 1.0; }\n");
    dir.write("main.frag",
              "#version 450 core\n#include \"helpers.glsl\"\nout vec4 c;\nvoid main() { c = vec4(nope); }\n");
    std::string log;
    EXPECT_EQ(atl::gl::build_program({{ATOLL_STAGE_FRAGMENT, dir.path / "main.frag", ""}}, {dir.path / "lib"}, log),
              0u);
    EXPECT_NE(log.find("main.frag:4:24: error: `nope' undeclared"), std::string::npos) << log;
}

TEST(ShaderProgramGLTest, DefinesSelectVariants) {
    TempDir dir;
    dir.write("main.frag", "#version 450 core\nout vec4 c;\nvoid main() {\n#ifndef FEATURE\n  c = "
                           "vec4(missing);\n#else\n  c = vec4(1.0);\n#endif\n}\n");
    std::string log;
    EXPECT_EQ(atl::gl::build_program({{ATOLL_STAGE_FRAGMENT, dir.path / "main.frag", ""}}, {}, log), 0u);
    const auto program =
        atl::gl::build_program({{ATOLL_STAGE_FRAGMENT, dir.path / "main.frag", "#define FEATURE 1\n"}}, {}, log);
    EXPECT_NE(program, 0u) << log;
    glDeleteProgram(program);
}
