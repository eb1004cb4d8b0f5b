# import gripper_eval: the pipeline from Python (README "Python"). A module of its own beside
# app: it loads tasks through scene_capture as the command line does.
pybind11_add_module(gripper_eval_python MODULE NO_EXTRAS src/gripper_eval_module.cc)
set_target_properties(gripper_eval_python PROPERTIES OUTPUT_NAME gripper_eval)
target_link_libraries(gripper_eval_python PRIVATE ge::pipeline ge::scene_capture)

if(GE_BUILD_TESTS)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/gripper_eval_test.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(environment PYTHONPATH=$<TARGET_FILE_DIR:gripper_eval_python>
                  GE_BINARY=$<TARGET_FILE:gripper-eval>)
  if(GE_SANITIZE)
    # An instrumented module in an uninstrumented interpreter: the runtimes must be loaded
    # first, and the interpreter's own allocations are no leaks of ours.
    set(preload)
    foreach(sanitizer address:asan undefined:ubsan thread:tsan)
      string(REPLACE ":" ";" pair ${sanitizer})
      list(GET pair 0 name)
      list(GET pair 1 runtime)
      if(GE_SANITIZE MATCHES ${name})
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${runtime}.so
                        OUTPUT_VARIABLE library OUTPUT_STRIP_TRAILING_WHITESPACE)
        list(APPEND preload ${library})
      endif()
    endforeach()
    list(JOIN preload ":" preload)
    list(APPEND environment LD_PRELOAD=${preload} ASAN_OPTIONS=detect_leaks=0)
  endif()
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "${environment}" TIMEOUT 300)
endif()
