/* A plugin in plain C99, against plugin.h alone: proves the ABI needs no C++.
 * It fills scene.color with a grey level, keeps a second pass whose output nobody reads (the
 * host must cull it), and leaves one GL buffer undeleted on purpose (the host must free it). */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <stdio.h>
#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static const atoll_params_suite_v1 *g_params;

typedef struct state {
    atoll_host *host;
    atoll_param_id gray;
    GLuint leaked_buffer;
} state;

static state g_state;

static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    state *s = (state *)user;
    atoll_value v;
    (void)ctx;
    if (g_params->get(s->host, s->gray, &v) != ATOLL_OK) return ATOLL_ERROR;
    glClearColor((float)v.f, (float)v.f, (float)v.f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return ATOLL_OK;
}

static atoll_status unused(void *user, const atoll_pass_context *ctx) {
    state *s = (state *)user;
    (void)ctx;
    g_core->log(s->host, ATOLL_LOG_ERROR, "cplugin.unused executed although nothing reads its output");
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const fill_writes[] = {"scene.color", NULL};
    static const char *const unused_writes[] = {"cplugin.unused", NULL};
    atoll_param_desc gray;
    atoll_resource_desc resource;
    atoll_pass_desc pass;

    if (!gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) {
        g_core->log(host, ATOLL_LOG_ERROR, "cannot load OpenGL");
        return ATOLL_ERROR;
    }
    g_state.host = host;

    memset(&gray, 0, sizeof gray);
    gray.struct_size = sizeof gray;
    gray.name = "gray";
    gray.type = ATOLL_PARAM_FLOAT;
    gray.default_value.f = 0.5;
    gray.min = 0.0;
    gray.max = 1.0;
    gray.description = "Grey level written to scene.color.";
    if (g_registry->add_parameter(host, &gray, &g_state.gray) != ATOLL_OK) return ATOLL_ERROR;

    memset(&resource, 0, sizeof resource);
    resource.struct_size = sizeof resource;
    resource.name = "cplugin.unused";
    resource.format = ATOLL_FORMAT_RGBA8;
    if (g_registry->add_resource(host, &resource) != ATOLL_OK) return ATOLL_ERROR;

    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "cplugin.fill";
    pass.writes = fill_writes;
    pass.execute = fill;
    pass.user = &g_state;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;

    pass.name = "cplugin.unused";
    pass.writes = unused_writes;
    pass.execute = unused;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;

    glCreateBuffers(1, &g_state.leaked_buffer);
    {
        char message[64];
        snprintf(message, sizeof message, "leaked buffer %u", (unsigned)g_state.leaked_buffer);
        g_core->log(host, ATOLL_LOG_INFO, message);
    }
    *user = &g_state;
    return ATOLL_OK;
}

static void shutdown(void *user) { (void)user; }

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static const char *const provides[] = {"test.gray", NULL};
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.cplugin";
    info.name = "C test plugin";
    info.version_major = 1;
    info.version_minor = 2;
    info.version_patch = 3;
    info.provides = provides;
    info.description = "Written in C99; fills scene.color with grey.";
    info.init = init;
    info.shutdown = shutdown;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    g_registry = (const atoll_registry_suite_v1 *)n->get_suite(ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION);
    g_params = (const atoll_params_suite_v1 *)n->get_suite(ATOLL_SUITE_PARAMS, 1u);
    return ATOLL_OK;
}
