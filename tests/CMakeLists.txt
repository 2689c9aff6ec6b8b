find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per group; every test is labelled for ctest -L / -LE.
function(sandglass_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sandglass::sandglass GTest::gtest GTest::gtest_main
                        sandglass_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SANDGLASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             SANDGLASS_CLI="$<TARGET_FILE:sandglass-cli>")
  # one thread per test: ctest runs tests in parallel, and oversubscribed OpenMP spins
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60)
endfunction()

sandglass_test(unit_tests unit
  unit/model/restitution_test.cpp
  unit/model/adhesion_coarse_grain_test.cpp
  unit/contact/impact_test.cpp
  unit/io/units_test.cpp
  unit/io/case_file_test.cpp
  unit/neighbor/neighbor_list_test.cpp
  unit/neighbor/mesh_grid_test.cpp
  unit/neighbor/particle_order_test.cpp
  unit/core/aligned_test.cpp
  unit/core/least_squares_test.cpp
  unit/core/simd_test.cpp
  unit/integrate/determinism_test.cpp
  unit/integrate/pair_batch_test.cpp
  unit/integrate/pair_gather_test.cpp
  unit/integrate/vector_levels_test.cpp
  unit/io/export_walls_test.cpp
  unit/io/lammps_data_test.cpp
  unit/io/steps_per_contact_test.cpp
  unit/io/summary_test.cpp
)
sandglass_test(physics_normal_tests physics
  physics/hertz_impact_test.cpp
  physics/restitution_test.cpp
  physics/energy_test.cpp
  physics/energy_balance_test.cpp
  physics/oblique_impact_test.cpp
  physics/pair_contact_test.cpp
)
sandglass_test(physics_energy_tests physics physics/energy_ledger_test.cpp)
sandglass_test(physics_friction_tests physics
  physics/coulomb_incline_test.cpp
  physics/rolling_resistance_test.cpp
)
sandglass_test(physics_adhesion_tests physics
  physics/adhesion_test.cpp
  physics/linear_gravity_adhesion_test.cpp
  physics/overlap_history_adhesion_test.cpp
)
add_dependencies(unit_tests sandglass-cli)
sandglass_test(motion_tests unit
  unit/motion/schedule_test.cpp
  unit/motion/rotating_frame_test.cpp
)
sandglass_test(geometry_tests unit
  unit/geometry/sphere_triangle_test.cpp
  unit/geometry/mesh_contact_test.cpp
  unit/geometry/triangle_mesh_test.cpp
  unit/geometry/stl_reader_test.cpp
  unit/geometry/primitives_test.cpp
  unit/geometry/hourglass_test.cpp
)
sandglass_test(physics_motion_tests physics physics/moving_walls_test.cpp physics/centrifuge_test.cpp)
sandglass_test(physics_servo_tests physics physics/servo_test.cpp)
sandglass_test(hardening_tests unit unit/io/bad_cases_test.cpp unit/run/guards_test.cpp unit/run/checkpoint_test.cpp
                 unit/run/mesh_truncation_test.cpp)
add_dependencies(hardening_tests sandglass-cli)
sandglass_test(physics_mesh_tests physics physics/mesh_wall_test.cpp)
sandglass_test(physics_frustum_tests physics physics/frustum_wall_test.cpp)
# the shipped examples stay valid cases
foreach(example pour hourglass insert direct_shear hourglass-scenario min_bulk_density repose)
  add_test(NAME example_${example}_is_valid
           COMMAND sandglass-cli check ${PROJECT_SOURCE_DIR}/examples/${example}/${example}.yaml)
  set_tests_properties(example_${example}_is_valid PROPERTIES LABELS unit)
endforeach()
add_test(NAME example_study_case_is_valid
         COMMAND sandglass-cli check ${PROJECT_SOURCE_DIR}/examples/study/hourglass.yaml)
set_tests_properties(example_study_case_is_valid PROPERTIES LABELS unit)
# the peers' silo discharge cases run as they stand; they read the peers' packings from
# ../shared/peers/data (outside the repository): skipped (77) where that file is absent
foreach(n 5000 50000)
  set(packing ${PROJECT_SOURCE_DIR}/../shared/peers/data/packing_${n}.data)
  add_test(NAME example_peer_discharge_${n}_is_valid
           COMMAND sh -c "test -f \"$1\" || { echo \"$1 is absent: skipped\"; exit 77; }; exec \"$2\" check \"$3\""
                   sh ${packing} $<TARGET_FILE:sandglass-cli>
                   ${PROJECT_SOURCE_DIR}/bench/peer-discharge/discharge_${n}.yaml)
  set_tests_properties(example_peer_discharge_${n}_is_valid PROPERTIES LABELS unit
                       SKIP_RETURN_CODE 77)
endforeach()
sandglass_test(physics_sink_tests physics physics/sink_test.cpp)
sandglass_test(physics_periodic_tests physics physics/periodic_test.cpp)
sandglass_test(insert_tests unit unit/insert/insert_test.cpp)
sandglass_test(phase_tests unit unit/run/phases_test.cpp)
sandglass_test(thread_governor_tests unit unit/run/thread_governor_test.cpp)
# thread-count determinism of the hourglass (mesh flip, pours) and of a servo, sink and centrifuge
sandglass_test(thread_determinism_tests heavy unit/run/thread_determinism_test.cpp)
# re-analysis of a stored run (one small real hourglass run, a few seconds): label heavy
sandglass_test(reanalyse_tests heavy unit/run/reanalyse_test.cpp)
sandglass_test(probe_tests unit unit/probe/probe_test.cpp)
sandglass_test(scenario_tests unit unit/scenario/overrides_test.cpp unit/scenario/fit_test.cpp
  unit/scenario/scenario_test.cpp unit/scenario/check_json_test.cpp
  unit/scenario/coarse_grain_adhesion_test.cpp)
