// The package's sparse Cholesky (internal::Sparse_cholesky: SimplicialLDLT with the better of
// AMD and, when linked, CHOLMOD's ordering) against Eigen's SimplicialLDLT with AMD alone, on the
// H1 metric M - lambda L_d of an irregular mesh (CGAL's armadillo) and a regular one (an
// icosahedron, the structure of cortical surfaces) under Loop subdivision, as P x P systems (the
// Sobolev priors) and with 3 x 3 blocks on 3P unknowns (the isometric priors' structure). Seconds
// of the analysis, of a numeric refactorization on the analyzed pattern, and of a 3-column solve
// (best of 3; the package's solves its columns concurrently on large systems).
//   bench_sparse_cholesky [-o results.json] [--mesh FILE] [--max-block-unknowns N]
#include "Command_line.h"
#include "Json_report.h"
#include "Mesh_io.h"

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_cholesky.h>

#include <unsupported/Eigen/KroneckerProduct>

#include <chrono>
#include <iostream>
#include <limits>
#include <string>

namespace SMF = CGAL::Surface_mesh_flows;

namespace {
template <class F>
double seconds_of(F&& f) {
  const auto t = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct Timing {
  double analysis = 0, refactor = 0, solve = 0, residual = 0;
  command_line::Json json() const {
    return {{"analysis_seconds", analysis}, {"refactor_seconds", refactor}, {"solve_seconds", solve},
            {"residual", residual}};
  }
};

// Analyze, factor once, then time the refactorization (best of 2) and a 3-column solve.
template <class Solver>
Timing time_solver(const SMF::Sparse_matrix& A, const Eigen::MatrixXd& B) {
  Solver s;
  Timing t;
  t.analysis = seconds_of([&] { s.analyzePattern(A); });
  s.factorize(A);
  t.refactor = std::min(seconds_of([&] { s.factorize(A); }), seconds_of([&] { s.factorize(A); }));
  if (s.info() != Eigen::Success) throw command_line::Failure("factorization failed");
  Eigen::MatrixXd X;
  t.solve = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) t.solve = std::min(t.solve, seconds_of([&] { X = s.solve(B); }));
  t.residual = (A * X - B).norm() / B.norm();
  return t;
}
}  // namespace

int main(int argc, char** argv) {
  return command_line::run_tool("bench_sparse_cholesky", [&] {
    command_line::Arguments args(
        "bench_sparse_cholesky", "[-o results.json]",
        "Times the package's sparse Cholesky against Eigen's SimplicialLDLT on H1 metrics.",
        {{"o", "FILE", "write the JSON results there (default: standard output only)"},
         {"mesh", "FILE", "time this mesh alone (default: CGAL's armadillo subdivided 0-2 times and an icosahedron 5-7 times)"},
         {"max-block-unknowns", "N", "largest 3P system timed (SimplicialLDLT takes minutes beyond; default 600000)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return 0;
    }
    const long max_block = args.get_int("max-block-unknowns", 600000);
    struct Case {
      std::string name;
      command_line::Surface_mesh mesh;
      int first, last;  // Loop subdivisions timed
    };
    std::vector<Case> cases;
    if (args.has("mesh")) {
      cases.push_back({args.get("mesh"), command_line::read_mesh(args.get("mesh")), 0, 0});
    } else {
      cases.push_back({"armadillo", command_line::read_mesh(std::string(CGAL_SAMPLE_MESH_DIR) + "/armadillo.off"), 0, 2});
      command_line::Surface_mesh icosahedron;
      CGAL::make_icosahedron<command_line::Surface_mesh, command_line::Kernel::Point_3>(icosahedron);
      cases.push_back({"icosahedron", icosahedron, 5, 7});
    }
    command_line::Json json = {
#ifdef CGAL_LINKED_WITH_CHOLMOD
        {"solver", "Sparse_cholesky with CHOLMOD's ordering"},
#else
        {"solver", "Sparse_cholesky without CHOLMOD (AMD only)"},
#endif
        {"compare_orderings_from", SMF::internal::Sparse_cholesky::compare_orderings_from},
        {"rows", command_line::Json::array()}};
    for (Case& c : cases) {
      for (int level = 0; level <= c.last; ++level) {
        if (level > 0) CGAL::Subdivision_method_3::Loop_subdivision(c.mesh);
        if (level < c.first) continue;
        const SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(c.mesh);
        const SMF::Sparse_matrix H1 =
            SMF::Sparse_matrix(g.mass().asDiagonal()) - 1e-2 * g.area() * g.cotangent_laplacian();
        const Eigen::Matrix3d block = Eigen::Matrix3d::Identity() + 0.1 * Eigen::Matrix3d::Ones();
        for (int blocks : {1, 3}) {
          const SMF::Sparse_matrix A = blocks == 1 ? H1
                                                   : SMF::Sparse_matrix(Eigen::kroneckerProduct(
                                                         H1, SMF::Sparse_matrix(block.sparseView())));
          if (A.rows() > max_block) continue;
          const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
          const Timing peer = time_solver<Eigen::SimplicialLDLT<SMF::Sparse_matrix>>(A, B);
          const Timing ours = time_solver<SMF::internal::Sparse_cholesky>(A, B);
          std::cout << c.name << " " << A.rows() << " unknowns (" << blocks << "x" << blocks
                    << " blocks): refactor SimplicialLDLT " << peer.refactor << " s, Sparse_cholesky " << ours.refactor
                    << " s (ratio " << peer.refactor / ours.refactor << "); analysis " << peer.analysis << " / "
                    << ours.analysis << " s; 3-column solve " << peer.solve << " / " << ours.solve << " s\n";
          json["rows"].push_back({{"mesh", c.name}, {"subdivisions", level}, {"vertices", g.number_of_vertices()},
                                  {"blocks", blocks}, {"unknowns", A.rows()}, {"nonzeros", A.nonZeros()},
                                  {"simplicial_ldlt_amd", peer.json()}, {"sparse_cholesky", ours.json()},
                                  {"refactor_speedup", peer.refactor / ours.refactor},
                                  {"solve_speedup", peer.solve / ours.solve}});
        }
      }
    }
    if (args.has("o")) command_line::write_json(args.get("o"), json);
    return 0;
  });
}
