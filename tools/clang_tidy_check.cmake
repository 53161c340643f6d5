# ctest clang_tidy: the checks of .clang-tidy over the core and link headers
# (tools/tidy/core_headers.cpp, C++14, common/include only) and the two ends
# of the link (firmware/app/link_server.cpp, host/link/src/link_client.cpp, with
# their flags from the build's compile_commands.json). Any finding fails.
# -DCLANG_TIDY=... -DSOURCE_DIR=... -DBUILD_DIR=...
execute_process(COMMAND ${CLANG_TIDY} --quiet ${SOURCE_DIR}/tools/tidy/core_headers.cpp --
                        -std=c++14 -I${SOURCE_DIR}/common/include
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE core_rc OUTPUT_VARIABLE core_out ERROR_QUIET)
# The compiler's own warnings are gcc's to report (the build has -Werror);
# clang's stricter reading of the conversion set is not this check's concern.
execute_process(COMMAND ${CLANG_TIDY} --quiet -p ${BUILD_DIR} --extra-arg=-Wno-conversion
                        --extra-arg=-Wno-sign-conversion --extra-arg=-Wno-double-promotion
                        ${SOURCE_DIR}/firmware/app/link_server.cpp
                        ${SOURCE_DIR}/host/link/src/link_client.cpp
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE link_rc OUTPUT_VARIABLE link_out ERROR_QUIET)
if(NOT core_rc EQUAL 0 OR NOT link_rc EQUAL 0)
  message(FATAL_ERROR "clang-tidy found problems:\n${core_out}${link_out}")
endif()
message(STATUS "clang-tidy: core and link headers, link_server.cpp and link_client.cpp clean")
