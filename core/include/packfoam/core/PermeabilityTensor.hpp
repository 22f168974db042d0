// The Darcy permeability tensor of three runs on one geometry, each driven along one axis:
// U = -(K / mu) grad p (Bear 1972, Sec. 5.10), so the run driven by F along j gives column j,
// k_ij = nu U_i / F_j. Its symmetric part's principal values and axes (Eigen's self-adjoint
// eigensolver), their anisotropy, and how far the measured tensor is from symmetric (Stokes
// flow gives K = K^T, Bear 1972, Sec. 5.10: what is left is the runs' own error). One mechanism
// for every solver (lbmPermeability and foamPermeability with flowDirection all).
#pragma once

#include "packfoam/core/Json.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace packfoam {

/// Stated beside every tensor that is written (permeability.json `tensorConvention`, the log).
/// F_j is the driving force per unit mass along j: the kinematic mean pressure gradient
/// (-dp/dx_j)/rho, or the body force that stands for it in a periodic cell.
inline constexpr std::string_view tensorConvention =
    "tensor[i][j] = k_ij [m^2]: column j is the run driven along axis j (x, y, z), row i the component i "
    "of its superficial velocity; k_ij = nu <u_i> / F_j";

/// A 3 x 3 matrix as rows: m[i][j].
using Matrix3 = std::array<std::array<double, 3>, 3>;

struct PermeabilityTensor {
    Matrix3 k{};                         ///< k[i][j], [m^2] (see tensorConvention)
    std::array<double, 3> principal{};   ///< eigenvalues of (K + K^T)/2, largest first [m^2]
    /// principalAxes[n]: the unit eigenvector of principal[n] (its sign: its largest component, the
    /// first of equal ones, positive). Equal principal values share a plane (or all space): their
    /// axes are then one orthonormal choice in it.
    std::array<std::array<double, 3>, 3> principalAxes{};
    /// principal[0] / principal[2]; nullopt when the smallest is not resolved from zero (at or
    /// below max(floor, asymmetry) times the largest diagonal entry: a direction without flow).
    std::optional<double> anisotropy;
    double asymmetry = 0;                ///< max |k_ij - k_ji| / max |k_ii|
    double meanDiagonal = 0;             ///< (k_xx + k_yy + k_zz) / 3 [m^2]
};

/// The tensor of the columns k[.][j] of the runs driven along j. `floor` is the relative level
/// below which a principal value counts as zero for the anisotropy (the runs' tolerance); the
/// asymmetry raises it where it is larger.
PermeabilityTensor permeabilityTensor(const Matrix3& k, double floor);

/// Writes a tensor's keys into a permeability.json: `tensor` (rows), `tensorConvention`,
/// `principal` {values, axes}, `anisotropy` (null when unbounded), `asymmetry`, and
/// `permeability` / `permeabilityMilliDarcy` as the mean of the diagonal (a third of the trace,
/// a scalar that does not depend on the axes' orientation).
void writeTensorKeys(Json& j, const PermeabilityTensor& t);

/// The log lines of a tensor: its rows with the convention, the principal axes, the measures.
std::vector<std::string> tensorLogLines(const PermeabilityTensor& t);

} // namespace packfoam
