// CemcdHelloEngine: a trivial GlobalEngine proving that a cemcd-built plugin
// loads into Debian's packaged YADE 2025.2.0 and behaves like a native class
// (Python attributes, labels, serialization, running in O.engines).
#pragma once

#include <core/GlobalEngine.hpp>
#include <core/Scene.hpp>

namespace yade { // YADE's convention: plugin classes live in namespace yade.

class CemcdHelloEngine : public GlobalEngine {
public:
	void action() override
	{
		nCalls += 1;
		sum += gain * scene->dt;  // touches Scene: a layout error would show here
		lastIter = scene->iter;
	}
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(CemcdHelloEngine, GlobalEngine,
		"cemcd proof-of-load engine: counts its calls and integrates gain*dt.",
		((Real, gain, 1.0, , "a user-set factor"))
		((long, nCalls, 0, , "number of action() calls so far"))
		((Real, sum, 0.0, , "sum of gain*dt over the calls"))
		((long, lastIter, -1, Attr::readonly, "scene->iter at the last call"))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(CemcdHelloEngine);

} // namespace yade
