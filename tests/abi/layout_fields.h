/* Every field and every fixed value of ABI 1, as X-macros. layout_v1.c expands them against
 * the frozen header (plugin_v1.h), layout_current.c against today's; AbiV1Test requires each
 * v1 field at the same offset with the same size, and each value unchanged. ABI_V1_FIELDS and
 * ABI_V1_VALUES never change: plugin_v1.h is frozen.
 *
 * ABI_ADDED_FIELDS lists what today's header added since, struct by struct in declaration
 * order, and ABI_STRUCTS every struct of today's header; layout_current.c alone expands them.
 * AbiV1Test requires the added fields after their struct's v1 fields, in this order, and the
 * listed fields to fill each struct to its size: a field added to plugin.h without a line here
 * fails the test, so add one at the end of its struct's group with every new field. */
#ifndef ATOLL_ABI_LAYOUT_FIELDS_H
#define ATOLL_ABI_LAYOUT_FIELDS_H

/* One entry a line, as written: clang-format would run the X-macro lists together. */
/* clang-format off */

#include <stddef.h>

typedef struct abi_entry {
    const char *name;
    size_t offset, size; /* for values: offset holds the value, size is 0 */
} abi_entry;

#define ABI_V1_FIELDS(X) \
    X(atoll_value, f) X(atoll_value, i) X(atoll_value, v) \
    X(atoll_param_desc, struct_size) X(atoll_param_desc, name) X(atoll_param_desc, type) \
    X(atoll_param_desc, default_value) X(atoll_param_desc, min) X(atoll_param_desc, max) \
    X(atoll_param_desc, step) X(atoll_param_desc, flags) X(atoll_param_desc, enum_names) \
    X(atoll_param_desc, label) X(atoll_param_desc, description) X(atoll_param_desc, reference_value) \
    X(atoll_param_desc, sweep_values) X(atoll_param_desc, sweep_count) \
    X(atoll_resource_desc, struct_size) X(atoll_resource_desc, name) X(atoll_resource_desc, format) \
    X(atoll_resource_desc, width) X(atoll_resource_desc, height) X(atoll_resource_desc, scale) \
    X(atoll_resource_desc, flags) \
    X(atoll_camera, view) X(atoll_camera, projection) X(atoll_camera, position) \
    X(atoll_camera, near_plane) X(atoll_camera, far_plane) X(atoll_camera, fov_y_radians) \
    X(atoll_pass_services, struct_size) X(atoll_pass_services, texture) X(atoll_pass_services, draw_drawables) \
    X(atoll_pass_context, struct_size) X(atoll_pass_context, time) X(atoll_pass_context, frame) \
    X(atoll_pass_context, width) X(atoll_pass_context, height) X(atoll_pass_context, output_width) \
    X(atoll_pass_context, output_height) X(atoll_pass_context, camera) X(atoll_pass_context, services) \
    X(atoll_pass_context, framebuffer) \
    X(atoll_pass_desc, struct_size) X(atoll_pass_desc, name) X(atoll_pass_desc, reads) \
    X(atoll_pass_desc, writes) X(atoll_pass_desc, execute) X(atoll_pass_desc, user) \
    X(atoll_pass_desc, flags) X(atoll_pass_desc, order) X(atoll_pass_desc, depends_hash) \
    X(atoll_draw_context, struct_size) X(atoll_draw_context, phase) X(atoll_draw_context, camera) \
    X(atoll_draw_context, time) X(atoll_draw_context, frame) \
    X(atoll_drawable_desc, struct_size) X(atoll_drawable_desc, name) X(atoll_drawable_desc, phases) \
    X(atoll_drawable_desc, draw) X(atoll_drawable_desc, user) X(atoll_drawable_desc, bounds_min) \
    X(atoll_drawable_desc, bounds_max) \
    X(atoll_widgets, struct_size) X(atoll_widgets, slider_float) X(atoll_widgets, checkbox) \
    X(atoll_widgets, color_edit3) X(atoll_widgets, combo) X(atoll_widgets, text) \
    X(atoll_panel_desc, struct_size) X(atoll_panel_desc, title) X(atoll_panel_desc, draw) \
    X(atoll_panel_desc, user) \
    X(atoll_core_suite_v1, struct_size) X(atoll_core_suite_v1, log) \
    X(atoll_core_suite_v1, gl_get_proc_address) X(atoll_core_suite_v1, resource_dir) \
    X(atoll_registry_suite_v1, struct_size) X(atoll_registry_suite_v1, add_parameter) \
    X(atoll_registry_suite_v1, add_resource) X(atoll_registry_suite_v1, add_pass) \
    X(atoll_registry_suite_v1, add_drawable) X(atoll_registry_suite_v1, add_panel) \
    X(atoll_params_suite_v1, struct_size) X(atoll_params_suite_v1, get) X(atoll_params_suite_v1, generation) \
    X(atoll_shader_source, struct_size) X(atoll_shader_source, stage) X(atoll_shader_source, path) \
    X(atoll_shader_source, defines) \
    X(atoll_shaders_suite_v1, struct_size) X(atoll_shaders_suite_v1, build_program) \
    X(atoll_image, struct_size) X(atoll_image, width) X(atoll_image, height) X(atoll_image, channels) \
    X(atoll_image, pixels) X(atoll_image, file_channels) X(atoll_image, bits_per_channel) \
    X(atoll_image, is_float) X(atoll_image, format) X(atoll_image, error) X(atoll_image, host_private) \
    X(atoll_images_suite_v1, struct_size) X(atoll_images_suite_v1, load) X(atoll_images_suite_v1, release) \
    X(atoll_plugin_info, struct_size) X(atoll_plugin_info, id) X(atoll_plugin_info, name) \
    X(atoll_plugin_info, version_major) X(atoll_plugin_info, version_minor) \
    X(atoll_plugin_info, version_patch) X(atoll_plugin_info, depends) X(atoll_plugin_info, provides) \
    X(atoll_plugin_info, description) X(atoll_plugin_info, init) X(atoll_plugin_info, shutdown) \
    X(atoll_negotiation, struct_size) X(atoll_negotiation, host_abi_min) X(atoll_negotiation, host_abi_max) \
    X(atoll_negotiation, get_suite) X(atoll_negotiation, abi_version) X(atoll_negotiation, info)

