#include "gl/shader_program.hpp"

#include "gl/program_cache.hpp"

#include "shader/shader_source.hpp"

#include <glad/gl.h>

#include <chrono>

namespace atl::gl {
namespace {
BuildStats g_build_stats; // GL runs on one thread
GLenum gl_stage(atoll_shader_stage s) {
    switch (s) {
    case ATOLL_STAGE_VERTEX: return GL_VERTEX_SHADER;
    case ATOLL_STAGE_FRAGMENT: return GL_FRAGMENT_SHADER;
    case ATOLL_STAGE_GEOMETRY: return GL_GEOMETRY_SHADER;
    case ATOLL_STAGE_TESS_CONTROL: return GL_TESS_CONTROL_SHADER;
    case ATOLL_STAGE_TESS_EVALUATION: return GL_TESS_EVALUATION_SHADER;
    case ATOLL_STAGE_COMPUTE: return GL_COMPUTE_SHADER;
    default: return GL_NONE;
    }
}

std::string info_log(GLuint object, bool program) {
    GLint length = 0;
    program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string text(static_cast<size_t>(std::max(length, 0)), '\0');
    if (length > 0)
        program ? glGetProgramInfoLog(object, length, nullptr, text.data())
                : glGetShaderInfoLog(object, length, nullptr, text.data());
    while (!text.empty() && (text.back() == '\0' || text.back() == '\n')) text.pop_back();
    return text;
}
} // namespace

uint32_t build_program(const std::vector<StageSource> &stages, const std::vector<std::filesystem::path> &include_dirs,
                       std::string &log, ProgramCache *cache) {
    log.clear();
    const auto start = std::chrono::steady_clock::now();
    struct Count { // on every return path
        std::chrono::steady_clock::time_point start;
        size_t stages;
        ~Count() {
            ++g_build_stats.programs;
            g_build_stats.stages += static_cast<uint32_t>(stages);
            g_build_stats.ms +=
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        }
    } count{start, stages.size()};
    bool ok = !stages.empty();
    if (!ok) log = "a program needs at least one shader stage";
    // Every stage is expanded (and compiled) even after one fails, so the log names them all.
    std::vector<std::pair<const StageSource *, shader::ExpandedSource>> sources;
    std::string key; // what is compiled, stage by stage: the program cache's key
    for (const auto &stage : stages) {
        try {
            sources.emplace_back(&stage, shader::expand(stage.file, include_dirs, stage.defines));
            key += std::to_string(stage.stage) + "\n" + sources.back().second.text + "\n";
        } catch (const shader::ShaderSourceError &e) {
            log += std::string(e.what()) + "\n";
            ok = false;
        }
    }
    if (ok && cache) {
        if (const GLuint cached = cache->load(key)) {
            ++g_build_stats.from_cache;
            return cached;
        }
    }
    std::vector<GLuint> shaders;
    for (const auto &[stage_ptr, source] : sources) {
        const StageSource &stage = *stage_ptr;
        const GLuint s = glCreateShader(gl_stage(stage.stage));
        const char *text = source.text.c_str();
        glShaderSource(s, 1, &text, nullptr);
        glCompileShader(s);
        GLint compiled = GL_FALSE;
        glGetShaderiv(s, GL_COMPILE_STATUS, &compiled);
        const std::string stage_log = info_log(s, false);
        if (!stage_log.empty()) log += shader::map_log(stage_log, source) + "\n";
        if (!compiled) {
            if (const auto hints = shader::missing_include_hints(source, include_dirs); !hints.empty())
                log += hints + "\n";
            log += stage.file.string() + ": compilation failed\n";
            ok = false;
        }
        shaders.push_back(s);
    }
    GLuint program = 0;
    if (ok) {
        program = glCreateProgram();
        for (GLuint s : shaders) glAttachShader(program, s);
        if (cache && cache->enabled()) glProgramParameteri(program, GL_PROGRAM_BINARY_RETRIEVABLE_HINT, GL_TRUE);
        glLinkProgram(program);
        GLint linked = GL_FALSE;
        glGetProgramiv(program, GL_LINK_STATUS, &linked);
        const std::string link_log = info_log(program, true);
        if (!link_log.empty()) log += "link: " + link_log + "\n";
        for (GLuint s : shaders) glDetachShader(program, s);
        if (!linked) {
            glDeleteProgram(program);
            program = 0;
        }
    }
    for (GLuint s : shaders) glDeleteShader(s);
    if (program && cache) program = cache->store(key, program);
    while (!log.empty() && log.back() == '\n') log.pop_back();
    return program;
}

BuildStats build_stats() { return g_build_stats; }

} // namespace atl::gl
