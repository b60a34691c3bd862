/*
 * Atoll plugin ABI: the only contract between the host and a plugin library.
 *
 * C99, no C++ type, exception, STL container or allocator crosses it. The rules that keep old
 * plugins loading (see docs/writing-a-plugin.md):
 *   - Every struct either side hands over starts with `struct_size`. The receiver copies
 *     min(struct_size, sizeof what it knows) into a zeroed struct and refuses a struct whose
 *     required fields end beyond struct_size. Structs grow only at their end.
 *   - Host services are reached only through function tables fetched by name and version
 *     (`get_suite`). A new function goes at the end of a table, and the table's version rises;
 *     an incompatible change is a new table name or a new ABI version.
 *   - Value 0 of every enum and every zero-initialised field means "default", so a plugin
 *     written against an older header, with zeroed descriptors, gets the defaults.
 *   - Every string is UTF-8, NUL-terminated, and owned by whoever passes it; the receiver copies
 *     what it keeps. Lists of strings are NULL-terminated arrays.
 */
#ifndef ATOLL_PLUGIN_H
#define ATOLL_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ABI versions the current header describes. The host accepts a range; a plugin picks one. */
#define ATOLL_ABI_VERSION 1u
#define ATOLL_ABI_VERSION_MIN 1u

#if defined(_WIN32)
#define ATOLL_EXPORT __declspec(dllexport)
#else
#define ATOLL_EXPORT __attribute__((visibility("default")))
#endif

/* The one symbol a plugin library exports. */
#define ATOLL_ENTRY_SYMBOL "atoll_plugin_negotiate"

/* ---------------------------------------------------------------------------------------------
 * Status codes and logging
 */
typedef enum atoll_status {
    ATOLL_OK = 0,
    ATOLL_ERROR = 1,             /* generic failure; the log line says what */
    ATOLL_ERROR_ABI = 2,         /* no ABI version in common */
    ATOLL_ERROR_INVALID = 3,     /* a descriptor or argument is malformed */
    ATOLL_ERROR_NOT_FOUND = 4,   /* a named thing (suite, resource, parameter) does not exist */
    ATOLL_ERROR_UNSUPPORTED = 5, /* the host or GL cannot do what was asked */
    ATOLL_STATUS_FORCE_U32 = 0x7fffffff
} atoll_status;

typedef enum atoll_log_level {
    ATOLL_LOG_DEBUG = 0,
    ATOLL_LOG_INFO = 1,
    ATOLL_LOG_WARNING = 2,
    ATOLL_LOG_ERROR = 3,
    ATOLL_LOG_FORCE_U32 = 0x7fffffff
} atoll_log_level;

/* Opaque handle of one loaded plugin, not of the host: its record there, passed on every host call. */
typedef struct atoll_host atoll_host;

typedef void (*atoll_proc)(void);

/* Returns a suite (a versioned table of host functions) or NULL when the host has no such
 * suite at that version. Higher versions of a suite extend lower ones at their end. */
typedef const void *(*atoll_get_suite_fn)(const char *name, uint32_t version);

/* ---------------------------------------------------------------------------------------------
 * Parameters: declared once, they drive the scene file, `--set`, and the viewer's panels.
 */
typedef enum atoll_param_type {
    ATOLL_PARAM_FLOAT = 0,
    ATOLL_PARAM_INT = 1,
    ATOLL_PARAM_BOOL = 2,
    ATOLL_PARAM_ENUM = 3, /* value.i indexes enum_names */
    ATOLL_PARAM_VEC3 = 4,
    ATOLL_PARAM_COLOR = 5,     /* linear RGB in value.v */
    ATOLL_PARAM_DIRECTION = 6, /* a vec3 the host normalises for the GUI; may be zero */
    ATOLL_PARAM_STRING = 7,    /* UTF-8 text, read with the params suite's get_string (v2); its
                                  value lives outside atoll_value, whose size is frozen */
    ATOLL_PARAM_TYPE_COUNT,
    ATOLL_PARAM_TYPE_FORCE_U32 = 0x7fffffff
} atoll_param_type;

typedef enum atoll_param_flags {
    ATOLL_PARAM_LOG_SCALE = 1u << 0,    /* GUI slider is logarithmic (needs min > 0) */
    ATOLL_PARAM_QUALITY_KNOB = 1u << 1, /* trades image error for time: swept by `atoll sweep` */
    ATOLL_PARAM_NO_RANGE = 1u << 2      /* min/max are not enforced (e.g. positions) */
} atoll_param_flags;

