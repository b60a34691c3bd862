// Helpers of the scene-file tests: what parse_scene refuses, and where a text sits.
#pragma once

#include "scene/scene_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace atl::test {

// The message parse_scene throws, or a test failure when it accepts the text.
inline std::string error_of(const std::string &text) {
    try {
        scene::parse_scene(text, "x.json");
    } catch (const scene::SceneError &e) {
        return e.what();
    }
    ADD_FAILURE() << "accepted: " << text;
    return {};
}

// "LINE:COL" of the first occurrence of `needle` at or after `from`, counted independently of
// the parser.
inline std::string pos_of(const std::string &text, const std::string &needle, std::size_t from = 0) {
    const auto offset = text.find(needle, from);
    EXPECT_NE(offset, std::string::npos) << needle;
    const auto line_start = text.rfind('\n', offset);
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + offset, '\n');
    const std::size_t column = line_start == std::string::npos ? offset + 1 : offset - line_start;
    return std::to_string(line) + ":" + std::to_string(column);
}

} // namespace atl::test
