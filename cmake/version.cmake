# Writes OUTPUT from INPUT with PERIDEAL_GIT_REVISION:
# the source tree's commit at build time, with "-dirty" when tracked files
# differ from it, or "unknown" outside a git checkout. Run at every build
# (cmake -P), so that the revision a run prints is the code it ran;
# configure_file() leaves OUTPUT untouched, and nothing is rebuilt, when the
# text is the same.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=7 HEAD
                OUTPUT_VARIABLE PERIDEAL_GIT_REVISION
                OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE _failed
                ERROR_QUIET)
if(_failed OR "${PERIDEAL_GIT_REVISION}" STREQUAL "")
  set(PERIDEAL_GIT_REVISION "unknown")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain
                          --untracked-files=no
                  OUTPUT_VARIABLE _changes
                  RESULT_VARIABLE _failed
                  ERROR_QUIET)
  if(NOT _failed AND NOT "${_changes}" STREQUAL "")
    set(PERIDEAL_GIT_REVISION "${PERIDEAL_GIT_REVISION}-dirty")
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
