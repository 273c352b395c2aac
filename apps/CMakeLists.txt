if(COPVK_WITH_IO)
  add_subdirectory(io)
endif()