typedef struct atoll_value {
    double f;   /* FLOAT */
    int64_t i;  /* INT, ENUM, BOOL (0 or 1) */
    float v[3]; /* VEC3, COLOR, DIRECTION */
} atoll_value;

typedef uint32_t atoll_param_id; /* 0 is invalid */

typedef struct atoll_param_desc {
    uint32_t struct_size;
    const char *name; /* required: [a-z][a-z0-9_]*, 1..64 bytes; unique in the plugin, aliases too */
    atoll_param_type type;
    atoll_value default_value;
    double min, max;               /* inclusive; ignored when min == max == 0 or NO_RANGE is set */
    double step;                   /* GUI hint; 0 = automatic */
    uint32_t flags;                /* atoll_param_flags */
    const char *const *enum_names; /* ENUM: required, NULL-terminated; at least one, non-empty, distinct */
    const char *label;             /* GUI label; NULL = name */
    const char *description;       /* one sentence for docs and tooltips */
    atoll_value reference_value;   /* QUALITY_KNOB: the setting errors are measured against */
    const double *sweep_values;    /* QUALITY_KNOB: the settings `atoll sweep` tries */
    uint32_t sweep_count;
    /* Added after v1 (struct_size tells): */
    const char *default_string; /* STRING: the default; NULL = "" */
    /* ENUM: NULL or a NULL-terminated list of pairs {old name, name, ..., NULL}: each old name (not
     * a name or another old name) is still accepted for the name it became, never shown or saved. */
    const char *const *enum_aliases;
    /* NULL or a NULL-terminated list of the parameter's former names (each by the rule of `name`, and
     * no other parameter's name or alias), accepted in scene files, presets, --set; never shown or saved. */
    const char *const *aliases;
} atoll_param_desc;

/* ---------------------------------------------------------------------------------------------
 * Frame graph: resources and passes
 */
typedef enum atoll_format {
    ATOLL_FORMAT_RGBA16F = 0,
    ATOLL_FORMAT_RGBA8 = 1,
    ATOLL_FORMAT_RGBA32F = 2,
    ATOLL_FORMAT_R32F = 3,
    ATOLL_FORMAT_DEPTH32F = 4,
    ATOLL_FORMAT_DEPTH24_STENCIL8 = 5,
    /* A GL buffer object (uniform or storage data, e.g. a light list), width = size in bytes.
     * Buffers keep their contents across frames, like persistent textures. */
    ATOLL_FORMAT_BUFFER = 6,
    ATOLL_FORMAT_COUNT,
    ATOLL_FORMAT_FORCE_U32 = 0x7fffffff
} atoll_format;

#define ATOLL_SIZE_FAILED 0xffffffffu /* atoll_resource_desc.get_size: cannot be sized now */

typedef enum atoll_resource_flags {
    /* Kept across frames instead of returned to the pool; see atoll_pass_desc.depends_hash. */
    ATOLL_RESOURCE_PERSISTENT = 1u << 0,
    /* A cube map with a full mip chain (width == height, given; levels down to 1x1), e.g. an
     * environment prefiltered per level. Not attached to the writing pass's framebuffer: the pass
     * sets ATOLL_PASS_NO_FRAMEBUFFER and renders each face and level itself. No layers. */
    ATOLL_RESOURCE_CUBE = 1u << 1
} atoll_resource_flags;

/* A named texture. The host owns it and creates it when a live pass first needs it.
 * Names are by convention "<owner>.<what>"; "scene.color" and "scene.depth" are the host's own
 * (RGBA16F and DEPTH32F at output size): they need no declaration, and one is refused. */
typedef struct atoll_resource_desc {
    uint32_t struct_size;
    const char *name; /* required: non-empty; unique among the resources of all loaded plugins */
    atoll_format format;
    uint32_t width, height; /* absolute size; 0 = output size times scale */
    float scale;            /* 0 = 1.0 */
    uint32_t flags;         /* atoll_resource_flags */
    /* Added after v1's first release (struct_size tells); zero = the old behaviour. */
    uint32_t layers; /* > 1: a 2D array texture of that many layers; 0 or 1: a 2D texture */
    /* Optional: asked before each frame. Returns 1 with size[0..2] = width, height, layers (a
     * buffer: size[0] = bytes) when the resource should have that size now, 0 to keep the
     * declared one. When the answer changes the host re-creates the resource between frames
     * (a persistent one starts empty, and the passes writing it run again), so a resource is
     * sized from the parameters (one layer per shadow-casting light) instead of declared at its
     * maximum. Sizes over the GL limits fail the frame with an error naming the limit, and so
     * does an answer of ATOLL_SIZE_FAILED (the plugin logs why first). */
    uint32_t (*get_size)(void *user, uint32_t size[3]);
    void *user;
} atoll_resource_desc;

