// The Volumetric component brings TetGen: a cube tetrahedralized with its surface kept.
#include <tetgen.h>

#include <cstdlib>
#include <iostream>

int main() {
  tetgenio in, out;
  in.numberofpoints = 8;
  in.pointlist = new REAL[24];
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * i + c] = (i >> c) & 1;
  char switches[] = "Q";  // quiet; the convex hull of the points
  tetrahedralize(switches, &in, &out);
  std::cout << "tetrahedra " << out.numberoftetrahedra << "\n";
  if (out.numberoftetrahedra < 1) return EXIT_FAILURE;  // a cube has at least 5
  return EXIT_SUCCESS;
}
