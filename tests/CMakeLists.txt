find_package(Catch2 2 REQUIRED)

add_executable(repose_tests
  test_main.cpp test_scene.cpp test_contact_law.cpp test_neighbours.cpp
  test_collisions.cpp test_friction.cpp test_settling.cpp test_slice_angle.cpp test_analysis.cpp)
target_link_libraries(repose_tests PRIVATE repose_engine repose_analysis Catch2::Catch2)
target_include_directories(repose_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(repose_tests PRIVATE REPOSE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Tiers by cost: unit (< 1 s each), physics (golden physics, < 10 s each), smoke (CLI
# runs of every shipped config, shortened). Long validation runs carry the label "long".
add_test(NAME unit COMMAND repose_tests "[unit]")
set_tests_properties(unit PROPERTIES LABELS unit)
add_test(NAME physics COMMAND repose_tests "[physics]")
set_tests_properties(physics PROPERTIES LABELS physics)

add_test(NAME smoke_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/smoke.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(smoke_cli PROPERTIES LABELS smoke)
add_test(NAME smoke_bad_scenes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scenes.sh $<TARGET_FILE:repose> ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(smoke_bad_scenes PROPERTIES LABELS smoke)
add_test(NAME physics_quickstart_angles COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/quickstart_angles.sh $<TARGET_FILE:repose> ${CMAKE_SOURCE_DIR})
set_tests_properties(physics_quickstart_angles PROPERTIES LABELS physics-run TIMEOUT 900)