/* Values a v1 plugin compiled in. Suite versions may rise (a higher version extends a lower
 * one), so they are not here: the host must still serve version 1, which the plugin test checks. */
#define ABI_V1_VALUES(X) \
    X(ATOLL_ABI_VERSION_MIN) \
    X(ATOLL_OK) X(ATOLL_ERROR) X(ATOLL_ERROR_ABI) X(ATOLL_ERROR_INVALID) X(ATOLL_ERROR_NOT_FOUND) \
    X(ATOLL_ERROR_UNSUPPORTED) \
    X(ATOLL_LOG_DEBUG) X(ATOLL_LOG_INFO) X(ATOLL_LOG_WARNING) X(ATOLL_LOG_ERROR) \
    X(ATOLL_PARAM_FLOAT) X(ATOLL_PARAM_INT) X(ATOLL_PARAM_BOOL) X(ATOLL_PARAM_ENUM) X(ATOLL_PARAM_VEC3) \
    X(ATOLL_PARAM_COLOR) X(ATOLL_PARAM_DIRECTION) \
    X(ATOLL_PARAM_LOG_SCALE) X(ATOLL_PARAM_QUALITY_KNOB) X(ATOLL_PARAM_NO_RANGE) \
    X(ATOLL_FORMAT_RGBA16F) X(ATOLL_FORMAT_RGBA8) X(ATOLL_FORMAT_RGBA32F) X(ATOLL_FORMAT_R32F) \
    X(ATOLL_FORMAT_DEPTH32F) X(ATOLL_FORMAT_DEPTH24_STENCIL8) X(ATOLL_RESOURCE_PERSISTENT) \
    X(ATOLL_PASS_SIDE_EFFECT) X(ATOLL_PASS_NO_FRAMEBUFFER) X(ATOLL_PHASE_DEPTH) X(ATOLL_PHASE_COLOR) \
    X(ATOLL_STAGE_VERTEX) X(ATOLL_STAGE_FRAGMENT) X(ATOLL_STAGE_GEOMETRY) X(ATOLL_STAGE_TESS_CONTROL) \
    X(ATOLL_STAGE_TESS_EVALUATION) X(ATOLL_STAGE_COMPUTE) X(ATOLL_IMAGE_ALL_CHANNELS)

/* Fields after v1's, and the structs and suites that v1 did not have. A new suite version
 * (atoll_registry_suite_v2) must start with the whole previous one at the same offsets. */
