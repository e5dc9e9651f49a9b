cmake_minimum_required(VERSION 3.25)
project(pancake VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the simulation is the product, and Debug is 20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Same bits for any thread count and any machine of this kind: no -ffast-math, no FMA
# contraction that the compiler may apply in one place and not another. -fno-math-errno
# changes no result: std::sqrt of a negative number is still NaN, it only no longer sets
# errno, which nothing reads, so the square root is one instruction with no library call
# beside it (measured alone it changed no timing; tests/bench/HISTORY.md).
# -falign-functions=64 starts every function on a cache line, so that a change in one file
# does not shift another file's loops across line boundaries: without it, builds of the same
# hot code measured up to 3% apart (the neighbour list's filter took 25% more samples after
# an unrelated change in contacts.cpp), which hid changes of that size in side-by-side runs.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno -falign-functions=64)

# ---- dependencies: every one a Debian package; say which is missing ----
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkg-config' (or run ./setup.sh)")
endif()

function(pancake_require_pkg var module debpkg)
  pkg_check_modules(${var} QUIET IMPORTED_TARGET ${module})
  if(NOT ${var}_FOUND)
    message(FATAL_ERROR "${module} not found: install the Debian package '${debpkg}' (or run ./setup.sh)")
  endif()
endfunction()

function(pancake_require_cmake name debpkg)
  find_package(${name} CONFIG QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "${name} not found: install the Debian package '${debpkg}' (or run ./setup.sh)")
  endif()
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "Eigen3 not found: install the Debian package 'libeigen3-dev' (or run ./setup.sh)")
endif()
pancake_require_cmake(tomlplusplus libtomlplusplus-dev)
pancake_require_cmake(CLI11 libcli11-dev)
pancake_require_pkg(PNG libpng libpng-dev)
pancake_require_pkg(OSMESA osmesa libosmesa6-dev)
pancake_require_pkg(EGL egl libegl-dev)
pancake_require_pkg(AVCODEC libavcodec libavcodec-dev)
pancake_require_pkg(AVFORMAT libavformat libavformat-dev)
pancake_require_pkg(AVUTIL libavutil libavutil-dev)
pancake_require_pkg(SWSCALE libswscale libswscale-dev)
pancake_require_pkg(PLPLOT plplot libplplot-dev)
find_package(Threads REQUIRED)
find_package(OpenMP QUIET COMPONENTS CXX)

# PLplot draws through its cairo driver; without it no figure can be written.
file(GLOB _plplot_cairo /usr/lib/*/plplot*/drivers/cairo.so /usr/lib/plplot*/drivers/cairo.so)
if(NOT _plplot_cairo)
  message(FATAL_ERROR "PLplot's cairo driver not found: install the Debian package 'plplot-driver-cairo' (or run ./setup.sh)")
endif()

# ---- the library: every stage, one target that the app and the tests link against ----
file(GLOB_RECURSE PANCAKE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/core/*.cpp
  ${CMAKE_SOURCE_DIR}/src/scene/*.cpp
  ${CMAKE_SOURCE_DIR}/src/io/*.cpp
  ${CMAKE_SOURCE_DIR}/src/render/*.cpp
  ${CMAKE_SOURCE_DIR}/src/plot/*.cpp
  ${CMAKE_SOURCE_DIR}/src/study/*.cpp
  ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
list(FILTER PANCAKE_SOURCES EXCLUDE REGEX ".*/src/app/main\\.cpp$")

add_library(pancake_lib STATIC ${PANCAKE_SOURCES})
target_include_directories(pancake_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(pancake_lib PUBLIC
  PANCAKE_VERSION="${PROJECT_VERSION}"
  PANCAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(pancake_lib PUBLIC
  Eigen3::Eigen tomlplusplus::tomlplusplus CLI11::CLI11
  PkgConfig::PNG PkgConfig::OSMESA PkgConfig::EGL
  PkgConfig::AVCODEC PkgConfig::AVFORMAT PkgConfig::AVUTIL PkgConfig::SWSCALE
  PkgConfig::PLPLOT Threads::Threads ${CMAKE_DL_LIBS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(pancake_lib PUBLIC OpenMP::OpenMP_CXX)
endif()

add_executable(pancake src/app/main.cpp)
target_link_libraries(pancake PRIVATE pancake_lib)

# shaders are found at run time next to the binary (installed) or in the source tree
add_custom_command(TARGET pancake POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory $<TARGET_FILE_DIR:pancake>/shaders
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_SOURCE_DIR}/shaders $<TARGET_FILE_DIR:pancake>/shaders)

install(TARGETS pancake RUNTIME DESTINATION bin)
install(DIRECTORY shaders/ DESTINATION share/pancake/shaders)

# ---- tests ----
option(PANCAKE_BUILD_TESTS "Build the test suites and benchmarks" ON)
if(PANCAKE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
