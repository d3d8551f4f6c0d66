cmake_minimum_required(VERSION 3.25)
project(esmservo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ESM_WERROR "Treat compiler warnings as errors" OFF)

# Warnings apply to our own targets only: third-party headers come in as SYSTEM includes.
add_library(esm_warnings INTERFACE)
target_compile_options(esm_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${ESM_WERROR}>:-Werror>)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# Every binary in one folder, and the data files at ../share/esmservo from it, as in an installation
# (common/include/esm/data_files.hpp finds them there).
include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(ESM_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/esmservo)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# Found once here: Debian's apriltag export set refuses a second find_package in a sibling folder.
find_package(apriltag REQUIRED)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(common)
add_subdirectory(lcmtypes)
add_subdirectory(math)
add_subdirectory(driver)
add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(vision)
add_subdirectory(scene)
add_subdirectory(messages)
add_subdirectory(tools)
add_subdirectory(tests)
