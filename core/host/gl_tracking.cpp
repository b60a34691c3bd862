#include "host/gl_tracking.hpp"

#include <glad/gl.h>

#include <cstring>

namespace atl::host {
namespace {
thread_local GlLedger *t_ledger = nullptr;

template <GlObject T>
void record(GLsizei n, const GLuint *names) {
    if (t_ledger && names)
        for (GLsizei k = 0; k < n; ++k) t_ledger->add(T, names[k]);
}
template <GlObject T>
void forget(GLsizei n, const GLuint *names) {
    if (t_ledger && names)
        for (GLsizei k = 0; k < n; ++k) t_ledger->remove(T, names[k]);
}

// The context's own entry points, resolved when a plugin asks for the wrapper. Wrappers never
// call through glad's globals: in a static build plugins share the host's glad, whose globals
// then hold the wrappers themselves.
#define ATOLL_REAL(fn) decltype(fn) real_##fn = nullptr;

// Wrappers for glGen*/glCreate*/glDelete* of one object type.
#define ATOLL_TRACK_ARRAY(TYPE, Gen, Create, Delete)                                                                   \
    decltype(Gen) real_##Gen = nullptr;                                                                                \
    decltype(Create) real_##Create = nullptr;                                                                          \
    decltype(Delete) real_##Delete = nullptr;                                                                          \
    void GLAD_API_PTR w_##Gen(GLsizei n, GLuint *names) {                                                              \
        real_##Gen(n, names);                                                                                          \
        record<GlObject::TYPE>(n, names);                                                                              \
    }                                                                                                                  \
    void GLAD_API_PTR w_##Create(GLsizei n, GLuint *names) {                                                           \
        real_##Create(n, names);                                                                                       \
        record<GlObject::TYPE>(n, names);                                                                              \
    }                                                                                                                  \
    void GLAD_API_PTR w_##Delete(GLsizei n, const GLuint *names) {                                                     \
        forget<GlObject::TYPE>(n, names);                                                                              \
        real_##Delete(n, names);                                                                                       \
    }

ATOLL_TRACK_ARRAY(buffer, glGenBuffers, glCreateBuffers, glDeleteBuffers)
ATOLL_TRACK_ARRAY(vertex_array, glGenVertexArrays, glCreateVertexArrays, glDeleteVertexArrays)
ATOLL_TRACK_ARRAY(framebuffer, glGenFramebuffers, glCreateFramebuffers, glDeleteFramebuffers)
ATOLL_TRACK_ARRAY(renderbuffer, glGenRenderbuffers, glCreateRenderbuffers, glDeleteRenderbuffers)
ATOLL_TRACK_ARRAY(sampler, glGenSamplers, glCreateSamplers, glDeleteSamplers)
ATOLL_TRACK_ARRAY(program_pipeline, glGenProgramPipelines, glCreateProgramPipelines, glDeleteProgramPipelines)
ATOLL_TRACK_ARRAY(transform_feedback, glGenTransformFeedbacks, glCreateTransformFeedbacks, glDeleteTransformFeedbacks)
#undef ATOLL_TRACK_ARRAY

ATOLL_REAL(glGenQueries)
ATOLL_REAL(glDeleteQueries)
ATOLL_REAL(glGenTextures)
ATOLL_REAL(glCreateTextures)
ATOLL_REAL(glDeleteTextures)
ATOLL_REAL(glCreateQueries)
ATOLL_REAL(glCreateProgram)
ATOLL_REAL(glDeleteProgram)
ATOLL_REAL(glCreateShaderProgramv)
ATOLL_REAL(glCreateShader)
ATOLL_REAL(glDeleteShader)

void GLAD_API_PTR w_glGenQueries(GLsizei n, GLuint *names) {
    real_glGenQueries(n, names);
    record<GlObject::query>(n, names);
}
void GLAD_API_PTR w_glDeleteQueries(GLsizei n, const GLuint *names) {
    forget<GlObject::query>(n, names);
    real_glDeleteQueries(n, names);
}

