# Compile flags of the kernel translation units, one per instruction set (render/isa_*.cpp).
# Source properties are per directory, so every target that compiles these files (libclouds,
# bench/scaling_probe) calls clouds_kernel_flags() with the path of libclouds/src.
#
# -fno-trapping-math: the kernels never read the floating-point exception flags, and with
# trapping math GCC keeps any select over an operation that may raise one (a comparison, a
# division, a double-to-float conversion) as a branch, so loops over lanes such as the
# shells' double intersection stay scalar. It changes no value (the tests compare every
# ISA's bits with the scalar build's).
#
# GCC 12's AVX-512 intrinsic headers fill the unused merge operand of masked builtins with a
# self-initialised variable (_mm512_undefined_ps), which -Wuninitialized reports once per
# inlined intrinsic: about 1,800 false warnings in the AVX-512 unit (GCC bug 105593, fixed in
# GCC 13). They are silenced there only; the same kernel source compiles with the warnings on
# in the scalar, SSE4 and AVX2 units, so a real uninitialised read is still reported.
function(clouds_kernel_flags src)
  set(gcc12 "$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>")
  set(gcc12_intrinsics "$<${gcc12}:-Wno-uninitialized>;$<${gcc12}:-Wno-maybe-uninitialized>")
  set_source_files_properties(${src}/render/isa_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
  set_source_files_properties(${src}/render/isa_sse4.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-msse4.2")
  set_source_files_properties(${src}/render/isa_avx2.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-mavx2")
  set_source_files_properties(${src}/render/isa_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-trapping-math;-mavx512f;-mavx512cd;-mavx512bw;-mavx512dq;-mavx512vl;${gcc12_intrinsics}")
endfunction()