typedef struct atoll_camera {
    float view[16]; /* column-major, like GLSL */
    float projection[16];
    float position[3];
    float near_plane, far_plane;
    float fov_y_radians;
} atoll_camera;

typedef struct atoll_pass_context atoll_pass_context;

/* Host services valid only during a pass's execute call. */
typedef struct atoll_pass_services {
    uint32_t struct_size;
    /* GL texture name of a resource the pass declared, 0 if it declared none of that name. */
    uint32_t (*texture)(const atoll_pass_context *ctx, const char *resource);
    /* Draws every registered drawable that takes part in `phase` (atoll_draw_phase). */
    void (*draw_drawables)(const atoll_pass_context *ctx, uint32_t phase, const atoll_camera *camera);
    /* GL buffer name of an ATOLL_FORMAT_BUFFER resource the pass declared (reads, writes, or
     * optional reads that resolved), 0 otherwise. */
    uint32_t (*buffer)(const atoll_pass_context *ctx, const char *resource);
    /* Changes whenever a plugin owning drawables of `phase` changes a parameter or is enabled or
     * disabled: what a cached pass that draws them (a shadow map) puts in its depends_hash. */
    uint64_t (*drawables_generation)(const atoll_pass_context *ctx, uint32_t phase);
    /* Union of the world-space boxes of the drawables of `phase` as they are now (each one's
     * get_bounds, else its static bounds), e.g. for a shadow volume fitted to its casters.
     * Returns 1 with the box written; 0, leaving it untouched, when nothing of the phase is drawn
     * or a drawable declares no bounds (the host logs which one). Check struct_size first. */
    uint32_t (*drawables_bounds)(const atoll_pass_context *ctx, uint32_t phase, float bounds_min[3],
                                 float bounds_max[3]);
    /* draw_drawables and drawables_generation over a part of the drawables of `phase`: those
     * with or without ATOLL_DRAWABLE_ANIMATED (atoll_drawable_selection bits), e.g. a shadow map
     * that keeps the still casters' depth apart and draws only the animated ones over a copy of
     * it each frame. Check struct_size first. */
    void (*draw_drawables_selected)(const atoll_pass_context *ctx, uint32_t phase, const atoll_camera *camera,
                                    uint32_t selection);
    uint64_t (*drawables_generation_selected)(const atoll_pass_context *ctx, uint32_t phase, uint32_t selection);
} atoll_pass_services;

struct atoll_pass_context {
    uint32_t struct_size;
    double time;            /* seconds since the scene started */
    uint64_t frame;         /* frame index */
    uint32_t width, height; /* size of the pass's render target (its first written resource) */
    uint32_t output_width, output_height;
    const atoll_camera *camera;
    const atoll_pass_services *services;
    /* The host binds a framebuffer with the pass's written resources attached (colour ones in
     * the order of `writes`, then depth) and sets the viewport before execute. */
    uint32_t framebuffer;
    /* Added after v1's first release (check struct_size): */
    uint32_t instance; /* which run of an instanced pass this is (atoll_pass_desc.instance_count) */
};

typedef enum atoll_pass_flags {
    ATOLL_PASS_SIDE_EFFECT = 1u << 0,    /* never culled, even when nothing reads its outputs */
    ATOLL_PASS_NO_FRAMEBUFFER = 1u << 1, /* the pass binds its own targets */
    /* The pass draws the scene's surfaces (terrain, shapes, models, water): the host's wireframe
     * view (the viewer's) sets GL_LINE polygon mode before it runs, and GL_FILL before every
     * other pass. Full-screen work inside such a pass sets GL_FILL itself and restores. */
    ATOLL_PASS_GEOMETRY = 1u << 2
} atoll_pass_flags;

