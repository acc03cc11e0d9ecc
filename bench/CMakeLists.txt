# robodyn_bench: the C++ microbenchmark (bench/README.md). The Pinocchio side,
# bench/pinocchio_bench.cpp, is built by bench/compare.py against the `pin` wheel.
add_executable(robodyn_bench bench.cpp)
target_link_libraries(robodyn_bench PRIVATE robodyn::robodyn)
target_compile_options(robodyn_bench PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)

# the installed executable finds librobodyn (and, in a wheel, urdfdom) relative to itself
if(ROBODYN_BUILD_PYTHON)
  set_target_properties(robodyn_bench PROPERTIES INSTALL_RPATH "$ORIGIN/../lib;$ORIGIN/../../cmeel.prefix/lib")
else()
  set_target_properties(robodyn_bench PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
install(TARGETS robodyn_bench RUNTIME DESTINATION ${ROBODYN_BIN_DIR})
