// The host's image service (ATOLL_SUITE_IMAGES): hardened reads of files that scenes name.
#pragma once

#include "atoll/plugin.h"
#include "image/image.hpp"

#include <filesystem>

namespace atl::host {

extern const atoll_images_suite_v1 k_images_suite;

// Root of "scene:" paths: the folder of the scene file applied last (process-wide, as the
// plugins that read it run in this process). Empty until a scene is applied.
void set_scene_folder(const std::filesystem::path &folder);
// Limits every load checks against the header before reading pixels.
void set_image_limits(const image::ReadLimits &limits);
image::ReadLimits image_limits();

// Resolves a plugin-given path (see plugin.h) under its root; throws image::ImageError
// naming the path and the rule it breaks.
std::filesystem::path resolve_image_path(const std::string &path, const std::filesystem::path &resource_dir,
                                         const char *what = "image");

// The host's file service (ATOLL_SUITE_FILES): whole files under the same path rules.
extern const atoll_files_suite_v1 k_files_suite;

// Defined in host.cpp: the plugin record is private there.
const char *plugin_resource_dir(atoll_host *host);

} // namespace atl::host
