#pragma once
namespace hquad {
/// Library version, "MAJOR.MINOR.PATCH".
const char* version();
}  // namespace hquad
