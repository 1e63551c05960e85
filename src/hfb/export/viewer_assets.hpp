// The report page's scripts and style, embedded at build time by cmake/viewer_assets.cmake
// (three.js from viewer/node_modules, installed by scripts/setup; the page's own code from
// viewer/), so that report.html needs no other file and no server.
#pragma once

#include <string_view>

namespace hfb::viewer_assets {

std::string_view three_version();    ///< e.g. "0.187.0"
std::string_view three_core_js();    ///< three/build/three.core.js
std::string_view three_module_js();  ///< three/build/three.module.js (imports ./three.core.js)
std::string_view report_js();        ///< viewer/report.js: the page's module
std::string_view report_css();       ///< viewer/report.css

}  // namespace hfb::viewer_assets
