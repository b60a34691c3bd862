// The program cache (gl/program_cache.hpp) on the real driver: a program stored by one build is
// loaded by the next and computes the same; damaged, truncated and foreign files are misses
// that get replaced; another text is another entry; no folder, no files; and through the CLI a
// second `atoll render` loads every program and writes the same image.
#include "gl_test_support.hpp"

#include "gl/program_cache.hpp"
#include "gl/shader_program.hpp"
#include "image/image.hpp"

#include <glad/gl.h>

#include <cstdlib>
#include <fstream>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {
struct TempDir {
    fs::path path = fs::temp_directory_path() /
                    ("atoll-program-cache-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
    std::vector<fs::path> files() const {
        std::vector<fs::path> out;
        if (fs::exists(path / "cache"))
            for (const auto &e : fs::directory_iterator(path / "cache")) out.push_back(e.path());
        return out;
    }
    static inline int counter = 0;
};

// A compute program that writes 8 values of `scale * i + OFFSET`: what it computes shows which
// text it was built from.
// `offset_times` multiplies OFFSET in the source itself, so an edited file computes otherwise.
fs::path write_shader(const TempDir &dir, const std::string &offset_times = "1.0") {
    const fs::path file = dir.path / "values.comp";
    std::ofstream(file)
        << "#version 450 core\nlayout(local_size_x = 8) in;\n"
           "layout(std430, binding = 0) buffer Out { float v[]; };\nuniform float scale;\n"
           "void main() { v[gl_LocalInvocationIndex] = scale * float(gl_LocalInvocationIndex) + OFFSET * "
        << offset_times << "; }\n";
    return file;
}

std::vector<float> run(uint32_t program) {
    GLuint buffer = 0;
    glCreateBuffers(1, &buffer);
    glNamedBufferStorage(buffer, 8 * sizeof(float), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffer);
    glProgramUniform1f(program, glGetUniformLocation(program, "scale"), 2.0f);
    glUseProgram(program);
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> values(8);
    glGetNamedBufferSubData(buffer, 0, 8 * sizeof(float), values.data());
    glUseProgram(0);
    glDeleteBuffers(1, &buffer);
    return values;
}

uint32_t build(const fs::path &file, const std::string &offset, atl::gl::ProgramCache &cache) {
    std::string log;
    const uint32_t p =
        atl::gl::build_program({{ATOLL_STAGE_COMPUTE, file, "#define OFFSET " + offset + "\n"}}, {}, log, &cache);
    EXPECT_NE(p, 0u) << log;
    return p;
}

std::vector<float> expected(float offset) {
    std::vector<float> v;
    for (int i = 0; i < 8; ++i) v.push_back(2.0f * float(i) + offset);
    return v;
}
} // namespace

TEST(ProgramCacheGLTest, AStoredProgramIsLoadedAndComputesTheSame) {
    TempDir dir;
    const auto file = write_shader(dir);
    atl::gl::ProgramCache cache(dir.path / "cache");
    const auto before = atl::gl::build_stats().from_cache;
    const uint32_t compiled = build(file, "0.5", cache);
    EXPECT_EQ(atl::gl::build_stats().from_cache, before);
    ASSERT_EQ(dir.files().size(), 1u);
    EXPECT_EQ(run(compiled), expected(0.5f));
    const uint32_t loaded = build(file, "0.5", cache);
    EXPECT_EQ(atl::gl::build_stats().from_cache, before + 1);
    EXPECT_EQ(run(loaded), expected(0.5f));
    // Another cache object on the same folder (a later process) finds it too.
    atl::gl::ProgramCache later(dir.path / "cache");
    const uint32_t again = build(file, "0.5", later);
    EXPECT_EQ(atl::gl::build_stats().from_cache, before + 2);
    EXPECT_EQ(run(again), expected(0.5f));
    for (uint32_t p : {compiled, loaded, again}) glDeleteProgram(p);
}

TEST(ProgramCacheGLTest, AnotherTextIsAnotherEntry) {
    TempDir dir;
    const auto file = write_shader(dir);
    atl::gl::ProgramCache cache(dir.path / "cache");
    const uint32_t a = build(file, "0.5", cache), b = build(file, "7.0", cache);
    EXPECT_EQ(dir.files().size(), 2u);
    EXPECT_EQ(run(a), expected(0.5f));
    EXPECT_EQ(run(b), expected(7.0f));
    // The source file itself changes: a new entry, never the old program.
    write_shader(dir, "3.0");
    const uint32_t c = build(file, "0.5", cache);
    EXPECT_EQ(dir.files().size(), 3u);
    EXPECT_EQ(run(c), expected(1.5f));
    for (uint32_t p : {a, b, c}) glDeleteProgram(p);
}