typedef struct atoll_pass_desc {
    uint32_t struct_size;
    const char *name;          /* required: non-empty; unique among the passes of all loaded plugins */
    const char *const *reads;  /* NULL-terminated resource names; NULL = none */
    const char *const *writes; /* NULL-terminated; a name also in reads is modified */
    atoll_status (*execute)(void *user, const atoll_pass_context *ctx); /* required */
    void *user;
    uint32_t flags; /* atoll_pass_flags */
    int32_t order;  /* among passes modifying the same resource: lower first,
                     * where what they read does not already order them */
    /* Optional, for passes that write persistent resources: a hash of everything the output
     * depends on. While it returns the value of the last run, the pass is skipped. */
    uint64_t (*depends_hash)(void *user, const atoll_pass_context *ctx);
    /* NULL-terminated resources read when some live plugin writes them and ignored otherwise,
     * e.g. a lighting plugin's light list: texture() and buffer() return 0 for the absent ones,
     * so the pass can pick a shader variant without them. */
    const char *const *optional_reads;
    /* Optional: asked before each frame; while it returns 0 the pass is left out of the graph
     * (not executed, its outputs absent for optional readers), e.g. the shadow pass of a light
     * that is switched off, so nothing downstream compiles shadow code for it. */
    uint32_t (*enabled)(void *user);
    /* Optional: the pass runs this many times a frame, once per instance (ctx->instance = 0, 1,
     * ...), e.g. one shadow map per shadow-casting light; 0 leaves it out of the graph as
     * enabled() == 0 does. Each instance is cached on its own (depends_hash is asked per
     * instance) and timed on its own. Written layered resources are attached at layer
     * `instance`. NULL = one run. */
    uint32_t (*instance_count)(void *user);
    /* Optional: the instance's label in timings, "name[label]" (e.g. the light's name); the
     * string needs to live until the next call. NULL, or a NULL answer, labels it by index. */
    const char *(*instance_name)(void *user, uint32_t instance);
} atoll_pass_desc;

/* ---------------------------------------------------------------------------------------------
 * Drawables: geometry that any pass (shadow maps, depth, lit colour) can ask to be drawn.
 */
typedef enum atoll_draw_phase {
    ATOLL_PHASE_DEPTH = 1u << 0, /* depth only: shadow maps, depth pre-pass */
    ATOLL_PHASE_COLOR = 1u << 1  /* lit colour */
} atoll_draw_phase;

typedef struct atoll_draw_context {
    uint32_t struct_size;
    uint32_t phase; /* one atoll_draw_phase bit */
    const atoll_camera *camera;
    double time;
    uint64_t frame;
} atoll_draw_context;

typedef enum atoll_drawable_flags {
    /* What draw() draws changes with atoll_draw_context.time even while the plugin's parameters
     * do not (an animated caster): drawables_generation of its phases then changes whenever the
     * time does, so cached passes that draw it (shadow maps) are rendered again. While its
     * get_bounds returns 0 (nothing to draw now) it does not count. */
    ATOLL_DRAWABLE_ANIMATED = 1u << 0,
    /* What draw() draws changes with the main camera (atoll_pass_context.camera: tessellation
     * factors or a level of detail that follow the view) but not with time: drawables_generation
     * of its phases then changes whenever that camera's view or projection does, so a shadow
     * map of it is kept while the camera stands still. It counts among the still drawables of
     * draw_drawables_selected. Hosts before it ignore the bit (use ANIMATED as well there). */
    ATOLL_DRAWABLE_FOLLOWS_VIEW = 1u << 1
} atoll_drawable_flags;

/* Which drawables of a phase atoll_pass_services.draw_drawables_selected draws. */
typedef enum atoll_drawable_selection {
    ATOLL_DRAWABLES_STILL = 1u << 0,    /* those without ATOLL_DRAWABLE_ANIMATED */
    ATOLL_DRAWABLES_ANIMATED = 1u << 1, /* those with it */
    ATOLL_DRAWABLES_ALL = ATOLL_DRAWABLES_STILL | ATOLL_DRAWABLES_ANIMATED
} atoll_drawable_selection;

typedef struct atoll_drawable_desc {
    uint32_t struct_size;
    const char *name;                                                /* required: non-empty */
    uint32_t phases;                                                 /* atoll_draw_phase bits; required non-zero */
    atoll_status (*draw)(void *user, const atoll_draw_context *ctx); /* required */
    void *user;
    float bounds_min[3], bounds_max[3]; /* world-space box; all zero = unknown */
    /* Fields below were added after ABI v1's first release; zero = the old behaviour. */
    uint32_t flags; /* atoll_drawable_flags */
    /* Optional: the world-space box of what draw() would draw now (ctx->camera may be NULL),
     * for drawables that move with parameters or time; returns 0 when it would draw nothing.
     * NULL = bounds_min/bounds_max. */
    uint32_t (*get_bounds)(void *user, const atoll_draw_context *ctx, float bounds_min[3], float bounds_max[3]);
} atoll_drawable_desc;

/* ---------------------------------------------------------------------------------------------
 * Custom GUI panels through a widget table, so no plugin links Dear ImGui.
 * Each widget returns 1 when the user changed the value this frame.
 */
