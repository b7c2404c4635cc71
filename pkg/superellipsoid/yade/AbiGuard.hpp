// Turns a wrong YADE define into a compile error: the plugin's view of YADE's core classes must have the sizes that the
// installed yade's binaries allocate (read from them at configure time, see cmake/YadeEnvironment.cmake).
#pragma once
#include <core/Body.hpp>
#include <core/Interaction.hpp>
#include <core/Scene.hpp>
#include <core/Shape.hpp>
#include <core/State.hpp>
#include <pkg/dem/ScGeom.hpp>

#define SUPERELLIPSOID_ASSERT_SIZE(T)                                                                                                                          \
	static_assert(                                                                                                                                         \
	        sizeof(yade::T) == YADE_ABI_SIZEOF_##T,                                                                                                        \
	        "ABI guard: sizeof(" #T ") differs from the installed yade's; a YADE_* define does not match its build features")
SUPERELLIPSOID_ASSERT_SIZE(Scene);
SUPERELLIPSOID_ASSERT_SIZE(Body);
SUPERELLIPSOID_ASSERT_SIZE(State);
SUPERELLIPSOID_ASSERT_SIZE(Shape);
SUPERELLIPSOID_ASSERT_SIZE(Interaction);
SUPERELLIPSOID_ASSERT_SIZE(ScGeom);
#undef SUPERELLIPSOID_ASSERT_SIZE
