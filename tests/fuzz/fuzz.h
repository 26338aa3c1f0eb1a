// What every fuzz target checks: the bytes go to one reader (or to extract()), which may refuse
// them only with armature::Error naming the input; any other exception, a crash, a sanitizer
// report, a hang or a blown memory limit is a finding. What is accepted must also round-trip or
// be reproducible, as each target says.
//
// Built two ways (tests/fuzz/CMakeLists.txt): with clang's libFuzzer (./run.sh fuzz SECONDS),
// and in every ordinary build with replay_main.cc, which feeds each file of the committed corpus
// once; ctest runs that replay, so the corpus and every crash found are regression tests.
#pragma once

#include "armature/types.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace armature::fuzz {

// The name the targets give their input; a refusal's message must contain it.
inline const std::string kSource = "fuzz-input";

// A property that does not hold: print it and abort, which both drivers report with the input.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz: %s\n", what.c_str());
  std::abort();
}

// Runs `read`; an Error is a refusal and must name what it refuses: one of `names` (the input,
// kSource unless given, or the option at fault). Returns whether the input was accepted.
template <typename Read>
bool accepts(Read&& read, const std::vector<std::string>& names = {kSource}) {
  try {
    read();
    return true;
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const std::string& name : names) {
      if (message.find(name) != std::string::npos) return false;
    }
    fail("a refusal that names none of what it could refuse: " + message);
  }
}

inline std::string text_of(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace armature::fuzz
