/* A buffer resource and an optional read, as a lighting plugin and a geometry plugin use them.
 * WRITER: declares "test.data" (16 bytes) and a pass that uploads a colour into it.
 * READER: fills scene.color with the colour from "test.data" when it exists, red otherwise. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;

#ifdef WRITER
static atoll_status upload(void *user, const atoll_pass_context *ctx) {
    static const float color[4] = {0.25f, 0.5f, 0.75f, 1.0f};
    uint32_t buffer = ctx->services->buffer(ctx, "test.data");
    (void)user;
    if (!buffer) return ATOLL_ERROR;
    glNamedBufferSubData(buffer, 0, sizeof color, color);
    return ATOLL_OK;
}
#else
static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    float color[4] = {1.0f, 0.0f, 0.0f, 1.0f};
    uint32_t buffer = ctx->services->buffer(ctx, "test.data");
    (void)user;
    /* Asking for an absent resource, or a buffer as a texture, gives 0. */
    if (ctx->services->buffer(ctx, "absent.thing") || ctx->services->texture(ctx, "test.data")) return ATOLL_ERROR;
    if (buffer) glGetNamedBufferSubData(buffer, 0, sizeof color, color);
    glClearColor(color[0], color[1], color[2], color[3]);
    glClear(GL_COLOR_BUFFER_BIT);
    return ATOLL_OK;
}
#endif

static atoll_status init(atoll_host *host, void **user) {
    atoll_pass_desc pass;
    *user = NULL;
    if (!gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
#ifdef WRITER
    {
        static const char *const writes[] = {"test.data", NULL};
        atoll_resource_desc r;
        memset(&r, 0, sizeof r);
        r.struct_size = sizeof r;
        r.name = "test.data";
        r.format = ATOLL_FORMAT_BUFFER;
        r.width = 16;
        if (g_registry->add_resource(host, &r) != ATOLL_OK) return ATOLL_ERROR;
        pass.name = "bufwriter.upload";
        pass.writes = writes;
        pass.execute = upload;
    }
#else
    {
        static const char *const writes[] = {"scene.color", NULL};
        static const char *const optional[] = {"test.data", "absent.thing", NULL};
        pass.name = "bufreader.fill";
        pass.writes = writes;
        pass.optional_reads = optional;
        pass.execute = fill;
    }
#endif
    return g_registry->add_pass(host, &pass);
}

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = PLUGIN_ID;
    info.name = PLUGIN_ID;
    info.init = init;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    g_registry = (const atoll_registry_suite_v1 *)n->get_suite(ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION);
    return ATOLL_OK;
}
