# The Python bindings tested with python3 (tests/python/test_bindings.py): a generated humanoid
# through the bindings against the CLI, and (label `real`) 85_02 on the MakeHuman body decoded
# through the bindings against `boneless export`.
foreach(kind synthetic real)
  set(args)
  if(kind STREQUAL real)
    set(args --real Clip85_02)
  else()
    set(args Synthetic)
  endif()
  add_test(NAME python_bindings_${kind} COMMAND ${BONELESS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_bindings.py ${args})
  set_tests_properties(python_bindings_${kind} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BONELESS_EXE=$<TARGET_FILE:boneless>;BONELESS_DEFAULT_DATA=${BONELESS_DEFAULT_DATA_DIR}"
    TIMEOUT 600)
  if(kind STREQUAL real)
    set_tests_properties(python_bindings_${kind} PROPERTIES LABELS real)
  endif()
endforeach()
