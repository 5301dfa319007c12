#include "CemcdHelloEngine.hpp"

namespace yade {
// Registers the class with YADE's ClassFactory and Python when loaded.
YADE_PLUGIN((CemcdHelloEngine));
} // namespace yade
