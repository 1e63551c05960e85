find_package(GTest REQUIRED)
include(GoogleTest)

# Shared helpers for the tests (invariant checkers, paths to the shared models).
file(GLOB HFB_TEST_SUPPORT CONFIGURE_DEPENDS support/*.cpp)
add_library(hfb_test_support STATIC ${HFB_TEST_SUPPORT})
target_include_directories(hfb_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# CGAL is available to tests for independent oracles (exact intersection tests and the like).
target_link_libraries(hfb_test_support PUBLIC hfb::hfb GTest::gtest CGAL::CGAL)
target_compile_definitions(hfb_test_support PUBLIC
  HFB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HFB_CLI_PATH="$<TARGET_FILE:hfblocks>")
add_dependencies(hfb_test_support hfblocks)

# One executable per tests/<name>_test.cpp.
file(GLOB HFB_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp)
foreach(source ${HFB_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hfb_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