TEST(ProgramCacheGLTest, DamagedTruncatedAndForeignFilesAreMissesThatGetReplaced) {
    TempDir dir;
    const auto file = write_shader(dir);
    atl::gl::ProgramCache cache(dir.path / "cache");
    glDeleteProgram(build(file, "0.5", cache));
    ASSERT_EQ(dir.files().size(), 1u);
    const fs::path entry = dir.files()[0];
    std::string good;
    {
        std::ifstream in(entry, std::ios::binary);
        good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::string flipped = good;
    flipped[flipped.size() - 100] ^= 0x5a; // inside the driver's binary: its checksum catches it
    std::string foreign = good;
    const size_t at = foreign.find("llvmpipe");
    if (at != std::string::npos) foreign[at] = 'L'; // another driver's identity
    for (const std::string &bad : {std::string("garbage"), good.substr(0, good.size() / 2), flipped, foreign,
                                   good + "trailing", std::string()}) {
        std::ofstream(entry, std::ios::binary | std::ios::trunc) << bad;
        const auto hits = atl::gl::build_stats().from_cache;
        const uint32_t p = build(file, "0.5", cache);
        EXPECT_EQ(run(p), expected(0.5f)) << bad.size() << " bytes";
        glDeleteProgram(p);
        EXPECT_EQ(atl::gl::build_stats().from_cache, hits) << bad.size() << " bytes: not a miss";
        // Replaced: the next build is a hit again.
        const uint32_t q = build(file, "0.5", cache);
        EXPECT_EQ(run(q), expected(0.5f));
        glDeleteProgram(q);
    }
    EXPECT_EQ(dir.files().size(), 1u) << "no temporary files left behind";
}

TEST(ProgramCacheGLTest, WithoutAFolderNothingIsWritten) {
    TempDir dir;
    const auto file = write_shader(dir);
    atl::gl::ProgramCache off({});
    EXPECT_FALSE(off.enabled());
    const uint32_t p = build(file, "0.5", off);
    EXPECT_EQ(run(p), expected(0.5f));
    glDeleteProgram(p);
    EXPECT_TRUE(dir.files().empty());

    setenv("ATOLL_PROGRAM_CACHE", "off", 1);
    EXPECT_TRUE(atl::gl::default_program_cache_dir().empty());
    setenv("ATOLL_PROGRAM_CACHE", "/somewhere/programs", 1);
    EXPECT_EQ(atl::gl::default_program_cache_dir(), fs::path("/somewhere/programs"));
    unsetenv("ATOLL_PROGRAM_CACHE");
    setenv("XDG_CACHE_HOME", "/xdg", 1);
    EXPECT_EQ(atl::gl::default_program_cache_dir(), fs::path("/xdg/atoll/programs"));
    unsetenv("XDG_CACHE_HOME");
    setenv("HOME", "/home/someone", 1);
    EXPECT_EQ(atl::gl::default_program_cache_dir(), fs::path("/home/someone/.cache/atoll/programs"));
}

// As a user runs it: the second render loads every program it builds and writes the same image.
TEST(ProgramCacheGLTest, ASecondRenderLoadsEveryProgram) {
    TempDir dir;
    const std::string env = "ATOLL_STARTUP_TIMES=1 ATOLL_PROGRAM_CACHE=" + (dir.path / "cache").string();
    auto render = [&](const std::string &out) {
        const auto r = run_atoll("render " + (source_dir() / "scenes/sky.json").string() + " --size 64x36 -o " +
                                     (dir.path / out).string(),
                                 env);
        EXPECT_EQ(r.status, 0) << r.output;
        return r.output;
    };
    auto count = [](const std::string &text, const std::string &before) {
        const size_t at = text.find(before);
        return at == std::string::npos ? -1 : std::atoi(text.c_str() + text.rfind(' ', at - 2) + 1);
    };
    const std::string first = render("first.png"), second = render("second.png");
    EXPECT_FALSE(dir.files().empty());
    const int programs = count(second, " programs (");
    EXPECT_GT(programs, 0) << second;
    EXPECT_EQ(count(first, " of them from the program cache"), 0) << first;
    EXPECT_EQ(count(second, " of them from the program cache"), programs) << second;
    const auto a = atl::image::read_image((dir.path / "first.png").string());
    const auto b = atl::image::read_image((dir.path / "second.png").string());
    EXPECT_EQ(a.pixels, b.pixels);
}
