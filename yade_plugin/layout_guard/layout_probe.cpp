// layout_probe: the sizeof() of the YADE classes cemcd's plugin uses or
// derives from, compiled with exactly the plugin's flags (yade_flags.cmake).
// check_layout.sh compares each with the size that the installed YADE .so
// files pass to operator new in their CreateX()/CreateSharedX() factories:
// a difference means the headers/defines do not match the binary.
//
// Why the sizes are stored in the object file instead of printed by main():
// every YADE header registers its classes from a static initializer
// (REGISTER_FACTORABLE), so an executable that includes them must link
// libyade and the plugin libraries, and those libraries' own static
// initializers call into Python before main() runs (a linked probe
// segfaults in PyUnicode_New without an interpreter). So each size is
// computed at compile time into a string "CEMCD_SIZEOF <Class> <bytes>" kept
// in .rodata; `strings -a layout_probe.cpp.o` prints them.
#include <core/Body.hpp>
#include <core/Bound.hpp>
#include <core/Aabb.hpp>
#include <core/BodyContainer.hpp>
#include <core/Cell.hpp>
#include <core/Clump.hpp>
#include <core/DisplayParameters.hpp>
#include <core/EnergyTracker.hpp>
#include <core/Engine.hpp>
#include <core/GlobalEngine.hpp>
#include <core/IGeom.hpp>
#include <core/IPhys.hpp>
#include <core/Interaction.hpp>
#include <core/InteractionContainer.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Material.hpp>
#include <core/Omega.hpp>
#include <core/PartialEngine.hpp>
#include <core/Scene.hpp>
#include <core/Shape.hpp>
#include <core/State.hpp>
#include <pkg/common/Bo1_Aabb.hpp>
#include <pkg/common/Box.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/common/ForceResetter.hpp>
#include <pkg/common/GravityEngines.hpp>
#include <pkg/common/InsertionSortCollider.hpp>
#include <pkg/common/NormShearPhys.hpp>
#include <pkg/common/PeriodicEngines.hpp>
#include <pkg/common/PyRunner.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/common/Wall.hpp>
#include <pkg/dem/CohesiveFrictionalContactLaw.hpp>
#include <pkg/dem/ElasticContactLaw.hpp>
#include <pkg/dem/FrictPhys.hpp>
#include <pkg/dem/GlobalStiffnessTimeStepper.hpp>
#include <pkg/dem/Ig2_Box_Sphere_ScGeom.hpp>
#include <pkg/dem/Ig2_Facet_Sphere_ScGeom.hpp>
#include <pkg/dem/Ig2_Sphere_Sphere_ScGeom.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>
#include <pkg/dem/PeriIsoCompressor.hpp>
#include <pkg/dem/ScGeom.hpp>
// VTKRecorder needs VTK's own headers (package libvtk9-dev, not installed by
// setup_env.sh: large, and cemcd writes its own VTK files); probed if present.
#if __has_include(<vtkSmartPointer.h>)
#include <postprocessing/vtk/VTKRecorder.hpp>
#define CEMCD_HAVE_VTK_HEADERS 1
#endif

#include <cstddef>

namespace cemcd_layout {
template <std::size_t N> struct Rec {
	char c[N];
};
// "CEMCD_SIZEOF " + name + " " + decimal(v), built at compile time.
template <std::size_t L> constexpr Rec<L + 40> make_rec(const char (&name)[L], std::size_t v)
{
	Rec<L + 40> r {};
	std::size_t i = 0;
	const char  pre[] = "CEMCD_SIZEOF ";
	for (std::size_t k = 0; k + 1 < sizeof(pre); ++k) r.c[i++] = pre[k];
	for (std::size_t k = 0; k + 1 < L; ++k) r.c[i++] = name[k];
	r.c[i++] = ' ';
	char digits[24] {};
	int  n = 0;
	do {
		digits[n++] = char('0' + v % 10);
		v /= 10;
	} while (v != 0);
	while (n > 0) r.c[i++] = digits[--n];
	r.c[i] = '\0';
	return r;
}
} // namespace cemcd_layout

// One record per class; `used` keeps it in the object although nothing reads it.
#define P(X) __attribute__((used)) static constexpr auto cemcd_sizeof_##X = cemcd_layout::make_rec(#X, sizeof(yade::X));

// core: what every plugin touches
P(Body) P(State) P(Material) P(Shape) P(Bound) P(Aabb)
P(Interaction) P(IPhys) P(IGeom)
P(Engine) P(GlobalEngine) P(PartialEngine)
P(Scene) P(Cell)
P(Omega)  // a singleton without factory: reported, not comparable
P(BodyContainer) P(InteractionContainer) P(EnergyTracker) P(DisplayParameters)
P(Clump)
// shapes and contact geometry
P(Sphere) P(Box) P(Wall)
P(ScGeom) P(ScGeom6D)
P(Ig2_Sphere_Sphere_ScGeom) P(Ig2_Sphere_Sphere_ScGeom6D)
P(Ig2_Box_Sphere_ScGeom) P(Ig2_Box_Sphere_ScGeom6D)
P(Ig2_Wall_Sphere_ScGeom) P(Ig2_Facet_Sphere_ScGeom6D)
P(Bo1_Sphere_Aabb) P(Bo1_Box_Aabb) P(Bo1_Wall_Aabb)
// materials, physics, laws (the soft-contact DEM reference)
P(ElastMat) P(FrictMat) P(CohFrictMat)
P(NormPhys) P(NormShearPhys) P(FrictPhys) P(CohFrictPhys)
P(Ip2_FrictMat_FrictMat_FrictPhys) P(Ip2_CohFrictMat_CohFrictMat_CohFrictPhys)
P(Law2_ScGeom_FrictPhys_CundallStrack) P(Law2_ScGeom6D_CohFrictPhys_CohesionMoment)
// engines a cemcd scene runs next to
P(NewtonIntegrator) P(ForceResetter) P(InsertionSortCollider) P(InteractionLoop)
P(GravityEngine) P(PeriodicEngine) P(PyRunner) P(GlobalStiffnessTimeStepper)
P(PeriTriaxController)
#ifdef CEMCD_HAVE_VTK_HEADERS
P(VTKRecorder)
#endif
