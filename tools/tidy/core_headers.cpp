// One translation unit that includes every core and link header, for the
// ctest `clang_tidy` (compiled as C++14 with only common/include, as the
// firmware sees them).
#include "htetro/htetro.hpp"
#include "htetro/link/link.hpp"
