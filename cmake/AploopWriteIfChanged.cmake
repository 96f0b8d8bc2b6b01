# aploop_write_if_changed(<file> <content>): writes the file only when its
# content differs, so the build scripts that generate ctest and source files
# (AploopTestSuites.cmake, apps/aploop/forwarded_commands.cmake) leave an
# unchanged file's time alone and nothing depending on it is redone.
function(aploop_write_if_changed file content)
  if(EXISTS "${file}")
    file(READ "${file}" old)
    if(old STREQUAL content)
      return()
    endif()
  endif()
  file(WRITE "${file}" "${content}")
endfunction()
