# one subfolder per module; each adds its own test executables
foreach(sub core io runner render reports check)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
