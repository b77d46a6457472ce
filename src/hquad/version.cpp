#include "hquad/version.h"
namespace hquad {
const char* version() { return "0.1.0"; }
}  // namespace hquad
