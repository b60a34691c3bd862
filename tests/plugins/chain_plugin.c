/* Test-only plugin: one stage of the post-processing chain, built twice. CHAIN_POST writes
 * post.color (RGBA16F, a flat HDR value); CHAIN_DISPLAY writes display.color (RGBA8, mid grey as
 * an sRGB-encoded byte 128) and reads post.color when some pass writes it. The host's output
 * choice (the chain's last stage) and the PNG writer's handling of display.color are tested
 * with them (tests/gl/OutputChainGLTest.cpp). */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static atoll_get_suite_fn g_get_suite;

static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    (void)user;
    (void)ctx;
#ifdef CHAIN_POST
    glClearColor(2.0f, 0.25f, 0.0f, 1.0f);
#else
    glClearColor(128.0f / 255.0f, 128.0f / 255.0f, 128.0f / 255.0f, 1.0f);
#endif
    glClear(GL_COLOR_BUFFER_BIT);
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const reads[] = {"scene.color", NULL};
#ifdef CHAIN_POST
    static const char *const writes[] = {"post.color", NULL};
    const atoll_format format = ATOLL_FORMAT_RGBA16F;
#else
    static const char *const writes[] = {"display.color", NULL};
    static const char *const optional[] = {"post.color", NULL};
    const atoll_format format = ATOLL_FORMAT_RGBA8;
#endif
    atoll_resource_desc resource;
    atoll_pass_desc pass;
    atoll_status status;
    g_core = (const atoll_core_suite_v1 *)g_get_suite(ATOLL_SUITE_CORE, 1);
    g_registry = (const atoll_registry_suite_v1 *)g_get_suite(ATOLL_SUITE_REGISTRY, 1);
    if (!g_core || !g_registry || !gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    memset(&resource, 0, sizeof resource);
    resource.struct_size = sizeof resource;
    resource.name = writes[0];
    resource.format = format;
    resource.scale = 1.0f;
    status = g_registry->add_resource(host, &resource);
    if (status != ATOLL_OK) return status;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = writes[0];
    pass.reads = reads;
    pass.writes = writes;
#ifndef CHAIN_POST
    pass.optional_reads = optional;
#endif
    pass.execute = fill;
    *user = NULL;
    return g_registry->add_pass(host, &pass);
}

static const atoll_plugin_info k_info = {sizeof(atoll_plugin_info),
                                         PLUGIN_ID,
                                         "Chain stage",
                                         1,
                                         0,
                                         0,
                                         NULL,
                                         NULL,
                                         "One post-processing chain stage (tests).",
                                         init,
                                         NULL};

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    if (!n) return ATOLL_ERROR_INVALID;
    n->info = &k_info;
    n->abi_version = ATOLL_ABI_VERSION;
    g_get_suite = n->get_suite;
    return ATOLL_OK;
}
