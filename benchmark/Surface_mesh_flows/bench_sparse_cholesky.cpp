// The package's sparse Cholesky (internal::Sparse_cholesky: SimplicialLDLT below 100K unknowns,
// CHOLMOD's supernodal LLT from there when linked) against Eigen's SimplicialLDLT alone, on the
// H1 metric M - lambda L_d of a mesh and its Loop subdivisions, as P x P systems (the Sobolev
// priors) and with 3 x 3 blocks on 3P unknowns (the isometric priors' structure). Seconds of a
// numeric refactorization on the analyzed pattern, and of a solve with 3 right-hand sides.
//   bench_sparse_cholesky [-o results.json] [--mesh FILE] [--subdivisions N] [--max-block-unknowns N]
#include "Command_line.h"
#include "Mesh_io.h"

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_cholesky.h>

#include <unsupported/Eigen/KroneckerProduct>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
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
  double refactor = 0, solve = 0, residual = 0;
};

// Analyze, factor once, then time the refactorization (best of 2) and a 3-column solve.
template <class Solver>
Timing time_solver(const SMF::Sparse_matrix& A, const Eigen::MatrixXd& B) {
  Solver s;
  s.analyzePattern(A);
  s.factorize(A);
  Timing t;
  t.refactor = std::min(seconds_of([&] { s.factorize(A); }), seconds_of([&] { s.factorize(A); }));
  if (s.info() != Eigen::Success) throw command_line::Failure("factorization failed");
  Eigen::MatrixXd X;
  t.solve = seconds_of([&] { X = s.solve(B); });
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
         {"mesh", "FILE", "the mesh (default: CGAL's armadillo)"},
         {"subdivisions", "N", "Loop subdivisions of it, each one a row (default 2)"},
         {"max-block-unknowns", "N", "largest 3P system timed (SimplicialLDLT takes minutes beyond; default 600000)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return 0;
    }
    command_line::Surface_mesh mesh =
        command_line::read_mesh(args.get("mesh", std::string(CGAL_SAMPLE_MESH_DIR) + "/armadillo.off"));
    const long subdivisions = args.get_int("subdivisions", 2);
    const long max_block = args.get_int("max-block-unknowns", 600000);
    std::ostringstream json;
    json << "{\n  \"solver\": \"" <<
#ifdef CGAL_LINKED_WITH_CHOLMOD
        "Sparse_cholesky with CHOLMOD"
#else
        "Sparse_cholesky without CHOLMOD (SimplicialLDLT only)"
#endif
         << "\",\n  \"supernodal_from\": " << SMF::internal::Sparse_cholesky::supernodal_from << ",\n  \"rows\": [";
    bool first = true;
    for (long level = 0; level <= subdivisions; ++level) {
      if (level > 0) CGAL::Subdivision_method_3::Loop_subdivision(mesh);
      const SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(mesh);
      const SMF::Sparse_matrix H1 =
          SMF::Sparse_matrix(g.mass().asDiagonal()) - 1e-2 * g.area() * g.cotangent_laplacian();
      const Eigen::Matrix3d block = Eigen::Matrix3d::Identity() + 0.1 * Eigen::Matrix3d::Ones();
      for (int blocks : {1, 3}) {
        const SMF::Sparse_matrix A =
            blocks == 1 ? H1 : SMF::Sparse_matrix(Eigen::kroneckerProduct(H1, SMF::Sparse_matrix(block.sparseView())));
        if (A.rows() > max_block) continue;
        const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
        const Timing peer = time_solver<Eigen::SimplicialLDLT<SMF::Sparse_matrix>>(A, B);
        const Timing ours = time_solver<SMF::internal::Sparse_cholesky>(A, B);
        std::cout << A.rows() << " unknowns (" << blocks << "x" << blocks << " blocks): refactor SimplicialLDLT "
                  << peer.refactor << " s, Sparse_cholesky " << ours.refactor << " s (ratio "
                  << peer.refactor / ours.refactor << "); solve " << peer.solve << " / " << ours.solve << " s\n";
        json << (first ? "" : ",") << "\n    {\"vertices\": " << g.number_of_vertices() << ", \"blocks\": " << blocks
             << ", \"unknowns\": " << A.rows() << ", \"nonzeros\": " << A.nonZeros()
             << ", \"simplicial_ldlt\": {\"refactor_seconds\": " << peer.refactor << ", \"solve_seconds\": " << peer.solve
             << ", \"residual\": " << peer.residual << "}, \"sparse_cholesky\": {\"refactor_seconds\": " << ours.refactor
             << ", \"solve_seconds\": " << ours.solve << ", \"residual\": " << ours.residual
             << "}, \"refactor_speedup\": " << peer.refactor / ours.refactor << "}";
        first = false;
      }
    }
    json << "\n  ]\n}\n";
    if (args.has("o")) {
      std::ofstream out(args.get("o"));
      if (!(out << json.str())) throw command_line::Failure("cannot write " + args.get("o"));
    }
    return 0;
  });
}
