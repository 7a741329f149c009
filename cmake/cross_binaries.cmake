# The FMUs' binaries for the platforms other than the build's own. A CMake build has one
# toolchain, so each is the same source tree configured a second time, as an external
# project with a toolchain file and ATTITUDE_FMU_BINARIES_ONLY (the FMU shared libraries
# of both editions only), in <build>/<ID>. add_fmu copies its libraries into the FMUs.
#
# cross_binaries(ID TOOLCHAIN <file> COMPILER <program> PACKAGE <Debian package>
#                SUFFIX <.dll|.so> FMI3_PLATFORM <tuple> [FMI2_PLATFORM <name>])
# adds, when the option ATTITUDE_<ID> is on and COMPILER is installed, the target
# <ID>_binaries and appends ID to CROSS_BUILDS, with CROSS_<ID>_DIR (the build folder),
# CROSS_<ID>_SUFFIX, CROSS_<ID>_FMI3_PLATFORM and CROSS_<ID>_FMI2_PLATFORM (empty when
# FMI 2.0 names no such platform). Without the compiler it says so in one line, and
# the FMUs carry the other platforms only.
set(CROSS_BUILDS "")
include(ExternalProject)

function(cross_binaries ID)
    cmake_parse_arguments(PARSE_ARGV 1 CROSS "" "TOOLCHAIN;COMPILER;PACKAGE;SUFFIX;FMI3_PLATFORM;FMI2_PLATFORM" "")
    set(folders binaries/${CROSS_FMI3_PLATFORM})
    if(CROSS_FMI2_PLATFORM)
        set(folders "binaries/${CROSS_FMI2_PLATFORM} and binaries/${CROSS_FMI3_PLATFORM}")
    endif()
    string(TOUPPER ${ID} option)
    option(ATTITUDE_${option} "also cross-compile ${folders} with ${CROSS_COMPILER} when it is installed" ON)
    if(NOT ATTITUDE_${option})
        return()
    endif()
    find_program(${option}_CROSS_COMPILER ${CROSS_COMPILER})
    if(NOT EXISTS "${${option}_CROSS_COMPILER}")
        message(NOTICE "${ID}: no ${CROSS_COMPILER}, so the FMUs carry no ${folders} "
                       "(install ${CROSS_PACKAGE} for them, then configure again)")
        return()
    endif()
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/${ID})
    set(libraries "")
    foreach(name ${ATTITUDE_FMU_NAMES})
        list(APPEND libraries ${dir}/${name}/fmi3-binary/${name}${CROSS_SUFFIX})
        if(CROSS_FMI2_PLATFORM)
            list(APPEND libraries ${dir}/${name}${CROSS_SUFFIX})
        endif()
    endforeach()
    ExternalProject_Add(${ID}_binaries
        SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
        BINARY_DIR ${dir}
        CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/${CROSS_TOOLCHAIN}
                   -DATTITUDE_FMU_BINARIES_ONLY=ON -DFMI2_HEADERS_DIR=${FMI2_HEADERS_DIR}
                   -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
        BUILD_ALWAYS ON
        INSTALL_COMMAND ""
        BUILD_BYPRODUCTS ${libraries})
    set(CROSS_BUILDS ${CROSS_BUILDS} ${ID} PARENT_SCOPE)
    set(CROSS_${ID}_DIR ${dir} PARENT_SCOPE)
    set(CROSS_${ID}_SUFFIX ${CROSS_SUFFIX} PARENT_SCOPE)
    set(CROSS_${ID}_FMI3_PLATFORM ${CROSS_FMI3_PLATFORM} PARENT_SCOPE)
    set(CROSS_${ID}_FMI2_PLATFORM "${CROSS_FMI2_PLATFORM}" PARENT_SCOPE)
endfunction()

if(NOT WIN32)
    cross_binaries(win64 TOOLCHAIN toolchain-mingw-w64-x86_64.cmake COMPILER x86_64-w64-mingw32-gcc
                   PACKAGE gcc-mingw-w64-x86-64 SUFFIX .dll FMI2_PLATFORM win64 FMI3_PLATFORM x86_64-windows)
endif()
if(NOT CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    cross_binaries(aarch64 TOOLCHAIN toolchain-aarch64-linux-gnu.cmake COMPILER aarch64-linux-gnu-gcc
                   PACKAGE gcc-aarch64-linux-gnu SUFFIX .so FMI3_PLATFORM aarch64-linux)
endif()
