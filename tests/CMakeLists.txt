# Each tests/<module>/ folder builds two GoogleTest binaries from its files:
#   <module>_gradcheck_tests from *_gradcheck_test.cpp (CTest label "gradcheck")
#   <module>_tests           from the other *_test.cpp  (CTest label "unit")
# Test helpers shared inside a folder go in *_testing.{h,cpp}.
function(sixpack_module_tests module)
  file(GLOB all_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  file(GLOB grad_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_gradcheck_test.cpp)
  file(GLOB helpers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_testing.cpp)
  set(unit_tests ${all_tests})
  if(grad_tests)
    list(REMOVE_ITEM unit_tests ${grad_tests})
  endif()
  foreach(kind unit gradcheck)
    if(kind STREQUAL "unit")
      set(sources ${unit_tests})
      set(target ${module}_tests)
    else()
      set(sources ${grad_tests})
      set(target ${module}_gradcheck_tests)
    endif()
    if(sources)
      add_executable(${target} ${sources} ${helpers})
      target_link_libraries(${target} PRIVATE sixpack_${module} ${ARGN} GTest::gtest GTest::gmock
                                              GTest::gtest_main)
      target_compile_definitions(${target} PRIVATE
                                 SIXPACK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
      gtest_discover_tests(${target} PROPERTIES LABELS ${kind} DISCOVERY_TIMEOUT 120
                           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    endif()
  endforeach()
endfunction()

foreach(module core autograd models losses render data train eval cli)  # cli: its own CMakeLists
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
