/* Entities through the raw C suites (atoll.registry v2, atoll.entities v1), in plain C99: a
 * "dot" kind of at most 3, each with a colour and a weight. The fill pass clears scene.color to
 * the first dot's colour (black without dots) and, whenever the kind's generation is not the
 * one it last read, logs everything it reads ("dots: generation G, N: #id 'name' r,g,b w; ..."),
 * as a plugin rebuilds a cache keyed on the generation: a test sees what reaches the plugin and
 * when it would rebuild. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <stdio.h>
#include <string.h>

#define MAX_DOTS 3u

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v2 *g_registry;
static const atoll_entities_suite_v1 *g_entities;
static atoll_host *g_host;
static atoll_entity_kind g_dot;
static atoll_param_id g_color, g_weight;
static int g_read_once;
static uint64_t g_generation;

static atoll_status report(uint32_t count, uint64_t generation) {
    char line[1024];
    int used = snprintf(line, sizeof line, "dots: generation %llu, %u:", (unsigned long long)generation, count);
    uint32_t k;
    for (k = 0; k < count; ++k) {
        atoll_entity_info info;
        atoll_value color, weight;
        memset(&info, 0, sizeof info);
        info.struct_size = sizeof info;
        if (g_entities->info(g_host, g_dot, k, &info) != ATOLL_OK ||
            g_entities->get(g_host, g_dot, k, g_color, &color) != ATOLL_OK ||
            g_entities->get(g_host, g_dot, k, g_weight, &weight) != ATOLL_OK)
            return ATOLL_ERROR;
        used += snprintf(line + used, sizeof line - (size_t)used, " #%llu '%s' %g,%g,%g %g;",
                         (unsigned long long)info.id, info.name, color.v[0], color.v[1], color.v[2], weight.f);
    }
    g_core->log(g_host, ATOLL_LOG_INFO, line);
    return ATOLL_OK;
}

static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    const uint32_t count = g_entities->count(g_host, g_dot);
    const uint64_t generation = g_entities->generation(g_host, g_dot);
    atoll_value first;
    (void)user;
    (void)ctx;
    memset(&first, 0, sizeof first);
    if (count > MAX_DOTS) return ATOLL_ERROR; /* the host enforces max_count */
    if (count > 0 && g_entities->get(g_host, g_dot, 0, g_color, &first) != ATOLL_OK) return ATOLL_ERROR;
    if (!g_read_once || generation != g_generation) {
        if (report(count, generation) != ATOLL_OK) return ATOLL_ERROR;
        g_read_once = 1;
        g_generation = generation;
    }
    glClearColor(first.v[0], first.v[1], first.v[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const writes[] = {"scene.color", NULL};
    atoll_entity_kind_desc kind;
    atoll_param_desc color, weight;
    atoll_pass_desc pass;
    if (!gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    g_host = host;
    g_read_once = 0;
    memset(&kind, 0, sizeof kind);
    kind.struct_size = sizeof kind;
    kind.name = "dot";
    kind.max_count = MAX_DOTS;
    kind.description = "A coloured dot; the first one fills the image.";
    if (g_registry->add_entity_kind(host, &kind, &g_dot) != ATOLL_OK) return ATOLL_ERROR;
    memset(&color, 0, sizeof color);
    color.struct_size = sizeof color;
    color.name = "color";
    color.type = ATOLL_PARAM_COLOR;
    color.default_value.v[0] = color.default_value.v[1] = color.default_value.v[2] = 0.5f;
    color.max = 1.0;
    if (g_registry->add_entity_parameter(host, g_dot, &color, &g_color) != ATOLL_OK) return ATOLL_ERROR;
    memset(&weight, 0, sizeof weight);
    weight.struct_size = sizeof weight;
    weight.name = "weight";
    weight.type = ATOLL_PARAM_FLOAT;
    weight.default_value.f = 1.0;
    weight.max = 10.0;
    if (g_registry->add_entity_parameter(host, g_dot, &weight, &g_weight) != ATOLL_OK) return ATOLL_ERROR;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "dots.fill";
    pass.writes = writes;
    pass.execute = fill;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;
    *user = NULL;
    return ATOLL_OK;
}

static void shutdown(void *user) { (void)user; }

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.dots";
    info.name = "Entity test plugin";
    info.version_major = 1;
    info.init = init;
    info.shutdown = shutdown;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    /* Entity kinds need registry v2; a v1 table would lack add_entity_kind. */
    g_registry = (const atoll_registry_suite_v2 *)n->get_suite(ATOLL_SUITE_REGISTRY, 2u);
    g_entities = (const atoll_entities_suite_v1 *)n->get_suite(ATOLL_SUITE_ENTITIES, 1u);
    return g_core && g_registry && g_entities ? ATOLL_OK : ATOLL_ERROR_UNSUPPORTED;
}
