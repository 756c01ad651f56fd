// SPDX-License-Identifier: LGPL-3.0-or-later
// Index loop and independent tasks run by TBB when the library is linked with it. Written here
// because CGAL::for_each routes every call through a std::function, which costs in the O(PQ)
// loops.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_PARALLEL_FOR_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_PARALLEL_FOR_H

#include <cstddef>
#include <exception>
#include <utility>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#endif

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

/// Calls body(i) for i in [0, n); iterations must be independent.
template <class Body>
void parallel_for(std::size_t n, const Body& body) {
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
#else
  for (std::size_t i = 0; i < n; ++i) body(i);
#endif
}

template <class Task>
auto capturing_exception(const Task& task, std::exception_ptr& error) {
  return [&task, &error] {
    try {
      task();
    } catch (...) {
      error = std::current_exception();
    }
  };
}

template <std::size_t... I, class... Tasks>
void parallel_invoke(std::index_sequence<I...>, const Tasks&... tasks) {
  std::exception_ptr errors[sizeof...(Tasks)];
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_invoke(capturing_exception(tasks, errors[I])...);
#else
  (capturing_exception(tasks, errors[I])(), ...);
#endif
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

/// Calls two or more independent tasks, concurrently with TBB. If some throw, the exception
/// of the first of them in argument order is rethrown (the one a sequential run would throw).
template <class... Tasks>
void parallel_invoke(const Tasks&... tasks) {
  static_assert(sizeof...(Tasks) >= 2, "parallel_invoke: at least two tasks");
  parallel_invoke(std::index_sequence_for<Tasks...>(), tasks...);
}

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
