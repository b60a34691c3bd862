/* A plugin exactly as a third party wrote it against Atoll 0.1.0: the frozen ABI 1 header,
 * plain C99, no glad (GL entry points come straight from the host's gl_get_proc_address).
 * Today's host must load it, set its parameters, run its pass and accept its panel. */
#include "plugin_v1.h"

#include <string.h>

typedef void (*clear_color_fn)(float, float, float, float);
typedef void (*clear_fn)(unsigned int);
#define GL_COLOR_BUFFER_BIT_V1 0x00004000u

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static const atoll_params_suite_v1 *g_params;
static clear_color_fn g_clear_color;
static clear_fn g_clear;
static atoll_param_id g_color, g_gain;
static atoll_host *g_host;

static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    atoll_value c, g;
    (void)user;
    (void)ctx;
    if (g_params->get(g_host, g_color, &c) != ATOLL_OK || g_params->get(g_host, g_gain, &g) != ATOLL_OK)
        return ATOLL_ERROR;
    g_clear_color(c.v[0] * (float)g.f, c.v[1] * (float)g.f, c.v[2] * (float)g.f, 1.0f);
    g_clear(GL_COLOR_BUFFER_BIT_V1);
    return ATOLL_OK;
}

static void panel(void *user, const atoll_widgets *w) {
    static float gain = 1.0f;
    (void)user;
    w->text("A v1 panel");
    w->slider_float("gain", &gain, 0.0f, 4.0f);
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const color[] = {"scene.color", NULL};
    atoll_param_desc p;
    atoll_pass_desc pass;
    atoll_panel_desc pd;
    g_host = host;
    g_clear_color = (clear_color_fn)g_core->gl_get_proc_address("glClearColor");
    g_clear = (clear_fn)g_core->gl_get_proc_address("glClear");
    if (!g_clear_color || !g_clear) {
        g_core->log(host, ATOLL_LOG_ERROR, "abi_v1: glClearColor/glClear not available from the host");
        return ATOLL_ERROR_UNSUPPORTED;
    }
    memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    p.name = "color";
    p.type = ATOLL_PARAM_COLOR;
    p.default_value.v[0] = 0.25f;
    p.default_value.v[1] = 0.5f;
    p.default_value.v[2] = 0.75f;
    p.max = 1.0;
    if (g_registry->add_parameter(host, &p, &g_color) != ATOLL_OK) return ATOLL_ERROR;
    memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    p.name = "gain";
    p.type = ATOLL_PARAM_FLOAT;
    p.default_value.f = 1.0;
    p.max = 4.0;
    if (g_registry->add_parameter(host, &p, &g_gain) != ATOLL_OK) return ATOLL_ERROR;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "abi_v1.fill";
    pass.writes = color;
    pass.execute = fill;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;
    memset(&pd, 0, sizeof pd);
    pd.struct_size = sizeof pd;
    pd.title = "ABI v1";
    pd.draw = panel;
    if (g_registry->add_panel(host, &pd) != ATOLL_OK) return ATOLL_ERROR;
    *user = NULL;
    return ATOLL_OK;
}

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.abi_v1";
    info.name = "ABI 1 plugin";
    info.version_major = 1;
    info.init = init;
    n->info = &info;
    n->abi_version = 1u; /* what this plugin was built for, whatever the header says today */
    if (n->host_abi_min > 1u || n->host_abi_max < 1u) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, 1u);
    g_registry = (const atoll_registry_suite_v1 *)n->get_suite(ATOLL_SUITE_REGISTRY, 1u);
    g_params = (const atoll_params_suite_v1 *)n->get_suite(ATOLL_SUITE_PARAMS, 1u);
    return g_core && g_registry && g_params ? ATOLL_OK : ATOLL_ERROR_UNSUPPORTED;
}
