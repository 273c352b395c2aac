# Runs spirv-val on every embedded SPIR-V module; fails on the first invalid one.
list(LENGTH MODULES count)
if(count EQUAL 0)
  message(FATAL_ERROR "no SPIR-V modules to validate")
endif()
foreach(module IN LISTS MODULES)
  execute_process(COMMAND ${SPIRV_VAL} --target-env ${TARGET_ENV} ${module}
                  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "spirv-val rejected ${module}:\n${out}${err}")
  endif()
endforeach()
message(STATUS "spirv-val: ${count} modules valid")
