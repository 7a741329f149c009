# The binaries/win64 DLLs of the FMUs. A CMake build has one toolchain, so this
# configures the same source tree a second time, as an external project with
# the MinGW-w64 toolchain file and ATTITUDE_FMU_BINARIES_ONLY (the FMU shared
# libraries only), in <build>/win64. add_fmu copies its DLLs into the FMUs.
#
# Defines WIN64_BINARY_DIR and the target win64_binaries when the cross compiler
# is installed; otherwise says so in one line, and the FMUs carry linux64 only.
option(ATTITUDE_WIN64 "also cross-compile binaries/win64 with MinGW-w64 when it is installed" ON)

set(WIN64_BINARY_DIR "")
if(ATTITUDE_WIN64 AND NOT WIN32)
    find_program(MINGW_W64_GCC x86_64-w64-mingw32-gcc)
    if(EXISTS "${MINGW_W64_GCC}")
        include(ExternalProject)
        set(WIN64_BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/win64)
        set(win64_dlls "")
        foreach(name ${ATTITUDE_FMU_NAMES})
            list(APPEND win64_dlls ${WIN64_BINARY_DIR}/${name}.dll)
        endforeach()
        ExternalProject_Add(win64_binaries
            SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
            BINARY_DIR ${WIN64_BINARY_DIR}
            CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/toolchain-mingw-w64-x86_64.cmake
                       -DATTITUDE_FMU_BINARIES_ONLY=ON -DFMI2_HEADERS_DIR=${FMI2_HEADERS_DIR}
                       -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
            BUILD_ALWAYS ON
            INSTALL_COMMAND ""
            BUILD_BYPRODUCTS ${win64_dlls})
    else()
        message(NOTICE "win64: no x86_64-w64-mingw32-gcc, so the FMUs carry binaries/linux64 only "
                       "(install gcc-mingw-w64-x86-64 for binaries/win64, then configure again)")
    endif()
endif()
