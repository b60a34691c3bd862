// The canvas the test host loads when no plugin under test creates scene.color or scene.depth.
#ifndef ATOLL_TESTHOST_CANVAS_HPP
#define ATOLL_TESTHOST_CANVAS_HPP

#include "plugin/plugin_library.hpp"

namespace atl::testhost {
inline constexpr const char *k_canvas_id = "org.atoll.testhost.canvas";
plugin::StaticPlugin canvas_plugin();
} // namespace atl::testhost

#endif // ATOLL_TESTHOST_CANVAS_HPP