typedef struct atoll_widgets {
    uint32_t struct_size;
    int (*slider_float)(const char *label, float *value, float min, float max);
    int (*checkbox)(const char *label, int *value);
    int (*color_edit3)(const char *label, float rgb[3]);
    int (*combo)(const char *label, int *current, const char *const *items, int count);
    void (*text)(const char *text);
} atoll_widgets;

typedef struct atoll_panel_desc {
    uint32_t struct_size;
    const char *title;                                      /* required: non-empty */
    void (*draw)(void *user, const atoll_widgets *widgets); /* required */
    void *user;
} atoll_panel_desc;

/* ---------------------------------------------------------------------------------------------
 * Entities: what a scene holds any number of (lights, shapes, models), after OBS's source types.
 * During init a plugin declares entity kinds (registry v2), each with its own parameter schema; scene
 * files, `--set plugin.kind[name].param=value`, the viewer and the host's API add, rename, edit and remove
 * named instances between frames (names: 1..64 bytes of UTF-8 without control characters, '[', ']' or
 * '=', unique in a kind). The plugin reads them through atoll.entities, keying caches on the kind's generation.
 */
typedef uint32_t atoll_entity_kind; /* 0 is invalid */

#define ATOLL_ENTITY_MAX_DEFAULT 1024u

typedef struct atoll_entity_kind_desc {
    uint32_t struct_size;
    const char *name;        /* required: [a-z][a-z0-9_]*, 1..64 bytes; unique within the plugin */
    uint32_t max_count;      /* the host refuses more instances; 0 = ATOLL_ENTITY_MAX_DEFAULT */
    const char *label;       /* GUI label; NULL = name */
    const char *description; /* one sentence for docs and tooltips */
} atoll_entity_kind_desc;

typedef struct atoll_entity_info {
    uint32_t struct_size; /* set by the plugin before the call */
    uint64_t id;          /* stable while the entity exists: survives renames, edits and
                             reordering; never reused within a process */
    const char *name;     /* host-owned, valid until entities next change (between frames) */
} atoll_entity_info;

/* ---------------------------------------------------------------------------------------------
 * Host suites. Fetch with get_suite(ATOLL_SUITE_X, ATOLL_SUITE_X_VERSION).
 */
#define ATOLL_SUITE_CORE "atoll.core"
#define ATOLL_SUITE_CORE_VERSION 1u
typedef struct atoll_core_suite_v1 {
    uint32_t struct_size;
    void (*log)(atoll_host *host, atoll_log_level level, const char *message);
    /* For the plugin's own GL loader (glad's GLADloadfunc has this shape). */
    atoll_proc (*gl_get_proc_address)(const char *name);
    /* Absolute folder of the plugin's own files (shaders...), without trailing slash. */
    const char *(*resource_dir)(atoll_host *host);
} atoll_core_suite_v1;

#define ATOLL_SUITE_REGISTRY "atoll.registry"
/* The newest version this header describes; ask for 1 unless the plugin declares entities. */
#define ATOLL_SUITE_REGISTRY_VERSION 2u
/* Valid during init only. Each call copies what it needs from the descriptor. */
typedef struct atoll_registry_suite_v1 {
    uint32_t struct_size;
    atoll_status (*add_parameter)(atoll_host *host, const atoll_param_desc *desc, atoll_param_id *out);
    atoll_status (*add_resource)(atoll_host *host, const atoll_resource_desc *desc);
    atoll_status (*add_pass)(atoll_host *host, const atoll_pass_desc *desc);
    atoll_status (*add_drawable)(atoll_host *host, const atoll_drawable_desc *desc);
    atoll_status (*add_panel)(atoll_host *host, const atoll_panel_desc *desc);
} atoll_registry_suite_v1;

/* v2 = v1 + entity kinds. */
typedef struct atoll_registry_suite_v2 {
    uint32_t struct_size;
    atoll_status (*add_parameter)(atoll_host *host, const atoll_param_desc *desc, atoll_param_id *out);
    atoll_status (*add_resource)(atoll_host *host, const atoll_resource_desc *desc);
    atoll_status (*add_pass)(atoll_host *host, const atoll_pass_desc *desc);
    atoll_status (*add_drawable)(atoll_host *host, const atoll_drawable_desc *desc);
    atoll_status (*add_panel)(atoll_host *host, const atoll_panel_desc *desc);
    atoll_status (*add_entity_kind)(atoll_host *host, const atoll_entity_kind_desc *desc, atoll_entity_kind *out);
    /* A parameter every entity of `kind` has, with the rules of add_parameter; ids count from 1
     * within the kind. Declare a kind's parameters before init returns. */
    atoll_status (*add_entity_parameter)(atoll_host *host, atoll_entity_kind kind, const atoll_param_desc *desc,
                                         atoll_param_id *out);
} atoll_registry_suite_v2;

