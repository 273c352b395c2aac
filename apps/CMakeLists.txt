add_subdirectory(io)
if(COPVK_BUILD_APPS)
  add_subdirectory(copvk)
endif()
