# Writes version.hpp at every build (cmake -P, see CMakeLists.txt), so that outputs never
# carry the revision of an older configure:
#   REPOSE_GIT_REVISION      git describe of the checkout ("-dirty" with uncommitted changes)
#   REPOSE_RESULTS_REVISION  a hash of the code that decides a run's results (the engine,
#                            scene, analysis, io, render, run and results folders and the build flags
#                            in cmake/results_flags.cmake; not CMakeLists.txt, whose source
#                            lists change with every new file), committed state plus any
#                            uncommitted diff of it. Figure-set
#                            cache keys use it, so a change to the docs, the tests or the
#                            report code does not throw away finished runs, and an uncommitted
#                            edit of the physics does.
# configure_file rewrites the header only when its text changes: no needless rebuilds.
set(results_paths engine scene analysis io render run results cmake/results_flags.cmake)
execute_process(COMMAND git describe --always --dirty --abbrev=12 WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE REPOSE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_failed)
if(git_failed OR NOT REPOSE_GIT_REVISION)
  set(REPOSE_GIT_REVISION "unknown")
  set(REPOSE_RESULTS_REVISION "unknown")
else()
  set(specs "")
  foreach(p ${results_paths})
    list(APPEND specs "HEAD:${p}")
  endforeach()
  execute_process(COMMAND git rev-parse ${specs} WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE trees ERROR_QUIET)
  execute_process(COMMAND git diff HEAD -- ${results_paths} WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE diff ERROR_QUIET)
  string(SHA1 digest "${trees}\n${diff}")
  string(SUBSTRING "${digest}" 0 16 REPOSE_RESULTS_REVISION)
endif()
configure_file(${SRC}/app/version.hpp.in ${OUT} @ONLY)