#define ATOLL_SUITE_PARAMS "atoll.params"
/* The newest version this header describes. Ask for the lowest version whose functions the
 * plugin uses (1 without STRING parameters), so it also runs on hosts that predate v2. */
#define ATOLL_SUITE_PARAMS_VERSION 2u
typedef struct atoll_params_suite_v1 {
    uint32_t struct_size;
    atoll_status (*get)(atoll_host *host, atoll_param_id id, atoll_value *out);
    /* Incremented whenever any of this plugin's parameters changes. */
    uint64_t (*generation)(atoll_host *host);
} atoll_params_suite_v1;

/* v2 = v1 + STRING parameters. */
typedef struct atoll_params_suite_v2 {
    uint32_t struct_size;
    atoll_status (*get)(atoll_host *host, atoll_param_id id, atoll_value *out);
    uint64_t (*generation)(atoll_host *host);
    /* *out: the STRING parameter's NUL-terminated text, owned by the host and valid until that
     * parameter next changes (the host changes parameters only between frames; this plugin's
     * own set_string changes it at once) or the plugin is unloaded. */
    atoll_status (*get_string)(atoll_host *host, atoll_param_id id, const char **out);
    /* Sets a STRING parameter of this plugin (copied); bumps the generation. */
    atoll_status (*set_string)(atoll_host *host, atoll_param_id id, const char *value);
} atoll_params_suite_v2;

#define ATOLL_SUITE_ENTITIES "atoll.entities"
#define ATOLL_SUITE_ENTITIES_VERSION 1u
/* Entities change only between frames, so what a plugin reads during a frame stays true for
 * that frame. Every edit of an entity also changes atoll.params' generation of its plugin, so
 * caches keyed on that (shadow maps of a plugin's drawables) see entity edits too. */
typedef struct atoll_entities_suite_v1 {
    uint32_t struct_size;
    uint32_t (*count)(atoll_host *host, atoll_entity_kind kind);
    /* Changes whenever an entity of the kind is added, removed, renamed, moved or edited; never
     * returns to an earlier value. */
    uint64_t (*generation)(atoll_host *host, atoll_entity_kind kind);
    atoll_status (*info)(atoll_host *host, atoll_entity_kind kind, uint32_t index, atoll_entity_info *out);
    atoll_status (*get)(atoll_host *host, atoll_entity_kind kind, uint32_t index, atoll_param_id param,
                        atoll_value *out);
    /* A STRING parameter's text, host-owned, valid until entities next change. */
    atoll_status (*get_string)(atoll_host *host, atoll_entity_kind kind, uint32_t index, atoll_param_id param,
                               const char **out);
} atoll_entities_suite_v1;

#define ATOLL_SUITE_SHADERS "atoll.shaders"
#define ATOLL_SUITE_SHADERS_VERSION 1u
typedef enum atoll_shader_stage {
    ATOLL_STAGE_VERTEX = 0,
    ATOLL_STAGE_FRAGMENT = 1,
    ATOLL_STAGE_GEOMETRY = 2,
    ATOLL_STAGE_TESS_CONTROL = 3,
    ATOLL_STAGE_TESS_EVALUATION = 4,
    ATOLL_STAGE_COMPUTE = 5,
    ATOLL_STAGE_COUNT,
    ATOLL_STAGE_FORCE_U32 = 0x7fffffff
} atoll_shader_stage;

typedef struct atoll_shader_source {
    uint32_t struct_size;
    atoll_shader_stage stage;
    /* Relative to the plugin's resource_dir, else the shared library's folder; "atoll/..." names
     * one of the SDK's shaders instead (those #include "atoll/..." reads), e.g. the full-screen
     * triangle "atoll/fullscreen.vert". */
    const char *path;
    const char *defines; /* lines inserted after #version, e.g. "#define SHADOWS 1\n"; may be NULL */
} atoll_shader_source;

typedef struct atoll_shaders_suite_v1 {
    uint32_t struct_size;
    /* Loads, expands #include, compiles and links. On failure logs "file:line: message" for
     * every error and returns non-OK with *program = 0. The program belongs to the plugin and
     * is deleted by the host at unload if the plugin has not deleted it. */
    atoll_status (*build_program)(atoll_host *host, const atoll_shader_source *stages, uint32_t count,
                                  uint32_t *program);
} atoll_shaders_suite_v1;

