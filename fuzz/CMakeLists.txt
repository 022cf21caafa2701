# libFuzzer targets (configure with -DREPOSE_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++; see
# scripts/fuzz.sh). Each links libFuzzer's main.
foreach(target fuzz_scene fuzz_snapshot fuzz_figure_set fuzz_calibration fuzz_checkpoint fuzz_cached_result)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scene PRIVATE repose_scene)
target_link_libraries(fuzz_snapshot PRIVATE repose_io)
vtk_module_autoinit(TARGETS fuzz_snapshot MODULES VTK::IOXML)
# The planner only: no renderer.
target_link_libraries(fuzz_figure_set PRIVATE repose_report_data)
# The calibration file and its checks: no runs, no renderer.
target_link_libraries(fuzz_calibration PRIVATE repose_calibration_spec)
# The checkpoint reader and the checks a resume makes.
target_link_libraries(fuzz_checkpoint PRIVATE repose_io)
vtk_module_autoinit(TARGETS fuzz_checkpoint MODULES VTK::IOXML)
# The cache check of a figure set's or a calibration's result.json.
target_link_libraries(fuzz_cached_result PRIVATE repose_report_data)
