# C++ tests of robodyn: part of the top-level build, or a standalone project against an
# installed robodyn (cmake -S tests/cpp -B build -DCMAKE_PREFIX_PATH=<prefix>).
cmake_minimum_required(VERSION 3.18)
project(robodyn_tests LANGUAGES CXX)

if(NOT TARGET robodyn::robodyn)
  find_package(robodyn REQUIRED)
endif()
enable_testing()

foreach(name allocation closed_forms identities builders errors elastic_allocation coriolis simulation task_space derivatives closed_chain threads urdf_export serialization lie_group)
  add_executable(test_${name} test_${name}.cpp)
  target_compile_features(test_${name} PRIVATE cxx_std_17)
  target_compile_options(test_${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
  target_link_libraries(test_${name} PRIVATE robodyn::robodyn)
  add_test(NAME cpp_${name} COMMAND test_${name})
endforeach()
# one Model shared by std::threads
find_package(Threads REQUIRED)
target_link_libraries(test_threads PRIVATE Threads::Threads)