/* ---------------------------------------------------------------------------------------------
 * Images: the host reads image files (it owns OpenImageIO) and lends the plugin float pixels.
 *
 * Paths are data a downloaded scene may control, so they are always relative and may not leave
 * their root: an absolute path, a '..' component, a backslash or an empty path is refused.
 *   "scene:<rel>"  relative to the folder of the scene file that the plugin's own host applied last
 *   "<rel>"        relative to the plugin's resource_dir (files the plugin ships)
 * The format is detected from the content, not the extension. The header is read first and a
 * declared size above the host's limits is refused before any pixel is read. On failure
 * `error` explains what failed, naming the file and the fix; the plugin decides how to report.
 */
#define ATOLL_SUITE_IMAGES "atoll.images"
#define ATOLL_SUITE_IMAGES_VERSION 2u
#define ATOLL_IMAGE_ALL_CHANNELS 0xffffffffu

typedef struct atoll_image {
    uint32_t struct_size; /* set by the plugin before load */
    uint32_t width, height;
    uint32_t channels;         /* in `pixels`: 1 when one channel was asked for */
    const float *pixels;       /* host-owned, width*height*channels, rows top to bottom;
                                  integer formats normalised to [0, 1], float formats as stored */
    uint32_t file_channels;    /* channels the file has */
    uint32_t bits_per_channel; /* as stored: 8, 16, 32... */
    uint32_t is_float;         /* 1 for half/float storage (e.g. heights in metres) */
    const char *format;        /* "png", "openexr", "tiff"...; host-owned */
    const char *error;         /* NULL on success; host-owned, valid until release */
    void *host_private;        /* the host's; do not touch */
} atoll_image;

typedef struct atoll_images_suite_v1 {
    uint32_t struct_size;
    /* channel: one channel index, or ATOLL_IMAGE_ALL_CHANNELS. Returns ATOLL_ERROR_NOT_FOUND for
     * a missing file, ATOLL_ERROR_INVALID for a refused path or channel, ATOLL_ERROR otherwise. */
    atoll_status (*load)(atoll_host *host, const char *path, uint32_t channel, atoll_image *out);
    /* Frees what load lent, also after a failed load; safe on a zeroed atoll_image. */
    void (*release)(atoll_host *host, atoll_image *image);
} atoll_images_suite_v1;

/* v2 = v1 + images decoded from memory (one embedded in a model file), under the same checks
 * and limits as a file: the format from the content, the header's size refused before any
 * pixel is decoded. */
typedef struct atoll_images_suite_v2 {
    uint32_t struct_size;
    atoll_status (*load)(atoll_host *host, const char *path, uint32_t channel, atoll_image *out);
    void (*release)(atoll_host *host, atoll_image *image);
    /* `size` bytes at `data` (read during the call, not kept); `name` stands for the file in
     * messages ("model.glb: image 2"). max_pixels: 0 for the host's limit, else a lower one the
     * plugin sets. Returns ATOLL_ERROR_INVALID for no bytes or a bad channel, ATOLL_ERROR for an
     * unknown format, a damaged image or one over the limits. Release as after load. */
    atoll_status (*load_memory)(atoll_host *host, const void *data, uint64_t size, const char *name, uint32_t channel,
                                uint64_t max_pixels, atoll_image *out);
} atoll_images_suite_v2;

/* ---------------------------------------------------------------------------------------------
 * Files: the host reads whole files that scenes name (a glTF model and its buffers), under the
 * image service's path rules ("scene:<rel>" or relative to resource_dir; absolute paths, '..',
 * backslashes and symbolic links out of the root are refused). A file larger than max_bytes is
 * refused from its size before any byte is read. On failure `error` names the file and the fix.
 */
#define ATOLL_SUITE_FILES "atoll.files"
#define ATOLL_SUITE_FILES_VERSION 1u

typedef struct atoll_file {
    uint32_t struct_size;      /* set by the plugin before read */
    const unsigned char *data; /* host-owned, `size` bytes */
    uint64_t size;
    const char *error;  /* NULL on success; host-owned, valid until release */
    void *host_private; /* the host's; do not touch */
} atoll_file;

typedef struct atoll_files_suite_v1 {
    uint32_t struct_size;
    /* Returns ATOLL_ERROR_NOT_FOUND for a missing file, ATOLL_ERROR_INVALID for a refused path
     * or a file over max_bytes, ATOLL_ERROR otherwise. */
    atoll_status (*read)(atoll_host *host, const char *path, uint64_t max_bytes, atoll_file *out);
    /* Frees what read lent, also after a failed read; safe on a zeroed atoll_file. */
    void (*release)(atoll_host *host, atoll_file *file);
} atoll_files_suite_v1;

