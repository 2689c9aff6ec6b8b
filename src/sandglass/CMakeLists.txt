# Built-in default case: examples/pour/pour.yaml compiled into the library.
file(READ ${PROJECT_SOURCE_DIR}/examples/pour/pour.yaml SANDGLASS_DEFAULT_CASE)
configure_file(io/default_case.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass/io/default_case.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/pour/pour.yaml)

add_library(sandglass
  model/model.cpp
  model/restitution.cpp
  state/state.cpp
  neighbor/neighbor_list.cpp
  neighbor/mesh_grid.cpp
  integrate/step.cpp
  io/units.cpp
  io/case_file.cpp
  io/case_materials.cpp
  io/case_particles.cpp
  io/case_walls.cpp
  io/case_settings.cpp
  io/case_insert.cpp
  io/case_phases.cpp
  io/case_probes.cpp
  io/output.cpp
  io/checkpoint.cpp
  run/runner.cpp
  run/start_check.cpp
  wall/wall.cpp
  wall/servo.cpp
  phase/phase.cpp
  probe/probe.cpp
  motion/schedule.cpp
  geometry/triangle_mesh.cpp
  geometry/stl_reader.cpp
  geometry/mesh_query.cpp
  geometry/primitives.cpp
  geometry/hourglass.cpp
  insert/insert.cpp
  insert/pour.cpp
  scenario/shear_analysis.cpp
  scenario/direct_shear.cpp
)
add_library(sandglass::sandglass ALIAS sandglass)
# the plotting scripts the direct_shear scenario calls (failing soft without python3-matplotlib)
set_source_files_properties(scenario/direct_shear.cpp PROPERTIES COMPILE_DEFINITIONS
                            SANDGLASS_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_compile_features(sandglass PUBLIC cxx_std_20)
target_include_directories(sandglass PUBLIC ${PROJECT_SOURCE_DIR}/src
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sandglass PUBLIC yaml-cpp fmt::fmt PRIVATE sandglass_warnings)
if(SANDGLASS_OPENMP)
  target_link_libraries(sandglass PUBLIC OpenMP::OpenMP_CXX)
endif()
