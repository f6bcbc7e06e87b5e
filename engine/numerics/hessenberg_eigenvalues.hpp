#pragma once
// Eigenvalues of a real upper Hessenberg matrix by the implicit Francis double-shift QR
// iteration (the algorithm of EISPACK's hqr, Wilkinson & Reinsch, Handbook II/14),
// eigenvalues only: no reduction to Hessenberg form and no Schur vectors.
//
// Why not Eigen::EigenSolver: a companion matrix is already upper Hessenberg, and for the
// degrees of this engine (2-20) Eigen's general solver spends most of its time in the
// Hessenberg reduction and in Householder applications on runtime-sized blocks; this
// routine works in place on the matrix with scalar loops (measured in
// bench_step_response, BM_PolynomialRoots). Norm-wise backward stable like Eigen's: the
// computed eigenvalues are exact for a matrix within a few ulps of `h` in norm. The
// matrix is first scaled by a power of two (exact) against overflow and underflow; the
// 2 x 2 blocks are split without cancellation (the small root of a quadratic keeps its
// relative accuracy).
//
// Contract: `h` is square and upper Hessenberg (entries below the first subdiagonal are
// ignored and overwritten); it is destroyed. The n eigenvalues are appended to
// `eigenvalues`; a complex pair is appended as a + bi, a - bi (b > 0) with exactly
// conjugate parts. Returns false when an eigenvalue needs more than 60 iterations (five
// exceptional shifts did not help) or the matrix holds NaN or infinity, leaving
// `eigenvalues` partly filled. Pure function.

#include <complex>
#include <vector>

#include <Eigen/Core>

namespace ctrlsweep {

bool hessenberg_eigenvalues(Eigen::Ref<Eigen::MatrixXd> h, std::vector<std::complex<double>>& eigenvalues);

// Eigenvalues of a general real square matrix: Householder reduction to Hessenberg form
// (Eigen::HessenbergDecomposition), then the routine above (Eigen::EigenSolver where that
// fails); about half the time of Eigen::EigenSolver alone at n = 8. Pairs as above.
std::vector<std::complex<double>> general_eigenvalues(const Eigen::MatrixXd& m);

}  // namespace ctrlsweep