add_dependencies(scenario_tests sandglass-cli)
sandglass_test(shear_tests unit unit/scenario/shear_analysis_test.cpp
  unit/scenario/direct_shear_cli_test.cpp)
sandglass_test(physics_direct_shear_tests physics physics/direct_shear_test.cpp)
# the shear over three seeds (about a minute of one core): label heavy, not under the sanitizers
sandglass_test(physics_direct_shear_seeds_tests heavy physics/direct_shear_seeds_test.cpp)
sandglass_test(physics_direct_shear_long_tests long physics/direct_shear_long_test.cpp)
sandglass_test(scenario_heap_tests unit unit/scenario/heap_analysis_test.cpp
  unit/scenario/registry_test.cpp)
# the repose physics: the fast version in the default suite, the Table 1 one labelled long
sandglass_test(physics_heap_tests physics physics/heap_repose_test.cpp)
# the hourglass discharge without adhesion scales as sqrt(g) (two levels, two seeds each, about
# a minute of one core): label heavy, run by the release suite, left out of the sanitizer one
sandglass_test(physics_hourglass_flow_tests heavy physics/hourglass_flow_test.cpp)
sandglass_test(physics_heap_long_tests long physics/heap_repose_test.cpp)
target_compile_definitions(physics_heap_long_tests PRIVATE SANDGLASS_LONG_TESTS=1)
# the minimum bulk density of Table 1 beads (about a minute of one core): label heavy
sandglass_test(physics_min_bulk_density_tests heavy physics/min_bulk_density_test.cpp)
sandglass_test(study_tests unit unit/study/fit_test.cpp unit/study/root_finder_test.cpp
               unit/study/study_test.cpp unit/study/sweep_test.cpp)
add_executable(fake_engine support/fake_engine.cpp)
target_include_directories(fake_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fake_engine PRIVATE sandglass_warnings)
target_compile_definitions(study_tests PRIVATE FAKE_ENGINE="$<TARGET_FILE:fake_engine>")
add_dependencies(study_tests fake_engine sandglass-cli)
sandglass_test(study_process_tests unit unit/study/study_process_test.cpp)
target_compile_definitions(study_process_tests PRIVATE FAKE_ENGINE="$<TARGET_FILE:fake_engine>")
if(SANDGLASS_MPI_FOUND)
  target_compile_definitions(study_process_tests PRIVATE SANDGLASS_TEST_MPI=1)
endif()
add_dependencies(study_process_tests sandglass-cli fake_engine)
# small studies of the real engine (about a minute of one core): not under the sanitizers
sandglass_test(study_engine_tests heavy unit/study/study_engine_test.cpp)
add_dependencies(study_engine_tests sandglass-cli)
# the catalogue of bad study files through the real `sandglass study --dry-run`
sandglass_test(study_input_tests unit unit/study/bad_studies_test.cpp)
add_dependencies(study_input_tests sandglass-cli)
# the report in headless chromium (~20 s): in the default suite, so CI opens every report page
sandglass_test(study_browser_tests unit unit/study/study_browser_test.cpp)
target_compile_definitions(study_browser_tests PRIVATE FAKE_ENGINE="$<TARGET_FILE:fake_engine>")
add_dependencies(study_browser_tests sandglass-cli fake_engine)
# every relative link in README.md, ARCHITECTURE.md, docs/ and bench/results/ resolves to a file
# (and heading) of the repository (scripts/check_doc_links.py; Python's standard library only)
find_program(SANDGLASS_DOCS_PYTHON NAMES python3 HINTS /usr/bin)
if(SANDGLASS_DOCS_PYTHON)
  add_test(NAME docs_links COMMAND ${SANDGLASS_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_doc_links.py)
  set_tests_properties(docs_links PROPERTIES LABELS unit)
endif()
# the plotting scripts (scripts/plot_*.py, scripts/sandglass_plot.py) on small synthetic outputs,
# and their one behaviour without matplotlib (tests/scripts, pytest; the engine's side is
# plot_tests below)
if(SANDGLASS_DOCS_PYTHON)
  execute_process(COMMAND ${SANDGLASS_DOCS_PYTHON} -c "import pytest" RESULT_VARIABLE SANDGLASS_SCRIPTS_NO_PYTEST
                  OUTPUT_QUIET ERROR_QUIET)
  if(SANDGLASS_SCRIPTS_NO_PYTEST)
    message(WARNING "sandglass: pytest not found for ${SANDGLASS_DOCS_PYTHON}: the plotting scripts' "
                    "tests are not in the suite (scripts/install-deps.sh installs python3-pytest)")
  else()
    add_test(NAME scripts.pytest
             COMMAND ${SANDGLASS_DOCS_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/scripts)
    set_tests_properties(scripts.pytest PROPERTIES LABELS python)
  endif()
endif()
# the engine's one way to run a plotting script (run/plot.hpp), for the scenarios and the study
sandglass_test(plot_tests unit unit/run/plot_test.cpp)