// Textures and queries have a target argument on their glCreate* form.
void GLAD_API_PTR w_glGenTextures(GLsizei n, GLuint *names) {
    real_glGenTextures(n, names);
    record<GlObject::texture>(n, names);
}
void GLAD_API_PTR w_glCreateTextures(GLenum target, GLsizei n, GLuint *names) {
    real_glCreateTextures(target, n, names);
    record<GlObject::texture>(n, names);
}
void GLAD_API_PTR w_glDeleteTextures(GLsizei n, const GLuint *names) {
    forget<GlObject::texture>(n, names);
    real_glDeleteTextures(n, names);
}
void GLAD_API_PTR w_glCreateQueries(GLenum target, GLsizei n, GLuint *names) {
    real_glCreateQueries(target, n, names);
    record<GlObject::query>(n, names);
}
GLuint GLAD_API_PTR w_glCreateProgram() {
    GLuint p = real_glCreateProgram();
    if (t_ledger) t_ledger->add(GlObject::program, p);
    return p;
}
void GLAD_API_PTR w_glDeleteProgram(GLuint p) {
    if (t_ledger) t_ledger->remove(GlObject::program, p);
    real_glDeleteProgram(p);
}
GLuint GLAD_API_PTR w_glCreateShaderProgramv(GLenum type, GLsizei count, const GLchar *const *s) {
    GLuint p = real_glCreateShaderProgramv(type, count, s);
    if (t_ledger) t_ledger->add(GlObject::program, p);
    return p;
}
GLuint GLAD_API_PTR w_glCreateShader(GLenum type) {
    GLuint s = real_glCreateShader(type);
    if (t_ledger) t_ledger->add(GlObject::shader, s);
    return s;
}
void GLAD_API_PTR w_glDeleteShader(GLuint s) {
    if (t_ledger) t_ledger->remove(GlObject::shader, s);
    real_glDeleteShader(s);
}

struct Wrapper {
    const char *name;
    gl::ProcAddress proc;
    void **real; // where the wrapper finds the context's entry point
};

#define W(fn)                                                                                                          \
    { #fn, reinterpret_cast < gl::ProcAddress>(&w_##fn), reinterpret_cast < void **>(&real_##fn) }
const Wrapper k_wrappers[] = {
    W(glGenBuffers),
    W(glCreateBuffers),
    W(glDeleteBuffers),
    W(glGenVertexArrays),
    W(glCreateVertexArrays),
    W(glDeleteVertexArrays),
    W(glGenFramebuffers),
    W(glCreateFramebuffers),
    W(glDeleteFramebuffers),
    W(glGenRenderbuffers),
    W(glCreateRenderbuffers),
    W(glDeleteRenderbuffers),
    W(glGenSamplers),
    W(glCreateSamplers),
    W(glDeleteSamplers),
    W(glGenProgramPipelines),
    W(glCreateProgramPipelines),
    W(glDeleteProgramPipelines),
    W(glGenTransformFeedbacks),
    W(glCreateTransformFeedbacks),
    W(glDeleteTransformFeedbacks),
    W(glGenQueries),
    W(glCreateQueries),
    W(glDeleteQueries),
    W(glGenTextures),
    W(glCreateTextures),
    W(glDeleteTextures),
    W(glCreateProgram),
    W(glDeleteProgram),
    W(glCreateShaderProgramv),
    W(glCreateShader),
    W(glDeleteShader),
};
#undef W
} // namespace

size_t GlLedger::size() const {
    size_t n = 0;
    for (const auto &set : objects_) n += set.size();
    return n;
}

size_t GlLedger::release_all() {
    const size_t n = size();
    for (int t = 0; t < static_cast<int>(GlObject::count); ++t) {
        for (GLuint name : objects_[t]) {
            switch (static_cast<GlObject>(t)) {
            case GlObject::buffer: glDeleteBuffers(1, &name); break;
            case GlObject::texture: glDeleteTextures(1, &name); break;
            case GlObject::vertex_array: glDeleteVertexArrays(1, &name); break;
            case GlObject::framebuffer: glDeleteFramebuffers(1, &name); break;
            case GlObject::renderbuffer: glDeleteRenderbuffers(1, &name); break;
            case GlObject::sampler: glDeleteSamplers(1, &name); break;
            case GlObject::query: glDeleteQueries(1, &name); break;
            case GlObject::program_pipeline: glDeleteProgramPipelines(1, &name); break;
            case GlObject::transform_feedback: glDeleteTransformFeedbacks(1, &name); break;
            case GlObject::program: glDeleteProgram(name); break;
            case GlObject::shader: glDeleteShader(name); break;
            case GlObject::count: break;
            }
        }
        objects_[t].clear();
    }
    return n;
}

GlLedger *current_ledger() { return t_ledger; }

LedgerScope::LedgerScope(GlLedger *ledger) : previous_(t_ledger) { t_ledger = ledger; }
LedgerScope::~LedgerScope() { t_ledger = previous_; }

gl::ProcAddress tracking_proc_address(const char *name) {
    if (!name) return nullptr;
    for (const auto &w : k_wrappers)
        if (std::strcmp(w.name, name) == 0) {
            *w.real = reinterpret_cast<void *>(gl::current_proc_address(name));
            return *w.real ? w.proc : nullptr;
        }
    return gl::current_proc_address(name);
}

} // namespace atl::host
