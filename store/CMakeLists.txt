add_library(ge_store src/store.cc)
add_library(ge::store ALIAS ge_store)
target_include_directories(ge_store PUBLIC include PRIVATE src)
target_link_libraries(ge_store PUBLIC ge::core PRIVATE SQLite::SQLite3)

ge_add_test(ge_store_test test/store_test.cc)
if(GE_BUILD_TESTS)
  target_link_libraries(ge_store_test PRIVATE ge::store)
endif()
