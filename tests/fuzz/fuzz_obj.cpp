#include <string>

#include "io/obj/obj.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

void obj(std::string_view bytes) {
  try {
    io::parse_obj(std::string(bytes), "fuzz.obj");
  } catch (const io::ObjError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::obj)
