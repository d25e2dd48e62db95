# One shared library per layer (src/layers.txt: the order and what each layer builds on), each
# linked to exactly the layers it names there, and the skinbot command on top.
#
# Shared, not static: every libskinbot_<layer>.so is linked with --no-undefined, so a layer that
# calls into a layer it does not build on fails at link time (a static archive would not notice
# until the final executable). The include direction is checked by the layering test
# (tests/layering). Sources are globbed per layer folder, so a new file pair needs no CMake edit.
# Heavy third-party libraries attach privately to the one layer that uses them.

# The data directory relative to the libraries' directory (core/data_dir.h): the installed
# libraries find share/skinbot from wherever the prefix was copied.
file(RELATIVE_PATH SKINBOT_LIB_TO_DATA_DIR ${CMAKE_INSTALL_FULL_LIBDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/skinbot)
configure_file(core/build_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/build_config.h @ONLY)
# The git revision for `skinbot --version`, read at configure time (only the command includes it).
set(SKINBOT_GIT_REVISION unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                  OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                  RESULT_VARIABLE rev_rc)
  if(rev_rc EQUAL 0 AND rev)
    set(SKINBOT_GIT_REVISION ${rev})
  endif()
endif()
configure_file(cli/git_revision.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/git_revision.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt)

# ---- what each layer uses besides other layers ----
set(SKINBOT_PUBLIC_DEPS_core Eigen3::Eigen)
set(SKINBOT_PRIVATE_DEPS_mesh CGAL::CGAL Threads::Threads)
set(SKINBOT_PRIVATE_DEPS_physics skinbot_cholmod Threads::Threads)
set(SKINBOT_PRIVATE_DEPS_io tomlplusplus::tomlplusplus)
set(SKINBOT_PUBLIC_DEPS_report nlohmann_json::nlohmann_json)
set(SKINBOT_PRIVATE_DEPS_report PkgConfig::OSMESA skinbot_opencv skinbot_hpdf)
set(SKINBOT_PRIVATE_INCLUDES_report ${MUSTACHE_INCLUDE_DIR})
set(SKINBOT_PRIVATE_DEPS_design CGAL::CGAL nlohmann_json::nlohmann_json)
set(SKINBOT_PRIVATE_DEPS_motion PkgConfig::IPOPT nlohmann_json::nlohmann_json)  # Ipopt adapter
set(SKINBOT_PRIVATE_DEPS_scenes skinbot_opencv)
set(SKINBOT_PUBLIC_DEPS_pipeline nlohmann_json::nlohmann_json)
set(SKINBOT_PRIVATE_INCLUDES_cli ${CLI11_INCLUDE_DIR})

# ---- the layers, bottom to top ----
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt layer_lines REGEX "^[a-z]")
set(SKINBOT_LAYER_LIBRARIES)
foreach(line IN LISTS layer_lines)
  string(REGEX REPLACE "[ \t]+" ";" fields "${line}")
  list(POP_FRONT fields layer)
  set(layer_deps)
  foreach(dep IN LISTS fields)
    if(NOT TARGET skinbot_${dep})
      message(FATAL_ERROR "src/layers.txt: layer '${layer}' builds on '${dep}', "
                          "which is not a layer on an earlier line")
    endif()
    list(APPEND layer_deps skinbot_${dep})
  endforeach()
  file(GLOB_RECURSE layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)

  if(layer STREQUAL "cli")
    # The top layer is the command itself.
    add_executable(skinbot ${layer_sources})
    # OpenMP only for omp_set_num_threads in main.cpp (one thread by default: deterministic
    # plans, README "Deterministic output").
    find_package(OpenMP REQUIRED COMPONENTS CXX)
    target_link_libraries(skinbot PRIVATE ${layer_deps} OpenMP::OpenMP_CXX)
    target_include_directories(skinbot PRIVATE ${SKINBOT_PRIVATE_INCLUDES_cli})
    target_compile_options(skinbot PRIVATE -Wall -Wextra -Wno-unused-parameter)
    # Exported as skinbot::cli (skinbot::skinbot is the library umbrella). The run path is
    # relative, so an installed prefix can be moved.
    file(RELATIVE_PATH bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
    set_target_properties(skinbot PROPERTIES EXPORT_NAME cli
                          INSTALL_RPATH "$ORIGIN/${bin_to_lib}")
    continue()
  endif()

  if(NOT layer_sources)
    # A layer with no code yet (motion, until the motion issue): a name to build on.
    add_library(skinbot_${layer} INTERFACE)
    target_link_libraries(skinbot_${layer} INTERFACE ${layer_deps})
  else()
    add_library(skinbot_${layer} SHARED ${layer_sources})
    target_link_libraries(skinbot_${layer}
      PUBLIC ${layer_deps} ${SKINBOT_PUBLIC_DEPS_${layer}}
      PRIVATE ${SKINBOT_PRIVATE_DEPS_${layer}})
    target_include_directories(skinbot_${layer} PRIVATE ${SKINBOT_PRIVATE_INCLUDES_${layer}})
    target_compile_options(skinbot_${layer} PRIVATE -Wall -Wextra -Wno-unused-parameter)
    target_link_options(skinbot_${layer} PRIVATE -Wl,--no-undefined)
    set_target_properties(skinbot_${layer} PROPERTIES INSTALL_RPATH "$ORIGIN")
  endif()
  if(layer STREQUAL "core")
    # One include root for every layer: #include "<layer>/<file>.h".
    # The headers are C++20: a consumer of the installed package compiles them as such.
    target_compile_features(skinbot_core PUBLIC cxx_std_20)
    # dladdr (core/data_dir.cpp): in libc since glibc 2.34, libdl before.
    target_link_libraries(skinbot_core PRIVATE ${CMAKE_DL_LIBS})
    target_include_directories(skinbot_core PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
      $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/skinbot>)
  endif()
  set_target_properties(skinbot_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(skinbot::${layer} ALIAS skinbot_${layer})
  list(APPEND SKINBOT_LAYER_LIBRARIES skinbot_${layer})
endforeach()
set(SKINBOT_LAYER_LIBRARIES ${SKINBOT_LAYER_LIBRARIES} PARENT_SCOPE)

# The umbrella: every layer (tests, benchmarks and other projects link this one).
add_library(skinbot_lib INTERFACE)
target_link_libraries(skinbot_lib INTERFACE ${SKINBOT_LAYER_LIBRARIES})
set_target_properties(skinbot_lib PROPERTIES EXPORT_NAME skinbot)
add_library(skinbot::skinbot ALIAS skinbot_lib)
