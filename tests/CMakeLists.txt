find_package(Catch2 2 REQUIRED)

add_executable(repose_tests
  test_main.cpp test_scene.cpp test_stationarity.cpp test_presets.cpp test_contact_law.cpp test_hertz_mindlin.cpp test_neighbours.cpp
  test_collisions.cpp test_friction.cpp test_settling.cpp test_slice_angle.cpp test_analysis.cpp test_measure_window.cpp test_window_meter.cpp test_precision.cpp
  test_surface_maps.cpp test_render_images.cpp test_extremes.cpp test_threads.cpp test_periodic.cpp test_figures.cpp test_run_cursor.cpp
  test_calibration_search.cpp test_calibration_spec.cpp test_results_revision.cpp test_anchored_profile_fit.cpp test_io_files.cpp test_schema.cpp test_force_kernels.cpp test_wall_slip.cpp
  test_run_directory.cpp)
target_link_libraries(repose_tests PRIVATE repose_gl_shim repose_calibration repose_report repose_render repose_scene repose_engine repose_analysis Catch2::Catch2)
set_target_properties(repose_tests PROPERTIES ENABLE_EXPORTS ON)
target_include_directories(repose_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(repose_tests PRIVATE REPOSE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" REPOSE_BINARY_DIR="${CMAKE_BINARY_DIR}")

# Tiers by cost: unit (< 1 s each), physics (golden physics, < 10 s each), smoke (CLI
# runs of every shipped config, shortened). Long validation runs carry the label "long".
add_test(NAME unit COMMAND repose_tests "[unit]")
# Image-diff tests: views of fixed beds against tests/baselines/ (unit-tier cost).
add_test(NAME render_images COMMAND repose_tests "[render]~[unit]")
set_tests_properties(render_images PROPERTIES LABELS "render;unit")
set_tests_properties(unit PROPERTIES LABELS unit)
add_test(NAME physics COMMAND repose_tests "[physics]")
set_tests_properties(physics PROPERTIES LABELS physics)
# Scenes at the edges (high and low g, big grains, extreme restitution and stiffness, ...).
add_test(NAME extremes COMMAND repose_tests "[extremes]~[unit]")
set_tests_properties(extremes PROPERTIES LABELS extremes TIMEOUT 600)
add_test(NAME extremes_unit COMMAND repose_tests "[extremes][unit]")
set_tests_properties(extremes_unit PROPERTIES LABELS "extremes;unit")
set_tests_properties(physics PROPERTIES LABELS physics)

add_test(NAME smoke_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/smoke.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_cli PROPERTIES LABELS smoke)
add_test(NAME smoke_bad_scenes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scenes.sh $<TARGET_FILE:repose> ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(smoke_bad_scenes PROPERTIES LABELS smoke)
add_test(NAME physics_quickstart_angles COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/quickstart_angles.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(physics_quickstart_angles PROPERTIES LABELS physics-run TIMEOUT 900)
add_test(NAME smoke_render_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_cli.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_render_cli PROPERTIES LABELS smoke)
add_test(NAME smoke_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_resume PROPERTIES LABELS "smoke;resume" TIMEOUT 600)
# Figure sets: end to end, cache hits and misses, resume after SIGTERM/SIGKILL, 2 MPI ranks, bad sets.
add_test(NAME smoke_figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/figures.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_figures PROPERTIES LABELS "smoke;figures" TIMEOUT 600)

# --out never deletes what repose did not write (foreign files, interrupted runs, links).
add_test(NAME smoke_out_dir COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/out_dir.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_out_dir PROPERTIES LABELS smoke)
# One writer per run directory (the lock, --wait), and checkpoints copied from another run refused.
add_test(NAME smoke_writers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/writers.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_writers PROPERTIES LABELS smoke TIMEOUT 300)

# Calibration end to end on a tiny slab: recovers a known friction, resumes after SIGTERM, bad files.
add_test(NAME smoke_calibrate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_calibrate PROPERTIES LABELS "smoke;calibrate" TIMEOUT 600)

# scripts/test.sh runs one test per core (ctest -j"$(nproc)"; most tests use one core). COST is
# each test's seconds measured on this 2-core machine (2026-12-16), so that the longest start
# first on a fresh clone, which has no timing history. smoke_figures runs its points on every
# core and 2 MPI ranks, and physics has a 2-thread test (OpenMP threads that share a core with
# another test wait at every barrier: 120 s instead of 38), so each takes two slots.
set_tests_properties(smoke_resume PROPERTIES COST 340)
set_tests_properties(physics_quickstart_angles PROPERTIES COST 275)
set_tests_properties(smoke_cli PROPERTIES COST 220)
set_tests_properties(smoke_figures PROPERTIES COST 155 PROCESSORS 2)
set_tests_properties(smoke_calibrate PROPERTIES COST 95 PROCESSORS 2)
set_tests_properties(extremes PROPERTIES COST 75)
set_tests_properties(physics PROPERTIES COST 38 PROCESSORS 2)
add_test(NAME smoke_checkpoint_damage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/checkpoint_damage.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_checkpoint_damage PROPERTIES LABELS "smoke;resume")
add_test(NAME smoke_examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/examples.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_examples PROPERTIES LABELS "smoke;examples" TIMEOUT 600)
add_test(NAME smoke_installed_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/installed_package.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_installed_package PROPERTIES LABELS "smoke;examples" TIMEOUT 600)

# Beds to and from LAMMPS/LIGGGHTS (repose import, repose export).
add_test(NAME smoke_interop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/interop.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_interop PROPERTIES LABELS smoke)

# `import repose` (python/repose_module.cpp) from the build tree, with Debian's Python.
add_test(NAME smoke_python COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
set_tests_properties(smoke_python PROPERTIES LABELS "smoke;python" ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
# The schemas as jsonschema reads them: shipped configs valid offline, cross-key rules as the parser's.
add_test(NAME unit_schemas_jsonschema COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_schemas.py
         $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(unit_schemas_jsonschema PROPERTIES LABELS "unit;python")
