# CMake toolchain file: cross-compile for 64-bit ARM Linux with GCC (Debian package
# gcc-aarch64-linux-gnu). The top-level build uses it for the binaries/aarch64-linux
# libraries of the FMI 3.0 FMUs (cmake/cross_binaries.cmake); by hand:
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64-linux-gnu.cmake \
#         -DATTITUDE_FMU_BINARIES_ONLY=ON -DFMI2_HEADERS_DIR=<folder with fmi3Functions.h>
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CROSS_TRIPLET aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${CROSS_TRIPLET}-gcc)

set(CMAKE_FIND_ROOT_PATH /usr/${CROSS_TRIPLET})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# no fused multiply-add (GCC contracts a*b+c into one on aarch64, never on baseline
# x86_64): each operation rounds as on x86_64, so both platforms give the same results
set(CMAKE_C_FLAGS_INIT -ffp-contract=off)
