# A project outside esmservo that uses its control laws through the installed CMake package.
cmake_minimum_required(VERSION 3.25)
project(esmservo_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(esmservo 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE esm::esm_controller)
