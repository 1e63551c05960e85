cmake_minimum_required(VERSION 3.25)
project(hfblocks VERSION 0.1.0 DESCRIPTION "Axis-aligned height-field block decomposition" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Our own asserts stay on in every build (they guard programmer errors and cost little);
# CGAL's and Eigen's internal debug checks are switched off outside Debug builds.
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")
add_compile_definitions($<$<NOT:$<CONFIG:Debug>>:CGAL_NDEBUG> $<$<NOT:$<CONFIG:Debug>>:EIGEN_NO_DEBUG>)

option(HFB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HFB_BUILD_BENCH "Build the benchmark programs" ON)

find_package(CGAL REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc osi-clp)

# The library: one folder per pipeline stage under src/hfb/.
file(GLOB_RECURSE HFB_SOURCES CONFIGURE_DEPENDS src/hfb/*.cpp)
add_library(hfb STATIC ${HFB_SOURCES})
add_library(hfb::hfb ALIAS hfb)
target_include_directories(hfb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hfb
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL TBB::tbb Boost::boost PNG::PNG PkgConfig::CBC)
target_compile_options(hfb PRIVATE -Wall -Wextra)
# report.html's scripts (three.js from viewer/node_modules), compiled in.
include(cmake/viewer_assets.cmake)

# The command-line tool.
file(GLOB HFB_APP_SOURCES CONFIGURE_DEPENDS apps/hfblocks/*.cpp)
add_executable(hfblocks ${HFB_APP_SOURCES})
target_link_libraries(hfblocks PRIVATE hfb::hfb CLI11::CLI11)
target_compile_options(hfblocks PRIVATE -Wall -Wextra)

if(HFB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HFB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
