/* A resource sized from a parameter and an instanced pass, in plain C99: "layers.maps" has one
 * layer per instance (`count` of them), and the instanced pass "layers.fill" writes it together
 * with the plain 2D "layers.flat", clearing both to (instance + 1) / 4 grey. `fail` makes get_size
 * answer ATOLL_SIZE_FAILED. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static const atoll_params_suite_v1 *g_params;
static atoll_host *g_host;
static atoll_param_id g_count, g_fail;

static int64_t param(atoll_param_id id) {
    atoll_value v;
    memset(&v, 0, sizeof v);
    g_params->get(g_host, id, &v);
    return v.i;
}

static uint32_t maps_size(void *user, uint32_t size[3]) {
    const int64_t count = param(g_count);
    (void)user;
    if (param(g_fail)) {
        g_core->log(g_host, ATOLL_LOG_ERROR, "layers.maps: fail is set");
        return ATOLL_SIZE_FAILED;
    }
    size[0] = size[1] = 4;
    size[2] = count > 0 ? (uint32_t)count : 1u;
    return 1;
}

static uint32_t instances(void *user) {
    (void)user;
    return (uint32_t)param(g_count);
}

static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    const float grey = (float)(ctx->instance + 1) / 4.0f;
    (void)user;
    glClearColor(grey, grey, grey, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return ATOLL_OK;
}

static atoll_status add_resource(atoll_host *host, const char *name, uint32_t layers) {
    atoll_resource_desc r;
    memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    r.name = name;
    r.format = ATOLL_FORMAT_RGBA16F;
    r.width = r.height = 4;
    r.flags = ATOLL_RESOURCE_PERSISTENT; /* readable after the frame */
    r.layers = layers;
    if (layers) r.get_size = maps_size;
    return g_registry->add_resource(host, &r);
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const writes[] = {"layers.maps", "layers.flat", NULL};
    atoll_param_desc p;
    atoll_pass_desc pass;
    if (!gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    g_host = host;
    memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    p.name = "count";
    p.type = ATOLL_PARAM_INT;
    p.default_value.i = 2;
    p.max = 100000.0; /* far past GL_MAX_ARRAY_TEXTURE_LAYERS, which the host enforces */
    if (g_registry->add_parameter(host, &p, &g_count) != ATOLL_OK) return ATOLL_ERROR;
    memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    p.name = "fail";
    p.type = ATOLL_PARAM_BOOL;
    if (g_registry->add_parameter(host, &p, &g_fail) != ATOLL_OK) return ATOLL_ERROR;
    if (add_resource(host, "layers.maps", 1) != ATOLL_OK || add_resource(host, "layers.flat", 0) != ATOLL_OK)
        return ATOLL_ERROR;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "layers.fill";
    pass.writes = writes;
    pass.execute = fill;
    pass.flags = ATOLL_PASS_SIDE_EFFECT;
    pass.instance_count = instances;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;
    *user = NULL;
    return ATOLL_OK;
}

static void shutdown(void *user) { (void)user; }

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.layers";
    info.name = "Layered resource test plugin";
    info.version_major = 1;
    info.init = init;
    info.shutdown = shutdown;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    g_registry = (const atoll_registry_suite_v1 *)n->get_suite(ATOLL_SUITE_REGISTRY, 1u);
    g_params = (const atoll_params_suite_v1 *)n->get_suite(ATOLL_SUITE_PARAMS, 1u);
    return g_core && g_registry && g_params ? ATOLL_OK : ATOLL_ERROR_UNSUPPORTED;
}
