# The documents: every relative link and cited path resolves (check_links.py), and no tracked
# file or later commit message reads as a work log (no_worklog_words.py); each script's
# --self-test plants what it must catch. Seconds, no build needed.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(_check check_links no_worklog_words)
    add_test(NAME docs.${_check} COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/${_check}.py ${PROJECT_SOURCE_DIR})
    add_test(NAME docs.${_check}.self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/${_check}.py --self-test)
    # 77: not a git checkout (a source tarball), nothing to check
    set_tests_properties(docs.${_check} docs.${_check}.self_test PROPERTIES LABELS docs TIMEOUT 60 SKIP_RETURN_CODE 77)
  endforeach()
endif()
