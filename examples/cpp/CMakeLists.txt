# A program that uses an installed robodyn:
#   cmake -S examples/cpp -B build -DCMAKE_PREFIX_PATH=<prefix holding lib/cmake/robodyn>
cmake_minimum_required(VERSION 3.18)
project(robodyn_example LANGUAGES CXX)

find_package(robodyn REQUIRED)

add_executable(app main.cpp)
target_compile_features(app PRIVATE cxx_std_17)
target_link_libraries(app robodyn::robodyn)
