# Compile flags of the kernel translation units, one per instruction set (render/isa_*.cpp).
# Source properties are per directory, so every target that compiles these files (libclouds,
# bench/scaling_probe) calls clouds_kernel_flags() with the path of libclouds/src.
#
# -fno-trapping-math: the kernels never read the floating-point exception flags, and with
# trapping math GCC keeps any select over an operation that may raise one (a comparison, a
# division, a double-to-float conversion) as a branch, so loops over lanes such as the
# shells' double intersection stay scalar. It changes no value (the tests compare every
# ISA's bits with the scalar build's).
function(clouds_kernel_flags src)
  set_source_files_properties(${src}/render/isa_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
  set_source_files_properties(${src}/render/isa_sse4.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-msse4.2")
  set_source_files_properties(${src}/render/isa_avx2.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-mavx2")
  set_source_files_properties(${src}/render/isa_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-trapping-math;-mavx512f;-mavx512cd;-mavx512bw;-mavx512dq;-mavx512vl")
endfunction()
