// Instruction-set selection at run time (render/isa.h).
#include "render/isa.h"

#include "clouds/error.h"

namespace clouds {

bool isaSupported(Isa isa) {
  switch (isa) {
    case Isa::Auto:
    case Isa::Scalar: return true;
    case Isa::Sse4: return __builtin_cpu_supports("sse4.2");
    case Isa::Avx2: return __builtin_cpu_supports("avx2");
    case Isa::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512cd");
  }
  return false;
}

Isa resolveIsa(Isa isa) {
  if (isa != Isa::Auto) return isa;
  for (Isa i : {Isa::Avx512, Isa::Avx2, Isa::Sse4})
    if (isaSupported(i)) return i;
  return Isa::Scalar;
}

const char* isaName(Isa isa) {
  switch (isa) {
    case Isa::Auto: return "auto";
    case Isa::Scalar: return "scalar";
    case Isa::Sse4: return "sse4";
    case Isa::Avx2: return "avx2";
    case Isa::Avx512: return "avx512";
  }
  return "?";
}

Isa parseIsa(const std::string& name) {
  for (Isa i : {Isa::Auto, Isa::Scalar, Isa::Sse4, Isa::Avx2, Isa::Avx512})
    if (name == isaName(i)) return i;
  throw Error("unknown ISA '" + name + "' (expected scalar, sse4, avx2, avx512 or auto)");
}

namespace {

/// The function of the ISA asked for (Isa::Auto: the widest this CPU runs).
template <class Fn>
Fn pick(Isa isa, Fn (*scalar)(), Fn (*sse4)(), Fn (*avx2)(), Fn (*avx512)()) {
  const Isa r = resolveIsa(isa);
  if (!isaSupported(r))
    throw Error(std::string("this CPU cannot run the ") + isaName(r) + " kernels (its widest are " +
                isaName(resolveIsa(Isa::Auto)) + ", which --isa auto picks)");
  switch (r) {
    case Isa::Sse4: return sse4();
    case Isa::Avx2: return avx2();
    case Isa::Avx512: return avx512();
    default: return scalar();
  }
}

}  // namespace

TileKernels selectTileKernels(Isa isa) {
  return pick(isa, tileKernels_scalar, tileKernels_sse4, tileKernels_avx2, tileKernels_avx512);
}

ShadowFunction selectShadowFunction(Isa isa) {
  return pick(isa, shadowFunction_scalar, shadowFunction_sse4, shadowFunction_avx2, shadowFunction_avx512);
}

QueryKernels selectQueryKernels(Isa isa) {
  return pick(isa, queryKernels_scalar, queryKernels_sse4, queryKernels_avx2, queryKernels_avx512);
}

MathProbeFunction selectMathProbeFunction(Isa isa) {
  return pick(isa, mathProbeFunction_scalar, mathProbeFunction_sse4, mathProbeFunction_avx2, mathProbeFunction_avx512);
}

}  // namespace clouds
