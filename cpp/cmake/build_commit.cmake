# swarm_build_commit(VAR): VAR is the source tree's git HEAD, with "+dirty" when a tracked file the package
# is built from differs from it (results, docs and tests do not count), or "unknown" when the tree is not a
# git checkout (an sdist) or git is missing.
function(swarm_build_commit var)
  set(commit "unknown")
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE head RESULT_VARIABLE head_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no --
                            CMakeLists.txt pyproject.toml cpp python missions
                    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE changes RESULT_VARIABLE status_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(head_rc EQUAL 0 AND status_rc EQUAL 0)
      set(commit "${head}")
      if(NOT changes STREQUAL "")
        set(commit "${head}+dirty")
      endif()
    endif()
  endif()
  set(${var} "${commit}" PARENT_SCOPE)
endfunction()
