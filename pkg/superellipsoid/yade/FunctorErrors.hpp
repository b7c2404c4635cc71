// An exception cannot leave YADE's OpenMP loops (bound dispatch, interaction loop): the process would abort. The
// plugin's functors therefore record their first error here and report "no contact"; the next serial engine of the
// plugin (SuperellipsoidCollider after its bounds, ContactBookkeeper after the interaction loop) rethrows it, so that it
// reaches Python from O.step() or O.run(wait=True) as a RuntimeError.
#pragma once
#include <exception>
#include <string>
#include <type_traits>

namespace yade {
namespace functorErrors {
	// Keeps the first message until rethrown (thread-safe).
	void record(const std::string& message) noexcept;
	// Throws std::runtime_error with the recorded message, if any, and clears it.
	void rethrowRecorded();

	// Runs f() and records what it throws; returns f()'s value, or a value-initialised one (false: no contact) after an error.
	template <class F> auto guarded(const char* functor, F&& f) noexcept -> decltype(f())
	{
		try {
			return f();
		} catch (const std::exception& e) {
			record(std::string(functor) + ": " + e.what());
		} catch (...) {
			record(std::string(functor) + ": unknown exception");
		}
		if constexpr (!std::is_void_v<decltype(f())>) return {};
	}
}
} // namespace yade
