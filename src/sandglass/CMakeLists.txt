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
  scenario/heap_inputs.cpp
  scenario/heap_angle.cpp
  scenario/min_bulk_density.cpp
  scenario/repose.cpp
)
add_library(sandglass::sandglass ALIAS sandglass)
target_compile_features(sandglass PUBLIC cxx_std_20)
target_include_directories(sandglass PUBLIC ${PROJECT_SOURCE_DIR}/src
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sandglass PUBLIC yaml-cpp fmt::fmt PRIVATE sandglass_warnings)
if(SANDGLASS_OPENMP)
  target_link_libraries(sandglass PUBLIC OpenMP::OpenMP_CXX)
endif()
