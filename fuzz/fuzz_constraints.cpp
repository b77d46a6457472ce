// libFuzzer harness for the constraint file parser: any bytes give a
// ConstraintSpec or throw hquad::Error. A spec that parses must survive a
// round trip through constraints_to_json and parse again.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hquad/errors.h"
#include "hquad/io/constraint_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hquad::ConstraintSpec spec;
  try {
    spec = hquad::parse_constraints(text, "fuzz.json");
  } catch (const hquad::Error&) {
    return 0;
  }
  const std::string again = hquad::constraints_to_json(spec);
  try {
    (void)hquad::parse_constraints(again, "roundtrip.json");
  } catch (const hquad::Error& e) {
    // A spec hquad wrote itself must read back.
    __builtin_trap();
  }
  return 0;
}
