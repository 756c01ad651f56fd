// SPDX-License-Identifier: LGPL-3.0-or-later
// A test helper: `f()` must throw the library's Invalid_input with `text` in its message.
#ifndef DEFORMABLE_SHAPES_EXPECT_INVALID_H
#define DEFORMABLE_SHAPES_EXPECT_INVALID_H

#include <CGAL/Deformable_shape_analysis/Invalid_input.h>

#include <gtest/gtest.h>

#include <string>

namespace fixtures {

template <class F>
void expect_invalid(F f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one mentioning \"" << text << "\"";
  } catch (const CGAL::Deformable_shape_analysis::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

}  // namespace fixtures

#endif
