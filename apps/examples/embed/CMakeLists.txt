# A user's project that embeds the installed set library:
#   cmake -S apps/examples/embed -B build-embed -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(embed_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(switchyard CONFIG REQUIRED)
add_executable(embed_example main.cpp)
target_link_libraries(embed_example PRIVATE switchyard::sets)
