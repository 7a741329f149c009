# CMake toolchain file: cross-compile for 64-bit Windows with MinGW-w64
# (Debian package gcc-mingw-w64-x86-64). The top-level build uses it for the
# binaries/win64 and binaries/x86_64-windows DLLs of the FMUs
# (cmake/cross_binaries.cmake); by hand:
#   cmake -S . -B build-win64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-mingw-w64-x86_64.cmake \
#         -DATTITUDE_FMU_BINARIES_ONLY=ON -DFMI2_HEADERS_DIR=<folder with fmi2Functions.h>
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)

set(MINGW_TRIPLET x86_64-w64-mingw32)
set(CMAKE_C_COMPILER ${MINGW_TRIPLET}-gcc)
set(CMAKE_RC_COMPILER ${MINGW_TRIPLET}-windres)

set(CMAKE_FIND_ROOT_PATH /usr/${MINGW_TRIPLET})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# libgcc linked in: the DLLs import Windows system DLLs only (KERNEL32, msvcrt);
# symbol tables stripped (-s): the exports stay
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-static-libgcc -s")
set(CMAKE_EXE_LINKER_FLAGS_INIT -static-libgcc)
