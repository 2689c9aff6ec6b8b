# Built-in default case: examples/pour/pour.yaml compiled into the library.
file(READ ${PROJECT_SOURCE_DIR}/examples/pour/pour.yaml SANDGLASS_DEFAULT_CASE)
configure_file(io/default_case.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass/io/default_case.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/pour/pour.yaml)

# The study's built-in default (examples/study/), compiled in.
file(READ ${PROJECT_SOURCE_DIR}/examples/study/study.yaml SANDGLASS_DEFAULT_STUDY)
file(READ ${PROJECT_SOURCE_DIR}/examples/study/hourglass.yaml SANDGLASS_DEFAULT_STUDY_CASE)
file(READ ${PROJECT_SOURCE_DIR}/docs/data/convergence/convergence.json SANDGLASS_DEFAULT_CONVERGENCE)
configure_file(study/default_study.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass/study/default_study.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/examples/study/study.yaml
             ${PROJECT_SOURCE_DIR}/examples/study/hourglass.yaml
             ${PROJECT_SOURCE_DIR}/docs/data/convergence/convergence.json)
# The plotting scripts and the module they share (scripts/), compiled in as a table of texts:
# run/plot.cpp writes the one it runs, and the module, to a private folder (run/plot.hpp), so the
# scenarios and the study draw their figures alike and an installed binary needs no source tree.
set(SANDGLASS_PLOT_TABLE "")
foreach(script sandglass_plot.py plot_heap.py plot_hourglass.py plot_run.py plot_shear.py
               plot_snapshots.py plot_study.py plot_sweep.py)
  file(READ ${PROJECT_SOURCE_DIR}/scripts/${script} text)
  string(FIND "${text}" ")sgpy\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "scripts/${script} holds )sgpy\", the end of the C++ raw string it goes in")
  endif()
  string(APPEND SANDGLASS_PLOT_TABLE "    {\"${script}\", R\"sgpy(${text})sgpy\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/${script})
endforeach()
configure_file(run/plot_scripts.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass/run/plot_scripts.hpp @ONLY)
# git describe, baked in at every build (the header changes only when the version does)
add_custom_target(sandglass_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass/version.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass/version.hpp
  COMMENT "" VERBATIM)

add_library(sandglass
  model/model.cpp
  model/restitution.cpp
  model/time_step.cpp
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
  io/lammps_data.cpp
  io/output.cpp
  io/checkpoint.cpp
  io/overrides.cpp
  run/runner.cpp
  run/thread_governor.cpp
  run/reanalyse.cpp
  run/simulation.cpp
  run/run_file.cpp
  run/start_check.cpp
  run/load_case.cpp
  run/child.cpp
  run/plot.cpp
  wall/wall.cpp
  wall/servo.cpp
  phase/phase.cpp
  probe/probe.cpp
  motion/schedule.cpp
  geometry/triangle_mesh.cpp
  geometry/stl_reader.cpp
  geometry/mesh_query.cpp
  geometry/primitives.cpp
  geometry/region.cpp
  geometry/hourglass.cpp
  insert/insert.cpp
  insert/pour.cpp
  insert/lattice.cpp
  scenario/scenario.cpp
  scenario/inputs.cpp
  scenario/registry.cpp
  scenario/multi_run.cpp
  scenario/fit.cpp
  scenario/hourglass.cpp
  scenario/shear_analysis.cpp
  scenario/direct_shear.cpp
  scenario/heap_inputs.cpp
  scenario/min_bulk_density.cpp
  scenario/repose.cpp
  scenario/heap_registry.cpp
  study/study_file.cpp
  study/fit.cpp
  study/root_finder.cpp
  study/executor.cpp
  study/mpi.cpp
  study/study.cpp
  study/report.cpp
  study/report_kit.cpp
  study/laws.cpp
  study/laws_report.cpp
  study/sweep.cpp
  study/command.cpp
)
add_library(sandglass::sandglass ALIAS sandglass)
# the library's settings, for the engine's library and (below) the Python module's copy
function(sandglass_library_settings lib)
  add_dependencies(${lib} sandglass_version)
  target_compile_features(${lib} PUBLIC cxx_std_20)
  target_include_directories(${lib} PUBLIC ${PROJECT_SOURCE_DIR}/src
                             PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(${lib} PUBLIC yaml-cpp fmt::fmt PRIVATE sandglass_warnings)
  if(SANDGLASS_OPENMP)
    target_link_libraries(${lib} PUBLIC OpenMP::OpenMP_CXX)
  endif()
  if(SANDGLASS_MPI_FOUND)
    target_link_libraries(${lib} PRIVATE MPI::MPI_CXX)
    target_compile_definitions(${lib} PRIVATE SANDGLASS_HAVE_MPI=1)
  endif()
endfunction()
sandglass_library_settings(sandglass)
# The Python module needs position-independent code; a second copy of the library is built so
# for it alone: built PIC, the engine's force pass ran 12 % slower (sandglass_discharge 5000, one
# thread, 8.8 against 10.0 Mps/s, interleaved), so the executable keeps the non-PIC library.
if(SANDGLASS_PYTHON_FOUND)
  get_target_property(SANDGLASS_SOURCES sandglass SOURCES)
  add_library(sandglass_pic STATIC ${SANDGLASS_SOURCES})
  set_target_properties(sandglass_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
  sandglass_library_settings(sandglass_pic)
endif()
