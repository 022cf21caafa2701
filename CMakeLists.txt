cmake_minimum_required(VERSION 3.18)
project(repose VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include(cmake/results_flags.cmake)  # the build type and the flags that decide results (hashed)
option(REPOSE_FUZZ "Build the libFuzzer targets (clang) with sanitizers instead of the program" OFF)
if(REPOSE_FUZZ)
  # Everything is instrumented for coverage and checked by AddressSanitizer and UBSan.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
# Position-independent throughout: the Python module links the same static libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Plain structs are built by aggregate initialisation that leaves trailing defaulted members out.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)  # checkpoint checksums (CRC-32)
find_package(OpenMP REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc IOXML IOImage
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2 IOExport IOExportGL2PS IOExportPDF)
find_package(GLEW REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

# The git revision goes into every output; cmake/revision.cmake writes it at every build
# (and once now, so that the header exists before the first build).
set(REPOSE_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/version.hpp)
set(REPOSE_REVISION_COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${REPOSE_VERSION_HEADER}
    -DREPOSE_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/revision.cmake)
execute_process(COMMAND ${REPOSE_REVISION_COMMAND})
add_custom_target(repose_version ALL COMMAND ${REPOSE_REVISION_COMMAND} BYPRODUCTS ${REPOSE_VERSION_HEADER}
                  COMMENT "git revision -> version.hpp")

# The built-in materials (data/materials/*.json), embedded so that a scene can name one.
set(MATERIALS_EMBEDDED "")
file(GLOB MATERIAL_JSONS ${CMAKE_SOURCE_DIR}/data/materials/*.json)
foreach(m ${MATERIAL_JSONS})
  get_filename_component(stem ${m} NAME_WE)
  file(READ ${m} content)
  string(APPEND MATERIALS_EMBEDDED "        {\"${stem}.json\", R\"json(${content})json\"},\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MATERIAL_JSONS})
configure_file(scene/materials_embedded.cpp.in ${CMAKE_BINARY_DIR}/generated/materials_embedded.cpp @ONLY)

# engine: physics only (no VTK, no files, no JSON scenes): the physics scene, the step loop, phases.
add_library(repose_engine STATIC
  engine/physics_scene.cpp
  engine/contact_constants.cpp engine/laws/hertz_mindlin.cpp
  engine/neighbour_list.cpp engine/pair_memory.cpp
  engine/fill.cpp
  engine/engine.cpp engine/force_loop.cpp engine/force_kernel.cpp
  engine/run_phases.cpp)
# A program of one's own includes <repose/engine/engine.hpp> (or "engine/engine.hpp"), in this
# tree as installed: build/include/repose is a link to the source tree, and <repose/version.hpp>
# is generated. OpenMP is the engine's own detail: consumers link its runtime, not its flags.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/include)
file(CREATE_LINK ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/include/repose SYMBOLIC)
configure_file(cmake/repose_version.hpp.in ${CMAKE_BINARY_DIR}/public/repose/version.hpp @ONLY)
target_include_directories(repose_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include> $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/public>
                           $<INSTALL_INTERFACE:include/repose> $<INSTALL_INTERFACE:include>)
target_link_libraries(repose_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)
# The pair loop's lanes run on the vector unit only if the compiler may compute a lane's
# arithmetic before knowing it is a contact (no FP traps are enabled anywhere) and sqrt is an
# instruction (errno is never read). Neither changes a value: results stay bit-identical.
set_source_files_properties(engine/engine.cpp engine/force_loop.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

# scene: a JSON scene checked, echoed and hashed, presets, materials, the derived defaults
# (resolve_scene) and the limits checked before anything is allocated (run_estimate).
add_library(repose_scene STATIC
  scene/materials.cpp ${CMAKE_BINARY_DIR}/generated/materials_embedded.cpp
  scene/json_reader.cpp
  scene/scene_json.cpp
  scene/presets.cpp
  scene/resolve_scene.cpp
  scene/run_estimate.cpp)
target_include_directories(repose_scene PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/repose>)
target_link_libraries(repose_scene PUBLIC repose_engine nlohmann_json::nlohmann_json)

# analysis: angles and fits from snapshots (no VTK, no engine internals).
add_library(repose_analysis STATIC
  analysis/slice_angle.cpp analysis/statistics.cpp analysis/least_squares.cpp analysis/profile_fit.cpp
  analysis/angle_meter.cpp analysis/wall_slip.cpp analysis/theory.cpp analysis/curve_fits.cpp
  analysis/concentration_map.cpp analysis/height_field.cpp analysis/measure_window.cpp
  analysis/window_meter.cpp analysis/profile_csv.cpp analysis/anchored_profile_fit.cpp
  analysis/stationarity.cpp analysis/run_length.cpp)
target_include_directories(repose_analysis PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/repose>)
target_link_libraries(repose_analysis PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

# io: snapshot files (VTK XML), atomic writes.
add_library(repose_io STATIC io/atomic_file.cpp io/snapshot_vtp.cpp io/lammps_files.cpp io/drum_geometry.cpp io/snapshot_writer.cpp io/run_directory.cpp io/checkpoint.cpp io/out_dir_guard.cpp
  io/run_manifest.cpp io/dir_lock.cpp)
target_include_directories(repose_io PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/repose>)
target_link_libraries(repose_io PUBLIC repose_scene repose_engine ZLIB::ZLIB VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOXML)

# render: images and videos from snapshots, off screen through OSMesa (no X, no GPU).
# OSMesa is linked ahead of VTK so that the gl* symbols resolve to it.
add_library(repose_render STATIC
  render/image.cpp render/offscreen_canvas.cpp render/synthetic_snapshot.cpp render/props.cpp render/chart.cpp render/math_text.cpp
  render/views.cpp render/endcap_view.cpp render/middle_view.cpp render/surface_3d_view.cpp render/profile_view.cpp
  render/video_encoder.cpp render/render_observer.cpp render/chart_file.cpp)
target_include_directories(repose_render PUBLIC ${CMAKE_SOURCE_DIR} ${OSMESA_INCLUDE_DIR})
target_link_libraries(repose_render PUBLIC ${OSMESA_LIBRARY} repose_io repose_analysis
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::RenderingAnnotation VTK::IOImage
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2 VTK::IOExport VTK::IOExportPDF
  GLEW::GLEW ${CMAKE_DL_LIBS})
# report: figure sets (sweeps, cached runs, MPI), their figures and the report.
# The paper's digitized data is built in, so a report needs no data files at run time.
set(PAPER_EMBEDDED "")
file(GLOB PAPER_CSVS ${CMAKE_SOURCE_DIR}/data/paper/*.csv)
foreach(csv ${PAPER_CSVS})
  get_filename_component(stem ${csv} NAME_WE)
  file(READ ${csv} content)
  string(APPEND PAPER_EMBEDDED "        {\"${stem}\", R\"csv(${content})csv\"},\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PAPER_CSVS})
configure_file(figures/paper_data_embedded.cpp.in ${CMAKE_BINARY_DIR}/generated/paper_data_embedded.cpp @ONLY)
# report_data: a set's parsing, its plan and its figures' numbers (no VTK, no processes),
# so that the set's fuzz target builds without the renderer.
add_library(repose_report_data STATIC
  figures/figure_set.cpp figures/figure_plan.cpp study/point_plan.cpp figures/paper_data.cpp ${CMAKE_BINARY_DIR}/generated/paper_data_embedded.cpp
  figures/figure_data.cpp figures/figure_series.cpp figures/figure_kinds.cpp figures/shortcut_bias.cpp figures/repeat_scatter.cpp
  figures/paper_fits.cpp report/measured_presets.cpp report/report_input.cpp results/cached_result.cpp results/run_result.cpp
  figures/kinds/theta_omega.cpp figures/kinds/theta_d.cpp figures/kinds/zeta_r_vs_d_r.cpp figures/kinds/zeta_d_vs_d_r.cpp
  figures/kinds/theta_g.cpp figures/kinds/theta_wall_friction.cpp figures/kinds/zeta_r_vs_g.cpp
  figures/kinds/zeta_r_vs_omega.cpp figures/kinds/profiles.cpp figures/kinds/images.cpp figures/kinds/tradeoff.cpp)
target_include_directories(repose_report_data PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(repose_report_data PUBLIC repose_analysis repose_scene repose_engine ZLIB::ZLIB)
add_dependencies(repose_report_data repose_version)
add_library(repose_report STATIC
  study/point_runner.cpp report/figure_plot.cpp report/report_writer.cpp study/mpi_world.cpp study/plan_runs.cpp report/report_document.cpp
  report/figure_set_session.cpp report/campaign_summary.cpp)
target_include_directories(repose_report PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(repose_report PUBLIC repose_report_data repose_render repose_io repose_analysis repose_engine MPI::MPI_C)
add_dependencies(repose_report repose_version)

# calibration: `repose calibrate` (the search knows nothing of scenes; the session runs its
# evaluations through the figure-set machinery).
# calibration_spec: the search and the file's parsing (no VTK, no processes), for its fuzz target.
add_library(repose_calibration_spec STATIC calibration/response_surface_search.cpp calibration/target_quantities.cpp
  calibration/calibration_spec.cpp)
target_include_directories(repose_calibration_spec PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(repose_calibration_spec PUBLIC repose_report_data repose_scene repose_engine Eigen3::Eigen)
add_library(repose_calibration STATIC calibration/calibration_session.cpp calibration/calibration_report.cpp)
target_include_directories(repose_calibration PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(repose_calibration PUBLIC repose_calibration_spec repose_report Eigen3::Eigen)
add_dependencies(repose_calibration repose_version)

# The GL shim must sit in each executable (see render/gl_shim.cpp).
add_library(repose_gl_shim OBJECT render/gl_shim.cpp)
target_include_directories(repose_gl_shim PRIVATE ${OSMESA_INCLUDE_DIR})

# The preset study's measurements, built in so that result.json can quote them.
set(PRESETS_MEASURED_JSON ${CMAKE_SOURCE_DIR}/data/presets/measured.json)
set(PRESETS_MEASURED "")
if(EXISTS ${PRESETS_MEASURED_JSON})
  file(READ ${PRESETS_MEASURED_JSON} PRESETS_MEASURED)
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PRESETS_MEASURED_JSON})
configure_file(run/presets_measured.cpp.in ${CMAKE_BINARY_DIR}/generated/presets_measured.cpp @ONLY)

# One run of a scene as library code (run/run_session.hpp): observers, checkpoints, result.json.
add_library(repose_run STATIC run/run_session.cpp run/describe.cpp run/preset_report.cpp run/measure_saved_run.cpp run/render_saved_run.cpp
            ${CMAKE_BINARY_DIR}/generated/presets_measured.cpp)
target_include_directories(repose_run PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(repose_run PUBLIC repose_render repose_report_data repose_io repose_analysis repose_scene repose_engine)
add_dependencies(repose_run repose_version)

# `repose bench` as library code (bench/bench_session.hpp).
add_library(repose_bench STATIC bench/bench_session.cpp bench/memory.cpp)
target_include_directories(repose_bench PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(repose_bench PUBLIC repose_run repose_io repose_scene repose_engine)
add_dependencies(repose_bench repose_version)

add_executable(repose app/main.cpp app/run_command.cpp app/bench_command.cpp app/presets_command.cpp app/analysis_commands.cpp app/render_command.cpp app/figures_command.cpp app/calibrate_command.cpp app/interop_command.cpp app/cli_checks.cpp app/check_command.cpp)
target_include_directories(repose PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(repose PRIVATE repose_gl_shim repose_bench repose_run repose_calibration repose_report repose_render repose_io repose_analysis CLI11::CLI11)
set_target_properties(repose PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(repose repose_version)
vtk_module_autoinit(TARGETS repose MODULES VTK::IOXML)

# `import repose` (python/repose_module.cpp; docs/python.md), for Debian's Python 3, in
# build/python/ and installed to lib/python3/dist-packages. It runs no renderer: VTK's
# headless GL needs python/../render/gl_shim.cpp in the executable, which Python is not.
if(NOT REPOSE_FUZZ)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for (Debian's)")
  find_package(pybind11 2.6 CONFIG REQUIRED)
  pybind11_add_module(repose_python MODULE python/repose_module.cpp)
  set_target_properties(repose_python PROPERTIES OUTPUT_NAME repose LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_include_directories(repose_python PRIVATE ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(repose_python PRIVATE repose_run repose_report repose_io repose_scene repose_engine)
  # The `repose` program a figure set's runs are: this build's, or the installed one.
  target_compile_definitions(repose_python PRIVATE REPOSE_BUILD_PROGRAM="$<TARGET_FILE:repose>"
                                                   REPOSE_INSTALLED_PROGRAM="${CMAKE_INSTALL_PREFIX}/bin/repose")
  add_dependencies(repose_python repose_version repose)
  vtk_module_autoinit(TARGETS repose_python MODULES VTK::IOXML)
  install(TARGETS repose_python LIBRARY DESTINATION lib/python3/dist-packages)
endif()


# The library a user's own program builds on: engine (physics, step loop, phases), scene
# (JSON scenes, presets, materials), analysis (angle meter, fits) and io (snapshots,
# checkpoints), installed with their headers under include/repose and a CMake package:
# find_package(repose) gives repose::engine, repose::scene, repose::analysis and repose::io (examples/ builds against it; examples/README.md). The
# command-line program goes to bin/, the built-in docs and configs to share/repose.
foreach(lib engine scene analysis io)
  add_library(repose::${lib} ALIAS repose_${lib})
  set_target_properties(repose_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
include(CMakePackageConfigHelpers)
# Two export sets: the engine, scene and analysis need no VTK; io (snapshot files) does, and
# find_package(repose COMPONENTS engine scene) leaves VTK alone.
install(TARGETS repose_engine repose_scene repose_analysis repose EXPORT reposeTargets ARCHIVE DESTINATION lib RUNTIME DESTINATION bin)
install(TARGETS repose_io EXPORT reposeIoTargets ARCHIVE DESTINATION lib)
set_target_properties(repose PROPERTIES EXPORT_NAME repose)
install(DIRECTORY engine scene analysis io DESTINATION include/repose FILES_MATCHING PATTERN "*.hpp")
install(FILES render/render_request.hpp DESTINATION include/repose/render)  # a scene's render requests: plain data
install(EXPORT reposeTargets NAMESPACE repose:: DESTINATION lib/cmake/repose)
install(EXPORT reposeIoTargets NAMESPACE repose:: DESTINATION lib/cmake/repose)
install(FILES ${CMAKE_BINARY_DIR}/public/repose/version.hpp DESTINATION include/repose)
configure_package_config_file(cmake/reposeConfig.cmake.in ${CMAKE_BINARY_DIR}/reposeConfig.cmake INSTALL_DESTINATION lib/cmake/repose)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/reposeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/reposeConfig.cmake ${CMAKE_BINARY_DIR}/reposeConfigVersion.cmake DESTINATION lib/cmake/repose)
install(DIRECTORY docs configs examples DESTINATION share/repose)
# The calibration configs' targets (../../data/paper/*.csv from configs/calibration/).
install(DIRECTORY data/paper DESTINATION share/repose/data)
install(FILES LICENSE CITATION.cff DESTINATION share/doc/repose)

if(NOT REPOSE_FUZZ)
  add_subdirectory(examples)
endif()

if(REPOSE_FUZZ)
  add_subdirectory(fuzz)
else()
  enable_testing()
  add_subdirectory(tests)
endif()
