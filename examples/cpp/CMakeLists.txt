# SPDX-License-Identifier: MPL-2.0
# A program that uses the installed isosym library, as a user's project would:
#   cmake --install build --prefix /tmp/isosym-prefix
#   cmake -S examples/cpp -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/isosym-prefix
#   cmake --build /tmp/consumer && /tmp/consumer/symmetry_group [MESH]
cmake_minimum_required(VERSION 3.22)
project(isosym_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(isosym 0.1 REQUIRED)
add_executable(symmetry_group symmetry_group.cpp)
target_link_libraries(symmetry_group PRIVATE isosym::isosym)
target_compile_options(symmetry_group PRIVATE -Wall -Wextra)
