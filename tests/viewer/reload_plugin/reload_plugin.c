/* The viewer's hot-reload test plugin, built twice (RELOAD_VERSION 1 and 2): version 1 paints
 * the frame (level, 0, 0) times the shader's TINT, version 2 (0, level, 0), so a screenshot
 * tells which code runs and with which parameter value. It also registers a custom panel
 * through the widget table, creates GL objects the host must release at unload, and declares an
 * entity kind, "patch", whose "gain" parameter build 2 no longer has, so a reload must carry
 * the entities across and say which value it left out. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v2 *g_registry;
static const atoll_params_suite_v1 *g_params;
static const atoll_shaders_suite_v1 *g_shaders;

typedef struct state {
    atoll_host *host;
    atoll_param_id level;
    GLuint program, vao;
    float panel_value;
    int panel_flag;
} state;

static state g_state;

static atoll_status paint(void *user, const atoll_pass_context *ctx) {
    state *s = (state *)user;
    atoll_value v;
    float level;
    (void)ctx;
    if (g_params->get(s->host, s->level, &v) != ATOLL_OK) return ATOLL_ERROR;
    level = (float)v.f;
    glUseProgram(s->program);
    glProgramUniform3f(s->program, glGetUniformLocation(s->program, "u_color"), RELOAD_VERSION == 1 ? level : 0.0f,
                       RELOAD_VERSION == 2 ? level : 0.0f, 0.0f);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(s->vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glUseProgram(0);
    return ATOLL_OK;
}

static void panel(void *user, const atoll_widgets *w) {
    state *s = (state *)user;
    static const char *const items[] = {"one", "two", NULL};
    int choice = 0;
    w->text(RELOAD_VERSION == 1 ? "custom panel, build 1" : "custom panel, build 2");
    w->slider_float("panel value", &s->panel_value, 0.0f, 1.0f);
    w->checkbox("panel flag", &s->panel_flag);
    w->combo("panel choice", &choice, items, 2);
}

static atoll_status add_float(atoll_host *host, atoll_entity_kind kind, const char *name, double dflt) {
    atoll_param_desc d;
    atoll_param_id id;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.name = name;
    d.type = ATOLL_PARAM_FLOAT;
    d.default_value.f = dflt;
    d.min = 0.0;
    d.max = 10.0;
    return g_registry->add_entity_parameter(host, kind, &d, &id);
}

static atoll_status add_patch_kind(atoll_host *host) {
    atoll_entity_kind_desc k;
    atoll_entity_kind kind;
    memset(&k, 0, sizeof k);
    k.struct_size = sizeof k;
    k.name = "patch";
    k.description = "A value holder for the reload tests; nothing is drawn from it.";
    if (g_registry->add_entity_kind(host, &k, &kind) != ATOLL_OK) return ATOLL_ERROR;
    if (add_float(host, kind, "size", 1.0) != ATOLL_OK) return ATOLL_ERROR;
    return RELOAD_VERSION == 1 ? add_float(host, kind, "gain", 1.0) : ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const rw[] = {"scene.color", NULL};
    atoll_param_desc level;
    atoll_pass_desc pass;
    atoll_panel_desc p;
    atoll_shader_source stages[2];

    if (!gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) {
        g_core->log(host, ATOLL_LOG_ERROR, "cannot load OpenGL");
        return ATOLL_ERROR;
    }
    memset(&g_state, 0, sizeof g_state);
    g_state.host = host;

    memset(&level, 0, sizeof level);
    level.struct_size = sizeof level;
    level.name = "level";
    level.type = ATOLL_PARAM_FLOAT;
    level.default_value.f = 0.25;
    level.min = 0.0;
    level.max = 1.0;
    level.description = "Brightness of the painted channel.";
    if (g_registry->add_parameter(host, &level, &g_state.level) != ATOLL_OK) return ATOLL_ERROR;

    if (add_patch_kind(host) != ATOLL_OK) return ATOLL_ERROR;

    memset(stages, 0, sizeof stages);
    stages[0].struct_size = stages[1].struct_size = sizeof stages[0];
    stages[0].stage = ATOLL_STAGE_VERTEX;
    stages[0].path = "shaders/fill.vert";
    stages[1].stage = ATOLL_STAGE_FRAGMENT;
    stages[1].path = "shaders/fill.frag";
    if (g_shaders->build_program(host, stages, 2, &g_state.program) != ATOLL_OK) return ATOLL_ERROR;
    glCreateVertexArrays(1, &g_state.vao); /* left for the host to release at unload */

    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "reload.paint";
    pass.reads = rw;
    pass.writes = rw;
    pass.execute = paint;
    pass.user = &g_state;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;

    memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    p.title = "Reload test panel";
    p.draw = panel;
    p.user = &g_state;
    if (g_registry->add_panel(host, &p) != ATOLL_OK) return ATOLL_ERROR;
    *user = &g_state;
    return ATOLL_OK;
}

static void shutdown(void *user) { (void)user; }

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.reload";
    info.name = "Reload test plugin";
    info.version_major = RELOAD_VERSION;
    info.description = "Paints the frame; its build number picks the channel.";
    info.init = init;
    info.shutdown = shutdown;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    g_registry = (const atoll_registry_suite_v2 *)n->get_suite(ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION);
    g_params = (const atoll_params_suite_v1 *)n->get_suite(ATOLL_SUITE_PARAMS, 1u);
    g_shaders = (const atoll_shaders_suite_v1 *)n->get_suite(ATOLL_SUITE_SHADERS, ATOLL_SUITE_SHADERS_VERSION);
    return ATOLL_OK;
}