/* ---------------------------------------------------------------------------------------------
 * Negotiation
 */
/* Plugin ids. An id is a name, never a path: the host looks for "<folder>/<id>.so" in its
 * plugin folders, so an id comes from scene files, `--set` and `--disable` and must not be able
 * to leave the folder. The grammar, enforced by the host wherever an id arrives (scene files,
 * command lines, `depends` lists, library file names, the static-plugin table) before any file
 * is looked at:
 *   - dot-separated labels, e.g. "org.atoll.sky"; a name without a dot ("sky") is short for
 *     "org.atoll.<name>";
 *   - each label 1..ATOLL_PLUGIN_ID_LABEL_MAX bytes of [a-z0-9_-], beginning with [a-z0-9];
 *   - at most ATOLL_PLUGIN_ID_MAX bytes in all (after the "org.atoll." prefix is added).
 * So no '/', '\', "..", NUL, control byte, space, upper case or non-ASCII byte can appear. */
#define ATOLL_PLUGIN_ID_MAX 128u
#define ATOLL_PLUGIN_ID_LABEL_MAX 63u

/* NULL when the `length` bytes at `id` are a valid plugin id; otherwise the rule they break,
 * with *offset (when not NULL) set to the first offending byte. `length` is explicit so a NUL
 * inside the text is seen as the violation it is. */
static inline const char *atoll_plugin_id_error(const char *id, size_t length, size_t *offset) {
    size_t k, label = 0;
    size_t where = 0;
    const char *rule = NULL;
    if (!id || length == 0) {
        rule = "a plugin id must not be empty";
    } else if (length > ATOLL_PLUGIN_ID_MAX) {
        rule = "a plugin id is at most 128 bytes long";
        where = ATOLL_PLUGIN_ID_MAX;
    } else {
        for (k = 0; k < length && !rule; ++k) {
            const unsigned char c = (unsigned char)id[k];
            const int lower = c >= 'a' && c <= 'z', digit = c >= '0' && c <= '9';
            where = k;
            if (c == '.') {
                if (label == 0) rule = "a plugin id has no empty label: no leading, trailing or doubled '.'";
                label = 0;
            } else if (!lower && !digit && c != '_' && c != '-') {
                rule = "a plugin id holds only [a-z0-9_-] and '.' (no '/', '\\', space, upper case, "
                       "control or non-ASCII byte)";
            } else if (label == 0 && !lower && !digit) {
                rule = "each label of a plugin id begins with [a-z0-9]";
            } else if (++label > ATOLL_PLUGIN_ID_LABEL_MAX) {
                rule = "each label of a plugin id is at most 63 bytes long";
            }
        }
        if (!rule && label == 0) {
            rule = "a plugin id has no empty label: no leading, trailing or doubled '.'";
            where = length - 1;
        }
    }
    if (rule && offset) *offset = where;
    return rule;
}

typedef struct atoll_plugin_info {
    uint32_t struct_size;
    const char *id;   /* required: a plugin id (see atoll_plugin_id_error), e.g. "org.atoll.sky" */
    const char *name; /* required: human name */
    uint32_t version_major, version_minor, version_patch;
    const char *const *depends;  /* plugin ids that must be loaded first; NULL-terminated; each
                                    must follow the id grammar or the plugin is refused */
    const char *const *provides; /* capabilities, e.g. "lights"; NULL-terminated */
    const char *description;
    /* Required. Register parameters, resources, passes, drawables, panels. *user is handed back
     * to shutdown. On failure log why and return non-OK; shutdown is not called. */
    atoll_status (*init)(atoll_host *host, void **user);
    void (*shutdown)(void *user);
} atoll_plugin_info;

typedef struct atoll_negotiation {
    uint32_t struct_size;
    uint32_t host_abi_min;         /* in */
    uint32_t host_abi_max;         /* in */
    atoll_get_suite_fn get_suite;  /* in */
    uint32_t abi_version;          /* out: chosen; when none is in common, the plugin's own */
    const atoll_plugin_info *info; /* out: static storage, valid while loaded */
} atoll_negotiation;

/* Exported by every plugin as ATOLL_ENTRY_SYMBOL. Returns ATOLL_ERROR_ABI (and still fills
 * info when it can) when no version is in common. */
typedef atoll_status (*atoll_negotiate_fn)(atoll_negotiation *negotiation);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ATOLL_PLUGIN_H */