#define ABI_ADDED_FIELDS(X) \
    X(atoll_param_desc, default_string) X(atoll_param_desc, enum_aliases) X(atoll_param_desc, aliases) \
    X(atoll_resource_desc, layers) X(atoll_resource_desc, get_size) X(atoll_resource_desc, user) \
    X(atoll_pass_services, buffer) X(atoll_pass_services, drawables_generation) \
    X(atoll_pass_services, drawables_bounds) X(atoll_pass_services, draw_drawables_selected) \
    X(atoll_pass_services, drawables_generation_selected) \
    X(atoll_pass_context, instance) \
    X(atoll_pass_desc, optional_reads) X(atoll_pass_desc, enabled) X(atoll_pass_desc, instance_count) \
    X(atoll_pass_desc, instance_name) \
    X(atoll_drawable_desc, flags) X(atoll_drawable_desc, get_bounds) \
    X(atoll_entity_kind_desc, struct_size) X(atoll_entity_kind_desc, name) X(atoll_entity_kind_desc, max_count) \
    X(atoll_entity_kind_desc, label) X(atoll_entity_kind_desc, description) \
    X(atoll_entity_info, struct_size) X(atoll_entity_info, id) X(atoll_entity_info, name) \
    X(atoll_registry_suite_v2, struct_size) X(atoll_registry_suite_v2, add_parameter) \
    X(atoll_registry_suite_v2, add_resource) X(atoll_registry_suite_v2, add_pass) \
    X(atoll_registry_suite_v2, add_drawable) X(atoll_registry_suite_v2, add_panel) \
    X(atoll_registry_suite_v2, add_entity_kind) X(atoll_registry_suite_v2, add_entity_parameter) \
    X(atoll_params_suite_v2, struct_size) X(atoll_params_suite_v2, get) X(atoll_params_suite_v2, generation) \
    X(atoll_params_suite_v2, get_string) X(atoll_params_suite_v2, set_string) \
    X(atoll_entities_suite_v1, struct_size) X(atoll_entities_suite_v1, count) \
    X(atoll_entities_suite_v1, generation) X(atoll_entities_suite_v1, info) X(atoll_entities_suite_v1, get) \
    X(atoll_entities_suite_v1, get_string) \
    X(atoll_file, struct_size) X(atoll_file, data) X(atoll_file, size) X(atoll_file, error) \
    X(atoll_file, host_private) \
    X(atoll_files_suite_v1, struct_size) X(atoll_files_suite_v1, read) X(atoll_files_suite_v1, release) \
    X(atoll_images_suite_v2, struct_size) X(atoll_images_suite_v2, load) X(atoll_images_suite_v2, release) \
    X(atoll_images_suite_v2, load_memory)

#define ABI_STRUCTS(X) \
    X(atoll_value) X(atoll_param_desc) X(atoll_resource_desc) X(atoll_camera) X(atoll_pass_services) \
    X(atoll_pass_context) X(atoll_pass_desc) X(atoll_draw_context) X(atoll_drawable_desc) X(atoll_widgets) \
    X(atoll_panel_desc) X(atoll_entity_kind_desc) X(atoll_entity_info) X(atoll_core_suite_v1) \
    X(atoll_registry_suite_v1) X(atoll_registry_suite_v2) X(atoll_params_suite_v1) X(atoll_params_suite_v2) \
    X(atoll_entities_suite_v1) X(atoll_shader_source) X(atoll_shaders_suite_v1) X(atoll_image) \
    X(atoll_images_suite_v1) X(atoll_images_suite_v2) X(atoll_file) X(atoll_files_suite_v1) X(atoll_plugin_info) \
    X(atoll_negotiation)

typedef struct abi_struct {
    const char *name;
    size_t size, align;
} abi_struct;

#define ABI_FIELD_ENTRY(type, field) {#type "." #field, offsetof(type, field), sizeof(((type *)0)->field)},
#define ABI_VALUE_ENTRY(name) {#name, (size_t)(name), 0},
#define ABI_TABLE(symbol) \
    const abi_entry symbol[] = {ABI_V1_FIELDS(ABI_FIELD_ENTRY) ABI_V1_VALUES(ABI_VALUE_ENTRY) {NULL, 0, 0}}
#define ABI_ADDED_TABLE(symbol) const abi_entry symbol[] = {ABI_ADDED_FIELDS(ABI_FIELD_ENTRY) {NULL, 0, 0}}
/* C99 has no _Alignof: a struct's alignment is the offset of one placed after a char. */
#define ABI_ALIGN_PROBE(type) struct abi_align_##type { char c; type t; };
#define ABI_STRUCT_ENTRY(type) {#type, sizeof(type), offsetof(struct abi_align_##type, t)},
#define ABI_STRUCT_TABLE(symbol) \
    ABI_STRUCTS(ABI_ALIGN_PROBE) const abi_struct symbol[] = {ABI_STRUCTS(ABI_STRUCT_ENTRY) {NULL, 0, 0}}

/* clang-format on */

#endif
