# Benchmark programs: built with the project, never run by the tests (see scripts/bench).
find_package(benchmark REQUIRED)
file(GLOB HFB_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
foreach(source ${HFB_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hfb::hfb benchmark::benchmark)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  # Where the shared models are looked for (bench_support.hpp, models_dir).
  target_compile_definitions(${name} PRIVATE HFB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The validator's benchmark cuts a shared model into blocks with CGAL.
target_link_libraries(validate_bench PRIVATE CGAL::CGAL)

# The pipeline's benchmark runs the CLI as a child process on the shared models (scripts/bench).
target_link_libraries(decompose_bench PRIVATE CLI11::CLI11)
target_compile_definitions(decompose_bench PRIVATE
  HFB_CLI_PATH="$<TARGET_FILE:hfblocks>"
  HFB_BENCH_WORK_DIR="${CMAKE_BINARY_DIR}/bench-work")
add_dependencies(decompose_bench hfblocks)
