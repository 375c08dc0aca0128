// libclouds.so exports its own namespace and nothing else (libclouds/exports.map): no
// instantiation of nlohmann_json, GLM, TBB or the standard library that a host application
// with its own versions of those would bind to.
#include <dlfcn.h>
#include <elf.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "clouds/renderer.h"

namespace {

/// The defined global and weak symbols of the ELF64 shared object at `path` (.dynsym).
std::vector<std::string> exportedSymbols(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> out;
  if (file.size() < sizeof(Elf64_Ehdr)) return out;
  Elf64_Ehdr eh;
  std::memcpy(&eh, file.data(), sizeof eh);
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS64) return out;
  auto section = [&](size_t i) {
    Elf64_Shdr sh;
    std::memcpy(&sh, file.data() + eh.e_shoff + i * eh.e_shentsize, sizeof sh);
    return sh;
  };
  for (size_t i = 0; i < eh.e_shnum; ++i) {
    const Elf64_Shdr sh = section(i);
    if (sh.sh_type != SHT_DYNSYM) continue;
    const Elf64_Shdr strings = section(sh.sh_link);
    for (size_t k = 0; k < sh.sh_size / sizeof(Elf64_Sym); ++k) {
      Elf64_Sym sym;
      std::memcpy(&sym, file.data() + sh.sh_offset + k * sizeof sym, sizeof sym);
      const int bind = ELF64_ST_BIND(sym.st_info);
      if (sym.st_shndx == SHN_UNDEF || (bind != STB_GLOBAL && bind != STB_WEAK)) continue;
      out.emplace_back(file.data() + strings.sh_offset + sym.st_name);
    }
  }
  return out;
}

}  // namespace

TEST(Exports, OnlyTheCloudsNamespace) {
  Dl_info info{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&clouds::defaultScene), &info), 0);
  const std::vector<std::string> symbols = exportedSymbols(info.dli_fname);
  ASSERT_GT(symbols.size(), 50u) << info.dli_fname;  // (the file was read and has a .dynsym)
  // mangled prefixes of clouds:: names: functions and objects, const members, local
  // statics, typeinfo and its name, vtables, VTTs, guard variables, thread-local wrappers
  const char* allowed[] = {"_ZN6clouds", "_ZNK6clouds", "_ZZN6clouds", "_ZZNK6clouds", "_ZTIN6clouds",
                           "_ZTSN6clouds", "_ZTVN6clouds", "_ZTTN6clouds", "_ZGVN6clouds", "_ZGVZN6clouds",
                           "_ZGVZNK6clouds", "_ZTHN6clouds", "_ZTWN6clouds"};
  bool sawApi = false;
  for (const std::string& s : symbols) {
    bool ok = false;
    for (const char* prefix : allowed) ok = ok || s.rfind(prefix, 0) == 0;
    EXPECT_TRUE(ok) << info.dli_fname << " exports " << s;
    sawApi = sawApi || s.find("renderPlate") != std::string::npos;
  }
  EXPECT_TRUE(sawApi) << "renderPlate is not exported";
}
