# A project that uses an installed cagecast the way a plugin author would:
#   cmake -S tests/downstream -B build-downstream -DCMAKE_PREFIX_PATH=<cagecast install prefix>
# downstream_c (C99) calls the C API and loads downstream_module (a C++17 module using
# cagecast.hpp) with dlopen, as a DCC loads a plug-in.
cmake_minimum_required(VERSION 3.20)
project(cagecast_downstream LANGUAGES C CXX)

find_package(cagecast 1.0 CONFIG REQUIRED)

add_library(downstream_module MODULE downstream_module.cpp)
target_link_libraries(downstream_module PRIVATE cagecast::cagecast)
set_target_properties(downstream_module PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
                                                   CXX_VISIBILITY_PRESET hidden)
target_compile_options(downstream_module PRIVATE -Wall -Wextra -Werror -pedantic)

add_executable(downstream_c downstream.c)
target_link_libraries(downstream_c PRIVATE cagecast::cagecast ${CMAKE_DL_LIBS})
set_target_properties(downstream_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(downstream_c PRIVATE -Wall -Wextra -Werror -pedantic)
target_compile_definitions(downstream_c PRIVATE "DOWNSTREAM_MODULE=\"$<TARGET_FILE:downstream_module>\"")
add_dependencies(downstream_c downstream_module)
